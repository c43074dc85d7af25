//! `conventions`: the nine numbers of the shown (turned) probe in every
//! engine's convention, each read back through that engine's text and
//! drawn on a sphere (all the same light); the four classic misreadings
//! beside the correct sphere; each band's coefficients as the probe turns
//! (they mix within the band, and the band's √Σ_m L_lm² never moves); copy
//! buttons for every format and a paste box that reads one back.

use super::plot::{BLUE, ORANGE, color_image};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Bar, BarChart, Plot};
use shlab_core::export::{Engine, Mistake};
use shlab_core::lesson::FigureId;
use shlab_core::model::{Memo, Model, ProbeId};
use shlab_core::probe::world_to_probe;
use shlab_core::scene::ProbeRotation;
use shlab_core::sh::{self, Coefficients};

/// Pixels across each sphere image (drawn at the size the panel allows).
const SPHERE_PIXELS: usize = 96;
/// The largest a sphere is drawn, in points.
const SPHERE_MAX: f32 = 120.0;
/// Spheres in the widest row: SH Lab's and one per engine.
const ROW: f32 = 6.0;
/// Bands whose coefficients are plotted as the probe turns.
const PLOTTED_BANDS: usize = 3;

/// The spheres of one (probe, turn, exposure).
struct Spheres {
    /// SH Lab's own sphere, then one per engine (read back from its text).
    engines: Vec<(String, egui::TextureHandle)>,
    /// One per misreading.
    mistakes: Vec<(Mistake, egui::TextureHandle)>,
}

/// The text of a paste box: an engine's format read back as a probe.
#[derive(Debug)]
pub struct PasteBox {
    pub engine: Engine,
    pub text: String,
    /// The last read's message: what was read, or why it failed.
    pub message: Option<Result<String, String>>,
}

impl Default for PasteBox {
    fn default() -> Self {
        PasteBox { engine: Engine::Three, text: String::new(), message: None }
    }
}

/// The tabs' labels, one per [`Part`], in order.
const TABS: [&str; 3] = ["the spheres", "bands as it turns", "copy and paste"];

/// What the figure shows: there is more than a panel holds at readable
/// size, so one part at a time, chosen by the tabs at its top.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Part {
    #[default]
    Spheres,
    Bands,
    CopyPaste,
}

#[derive(Default)]
pub struct Conventions {
    spheres: Memo<(ProbeId, ProbeRotation, u32), Spheres>,
    paste: PasteBox,
    part: Part,
}

impl std::fmt::Debug for Conventions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Conventions").field("paste", &self.paste).finish_non_exhaustive()
    }
}

impl Figure for Conventions {
    fn id(&self) -> FigureId {
        FigureId::new("conventions")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/conventions.md")
    }

    fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![("conventions spheres", self.spheres.computed())]
    }

    fn tabs(&self) -> &'static [&'static str] {
        &TABS
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let ctx = ui.ctx().clone();
        let radiance = sh::windowed(model.radiance(), 2, &sh::Window::None);
        let exposure = model.scene().exposure;
        let key = (model.probe_id(), model.scene().probe_rotation, exposure.to_bits());
        let spheres = self.spheres.get(key, || spheres(&ctx, &radiance, exposure));
        let mut action = None;
        ui.horizontal_wrapped(|ui| {
            for (part, name) in [Part::Spheres, Part::Bands, Part::CopyPaste].into_iter().zip(&TABS) {
                ui.selectable_value(&mut self.part, part, egui::RichText::new(*name).small());
            }
        });
        match self.part {
            Part::Spheres => spheres_ui(ui, spheres),
            Part::Bands => bands_ui(ui, model),
            Part::CopyPaste => {
                copy_buttons_ui(ui, model);
                if let Some((name, coefficients)) = paste_ui(ui, &mut self.paste) {
                    action = Some(Action::OpenCoefficients(name, coefficients));
                }
            }
        }
        action
    }
}

