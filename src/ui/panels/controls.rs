//! The controls panel: one function per [`Control`], each drawing its own
//! section under its own title. A lesson lists the sections it shows;
//! outside a lesson (or with "show every control") all of them show.

use crate::lesson::Control;
use crate::model::{Model, ProbeState};
use crate::render::bindings::Bindings;
use crate::scene::{Effects, LightKind, MAX_LIGHTS, MAX_ORDER, MAX_SHININESS, MeshKind};
use crate::sh::{self, WindowKind};
use crate::ui::Prefs;
use crate::ui::lecture::Lecture;
use eframe::egui;

/// The title a section is drawn under (a test finds sections by it).
pub fn title(control: Control) -> &'static str {
    match control {
        Control::Probe => "Probe",
        Control::Mesh => "Mesh",
        Control::Effects => "Effects",
        Control::Sh => "Spherical harmonics",
        Control::Material => "Material",
        Control::Lights => "Lights",
        Control::Numbers => "Numbers",
    }
}

/// The left panel: theme and text size, then every section the lesson
/// shows except the numbers (they sit in the status line).
pub fn panel_ui(ui: &mut egui::Ui, model: &mut Model, lecture: &Lecture, prefs: &mut Prefs) {
    ui.heading("SH Lab");
    ui.horizontal_wrapped(|ui| {
        if ui.selectable_label(prefs.dark, "dark").clicked() {
            prefs.dark = true;
        }
        if ui.selectable_label(!prefs.dark, "light").clicked() {
            prefs.dark = false;
        }
        // Larger type for a projector.
        let mut zoom = ui.ctx().zoom_factor();
        if ui.add(egui::Slider::new(&mut zoom, 0.75..=2.5).text("text size")).changed() {
            ui.ctx().set_zoom_factor(zoom);
        }
    });
    ui.separator();
    if !lecture.shows(Control::Probe, prefs.all_controls) {
        super::errors_ui(ui, model);
    }
    if !prefs.all_controls && lecture.limits_controls() {
        ui.checkbox(&mut prefs.all_controls, "show every control (this lesson shows a few)");
    }
    for control in Control::ALL.into_iter().filter(|c| *c != Control::Numbers) {
        if lecture.shows(control, prefs.all_controls) {
            ui.strong(title(control));
            match control {
                Control::Probe => {
                    super::errors_ui(ui, model);
                    probe_ui(ui, model, prefs);
                }
                Control::Mesh => mesh_ui(ui, model),
                Control::Effects => effects_ui(ui, model),
                Control::Sh => sh_ui(ui, model),
                Control::Material => material_ui(ui, model),
                Control::Lights => lights_ui(ui, model),
                Control::Numbers => {}
            }
            ui.separator();
        }
    }
}

fn probe_ui(ui: &mut egui::Ui, model: &mut Model, prefs: &mut Prefs) {
    let p = model.probe();
    ui.label(format!(
        "{} — {} {}×{}{}",
        p.probe.name,
        p.probe.layout().name(),
        p.probe.width(),
        p.probe.height(),
        if p.coefficients_only { " (9 coefficients, no image: no exact view)" } else { "" }
    ));
    #[cfg(not(target_arch = "wasm32"))]
    ui.horizontal_wrapped(|ui| {
        for (name, bytes) in crate::assets::BUNDLED_PROBES {
            if ui.small_button(name.trim_end_matches(".exr")).clicked() {
                model.jobs.load(name.to_string(), bytes.to_vec());
            }
        }
    });
    ui.horizontal_wrapped(|ui| {
        for (name, coefficients) in crate::assets::PAPER_PRESETS {
            if ui.small_button(name).clicked() {
                model.set_probe(ProbeState::from_coefficients(name, &coefficients));
            }
        }
    });
    #[cfg(not(target_arch = "wasm32"))]
    open_file_ui(ui, model, prefs);
    #[cfg(target_arch = "wasm32")]
    let _ = prefs;
    ui.label(egui::RichText::new("or drop a .exr/.hdr/.png/.jpg onto the window").small());
}

/// "Open probe…" (the desktop's dialog) and a typed path.
#[cfg(not(target_arch = "wasm32"))]
fn open_file_ui(ui: &mut egui::Ui, model: &mut Model, prefs: &mut Prefs) {
    use crate::model::{JobKind, JobResult, LoadError, jobs};
    if ui.button("Open probe…").clicked() {
        // The dialog blocks, so it runs on the worker with the decoding.
        model.jobs.spawn(JobKind::Choose, |progress| {
            let picked =
                rfd::FileDialog::new().add_filter("light probes", &["exr", "hdr", "png", "jpg", "jpeg"]).pick_file();
            match picked {
                None => JobResult::Cancelled,
                Some(path) => {
                    let name = path.display().to_string();
                    JobResult::Probe(match std::fs::read(&path) {
                        Ok(bytes) => jobs::load(&name, &bytes, progress),
                        Err(e) => Err(LoadError::Read { path: name, reason: e.to_string() }),
                    })
                }
            }
        });
    }
    ui.horizontal_wrapped(|ui| {
        ui.add(egui::TextEdit::singleline(&mut prefs.open_path).hint_text("or type a path").desired_width(150.0));
        if ui.button("Load").clicked() && !prefs.open_path.trim().is_empty() {
            let path = prefs.open_path.trim().to_string();
            match std::fs::read(&path) {
                Ok(bytes) => model.jobs.load(path, bytes),
                Err(e) => model.errors.push(LoadError::Read { path, reason: e.to_string() }.to_string()),
            }
        }
    });
}