/// Both rows of spheres, as big as the panel allows (two rows of spheres,
/// each with a heading, and up to five lines of labels under the second:
/// a misreading's name and its symptom, wrapped in a narrow cell).
fn spheres_ui(ui: &mut egui::Ui, spheres: &Spheres) {
    let spacing = ui.spacing().item_spacing;
    let line = ui.text_style_height(&egui::TextStyle::Small);
    let labels = 8.0 * line + 8.0 * spacing.y;
    // Each cell is a fifth of the width whatever the sphere's size, so its
    // labels wrap the same way when the spheres shrink to fit the height.
    let column = ((ui.available_width() - (ROW - 1.0) * spacing.x) / ROW).max(1.0);
    let side = column.min((ui.available_height() - labels) / 2.0).clamp(1.0, SPHERE_MAX);
    let size = egui::vec2(side, side);
    let cell = |ui: &mut egui::Ui, texture: &egui::TextureHandle, lines: &[(&str, bool)]| {
        // Exactly a column wide: a long name wraps (within words if it must).
        ui.allocate_ui_with_layout(egui::vec2(column, 0.0), egui::Layout::top_down(egui::Align::Min), |ui| {
            ui.set_width(column);
            ui.image((texture.id(), size));
            for (text, weak) in lines {
                let text = egui::RichText::new(*text).small();
                ui.add(egui::Label::new(if *weak { text.weak() } else { text }).wrap_mode(egui::TextWrapMode::Wrap));
            }
        })
        .response
    };
    ui.label(egui::RichText::new("the same light in each engine (its text, read back)").small().strong());
    ui.horizontal_top(|ui| {
        for (name, texture) in &spheres.engines {
            let _ = cell(ui, texture, &[(name, false)]);
        }
    });
    ui.label(egui::RichText::new("one convention read as another").small().strong());
    ui.horizontal_top(|ui| {
        if let Some((_, correct)) = spheres.engines.first() {
            let _ = cell(ui, correct, &[("correct", false)]);
        }
        // The symptom under the name where the panel is tall enough for
        // both (presenter mode's larger type leaves room for the name only;
        // the symptom is then its hover text).
        let room = ui.available_height() >= side + 7.0 * line + 4.0 * spacing.y;
        for (mistake, texture) in &spheres.mistakes {
            if room {
                let _ = cell(ui, texture, &[(mistake.name(), false), (mistake.symptom(), true)]);
            } else {
                let _ = cell(ui, texture, &[(mistake.name(), false)]).on_hover_text(mistake.symptom());
            }
        }
    });
}

/// E/π × exposure on a sphere seen from the front (world frame: x right,
/// y up, z toward the viewer), for radiance coefficients in the probe frame.
fn sphere_image(radiance: &[[f64; 3]], exposure: f32) -> egui::ColorImage {
    let n = SPHERE_PIXELS;
    let order = sh::order_of(radiance).unwrap_or(0);
    let e = sh::irradiance_coefficients(radiance, order, &sh::Window::None);
    let basis = sh::ShBasis::<f64>::new(order);
    let mut scratch = vec![0.0; basis.len()];
    let pixels: Vec<[f32; 3]> = (0..n * n)
        .map(|k| {
            let x = 2.0 * ((k % n) as f64 + 0.5) / n as f64 - 1.0;
            let y = 1.0 - 2.0 * ((k / n) as f64 + 0.5) / n as f64;
            let r2 = x * x + y * y;
            if r2 >= 1.0 {
                return [0.0; 3];
            }
            let normal = [x, y, (1.0 - r2).sqrt()];
            let irradiance = sh::evaluate_with(&basis, &e, world_to_probe(normal), &mut scratch);
            irradiance.map(|v| (v / std::f64::consts::PI).max(0.0) as f32 * exposure)
        })
        .collect();
    color_image(n, n, |k| pixels[k])
}

fn spheres(ctx: &egui::Context, radiance: &Coefficients, exposure: f32) -> Spheres {
    let texture = |name: &str, c: &[[f64; 3]]| ctx.load_texture(name, sphere_image(c, exposure), super::plot::LINEAR);
    let mut engines = vec![("SH Lab".to_string(), texture("conventions SH Lab", radiance))];
    for engine in Engine::ALL {
        // Written in the engine's convention, read back into SH Lab's: the
        // round trip shows the same light (a wrong export would not).
        let read = engine.read(&engine.write(radiance)).unwrap_or_default();
        engines.push((engine.name().to_string(), texture(&format!("conventions {}", engine.name()), &read)));
    }
    let mistakes =
        Mistake::ALL.map(|m| (m, texture(&format!("conventions {}", m.name()), &m.misread(radiance)))).to_vec();
    Spheres { engines, mistakes }
}

/// Bands 0..=PLOTTED_BANDS of the shown (turned) radiance, mean of R, G, B,
/// one colour per band, and each band's √Σ_m L_lm² against the unturned one.
fn bands_ui(ui: &mut egui::Ui, model: &Model) {
    let mean = |c: &[f64; 3]| (c[0] + c[1] + c[2]) / 3.0;
    let turned = model.radiance();
    let unturned = &model.probe().radiance;
    ui.strong("each band as the probe turns");
    let norm = |c: &[[f64; 3]], l: usize| {
        let start = sh::index(l, -(l as i32));
        c.get(start..start + 2 * l + 1).map_or(0.0, |band| band.iter().map(|v| mean(v) * mean(v)).sum::<f64>().sqrt())
    };
    let colours = [egui::Color32::GRAY, ORANGE, BLUE, egui::Color32::from_rgb(120, 200, 90)];
    // The table beside the plot; the plot takes the rest of the panel.
    let table_width = 16.0 * ui.text_style_height(&egui::TextStyle::Small);
    let plot_width = (ui.available_width() - table_width - ui.spacing().item_spacing.x).max(80.0);
    let plot_height = (ui.available_height() - ui.spacing().item_spacing.y).max(60.0);
    ui.horizontal_top(|ui| {
        Plot::new("conventions bands")
            .width(plot_width)
            .height(plot_height)
            .legend(super::plot::legend())
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .show(ui, |p| {
                for (l, colour) in colours.iter().enumerate().take(PLOTTED_BANDS + 1) {
                    let bars: Vec<Bar> = (-(l as i32)..=l as i32)
                        .map(|m| {
                            let k = sh::index(l, m);
                            Bar::new(k as f64, turned.get(k).map_or(0.0, mean)).width(0.8)
                        })
                        .collect();
                    p.bar_chart(BarChart::new(format!("band {l}"), bars).color(*colour));
                }
            });
        // The band's length: what no turn can change.
        super::plot::table(ui, "conventions band norms", &["l", "√Σ_m L² now", "unturned"], |ui| {
            for l in 0..=PLOTTED_BANDS {
                ui.label(l.to_string());
                ui.label(egui::RichText::new(format!("{:.4}", norm(turned, l))).monospace());
                ui.label(egui::RichText::new(format!("{:.4}", norm(unturned, l))).monospace());
                ui.end_row();
            }
        });
    });
}

/// One copy button per engine format, for the shown (turned) probe at the
/// shown order and window (engines other than physics take order 2).
pub fn copy_buttons_ui(ui: &mut egui::Ui, model: &Model) {
    ui.horizontal_wrapped(|ui| {
        ui.label("copy as");
        engine_buttons(ui, model);
    });
}

/// The copy buttons alone, into a row the caller lays out.
pub fn engine_buttons(ui: &mut egui::Ui, model: &Model) {
    let radiance = sh::windowed(model.radiance(), model.scene().order, &model.window());
    for engine in Engine::ALL {
        if ui
            .small_button(engine.name())
            .on_hover_text(format!("{}\n{}", hover_text(engine), engine.frame_note()))
            .clicked()
        {
            ui.ctx().copy_text(engine.write(&radiance));
        }
    }
}

fn hover_text(engine: Engine) -> &'static str {
    match engine {
        Engine::Three => "three.js: JSON for new THREE.SphericalHarmonics3().fromArray(a)",
        Engine::Filament => "Filament: cmgen sh.txt, pre-scaled (--sh-shader), gives E/π",
        Engine::Babylon => "Babylon.js: SphericalHarmonics l00…l22, left-handed",
        Engine::Unity => "Unity: SphericalHarmonicsL2 [3][9] and the unity_SH* vectors",
        Engine::Physics => "physics: Condon–Shortley phase, real and complex, probe frame",
    }
}

/// A box to paste one engine's text into; "read" parses it with that
/// engine's reader (`shlab sh --from` uses the same) and returns the
/// radiance to show as a coefficient-only probe. Errors are shown, never a panic.
pub fn paste_ui(ui: &mut egui::Ui, paste: &mut PasteBox) -> Option<(String, Coefficients)> {
    let mut read = None;
    ui.horizontal(|ui| {
        egui::ComboBox::new("paste engine", "format").selected_text(paste.engine.name()).show_ui(ui, |ui| {
            for engine in Engine::ALL {
                ui.selectable_value(&mut paste.engine, engine, engine.name());
            }
        });
        if ui.button("read pasted").clicked() {
            match paste.engine.read(&paste.text) {
                Ok(coefficients) => {
                    let order = sh::order_of(&coefficients).unwrap_or(0);
                    // Say which frame the numbers were taken to be in.
                    paste.message = Some(Ok(format!(
                        "read {} coefficients (order {order}) in the {}",
                        coefficients.len(),
                        paste.engine.frame_note()
                    )));
                    read = Some((format!("pasted {}", paste.engine.name()), coefficients));
                }
                Err(e) => paste.message = Some(Err(e)),
            }
        }
    });
    ui.add(
        egui::TextEdit::multiline(&mut paste.text)
            .hint_text("paste an engine's SH text here")
            .desired_rows(4)
            .desired_width(ui.available_width())
            .code_editor(),
    );
    match &paste.message {
        Some(Ok(m)) => {
            ui.label(egui::RichText::new(m).small());
        }
        Some(Err(e)) => {
            ui.colored_label(egui::Color32::RED, e);
        }
        None => {}
    }
    read
}