fn mesh_ui(ui: &mut egui::Ui, model: &mut Model) {
    egui::ComboBox::from_label("mesh").selected_text(model.scene.mesh.name()).show_ui(ui, |ui| {
        for m in MeshKind::ALL {
            ui.selectable_value(&mut model.scene.mesh, m, m.name());
        }
    });
}

fn effects_ui(ui: &mut egui::Ui, model: &mut Model) {
    let coefficients_only = model.probe().coefficients_only;
    let effects = &mut model.scene.effects;
    for (e, name) in Effects::ALL {
        let mut on = effects.contains(*e);
        let enabled = !(coefficients_only && Bindings::of(*e).exact);
        if ui.add_enabled(enabled, egui::Checkbox::new(&mut on, *name)).changed() {
            effects.set(*e, on);
        }
    }
}

fn sh_ui(ui: &mut egui::Ui, model: &mut Model) {
    let scene = &mut model.scene;
    ui.add(egui::Slider::new(&mut scene.order, 0..=MAX_ORDER).text("order L"));
    egui::ComboBox::from_label("window").selected_text(model.window_choice.label()).show_ui(ui, |ui| {
        for (w, _, label) in WindowKind::ALL {
            ui.selectable_value(&mut model.window_choice, w, label);
        }
    });
    ui.add(egui::Slider::new(&mut scene.exposure, 0.001..=100.0).logarithmic(true).text("exposure"));
    let pi = std::f32::consts::PI;
    ui.add(egui::Slider::new(&mut scene.environment_rotation, -pi..=pi).text("probe rotation"));
    ui.checkbox(&mut model.spin, "turn the probe");
    ui.add(egui::Slider::new(&mut scene.error_range, 0.01..=2.0).logarithmic(true).text("error scale top"));
}

fn material_ui(ui: &mut egui::Ui, model: &mut Model) {
    let m = &mut model.scene.material;
    ui.add(egui::Slider::new(&mut m.ka, 0.0..=1.0).text("k_a"));
    ui.add(egui::Slider::new(&mut m.kd, 0.0..=1.0).text("k_d"));
    ui.add(egui::Slider::new(&mut m.ks, 0.0..=1.0).text("k_s"));
    ui.add(egui::Slider::new(&mut m.shininess, 1.0..=MAX_SHININESS).logarithmic(true).text("m"));
    ui.add(egui::Slider::new(&mut model.scene.bump_strength, 0.0..=2.0).text("bump strength"));
}

fn lights_ui(ui: &mut egui::Ui, model: &mut Model) {
    let lights = &mut model.scene.lights;
    let mut remove = None;
    for (i, light) in lights.iter_mut().enumerate() {
        ui.push_id(i, |ui| {
            ui.horizontal_wrapped(|ui| {
                ui.checkbox(&mut light.enabled, format!("light {}", i + 1));
                ui.selectable_value(&mut light.kind, LightKind::Point, "point");
                ui.selectable_value(&mut light.kind, LightKind::Directional, "directional");
                if ui.small_button("remove").clicked() {
                    remove = Some(i);
                }
            });
            ui.horizontal_wrapped(|ui| {
                for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                    ui.add(egui::DragValue::new(&mut light.position[k]).speed(0.05).prefix(format!("{axis} ")));
                }
            });
            ui.horizontal_wrapped(|ui| {
                ui.color_edit_button_rgb(&mut light.color);
                ui.add(egui::Slider::new(&mut light.intensity, 0.0..=10.0).text("I"));
            });
            if light.kind == LightKind::Point {
                ui.horizontal_wrapped(|ui| {
                    ui.label("f_att = 1/(a+bd+cd²)");
                    for (k, name) in ["a", "b", "c"].iter().enumerate() {
                        let value = egui::DragValue::new(&mut light.attenuation[k]).speed(0.01).range(0.0..=10.0);
                        ui.add(value.prefix(format!("{name} ")));
                    }
                });
            }
        });
    }
    if let Some(i) = remove {
        lights.remove(i);
    }
    if lights.len() < MAX_LIGHTS && ui.button("add light").clicked() {
        lights.push(crate::scene::Light::point([-2.0, 1.0, 2.0], 0.8));
    }
}

/// The numbers section: order, terms, error against the truth, ringing,
/// and what the probe and the frame cost. Drawn in the status line.
pub fn numbers_ui(ui: &mut egui::Ui, model: &Model) {
    let order = model.scene.order;
    ui.horizontal_wrapped(|ui| {
        ui.strong(title(Control::Numbers));
        ui.label(format!(
            "order {order} · {} coefficients · window {}",
            sh::coefficient_count(order),
            model.window().name()
        ));
        ui.separator();
        match model.error() {
            Some(m) => {
                ui.label(format!("nrms {:.2}% · max rel {:.1}%", m.nrms[3] * 100.0, m.max_rel[3] * 100.0));
            }
            None if model.probe().coefficients_only => {
                ui.label("error: no exact view for a coefficient-only preset");
            }
            None => {
                ui.label("error: turn on 'exact' or 'error' to compute the truth");
            }
        }
        ui.separator();
        let min = model.min_irradiance();
        let text = format!("min E_L {min:.3e}");
        // Ringing matters where SH irradiance is on screen.
        if min < 0.0 && model.scene.effects.intersects(Effects::SH_IRRADIANCE | Effects::ERROR_VIEW) {
            ui.colored_label(super::MAGENTA, format!("{text} (ringing)"));
        } else {
            ui.label(text);
        }
        ui.separator();
        let state = model.probe();
        ui.label(format!("projection (L = {MAX_ORDER}) {:.1} ms", state.project_seconds * 1e3));
        if state.exact.is_some() {
            ui.label(format!("· brute force {:.2} s over {} texels", state.exact_seconds, state.exact_texels));
        }
    });
}
