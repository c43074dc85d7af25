//! `projection`: the probe, the weight Y_lm·Δω and their product for any
//! l ≤ 4, m, and the sum run row by row up to the full-resolution L_lm.

use super::plot::{BLUE, LINEAR, ORANGE, color_image, signed};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Corner, HLine, Line, Plot, PlotPoints};
use shlab_core::lesson::FigureId;
use shlab_core::model::{Memo, Model, ProbeId};
use shlab_core::sh;

/// The figure works on the probe area-downsampled to this many texels:
/// enough to see the weights, quick to redo when l or m changes.
const TEXELS: usize = shlab_core::model::measurements::COPY_TEXELS;
/// Highest band the sliders reach.
const MAX_BAND: usize = 4;
/// Seconds the row-by-row sum takes to play.
const PLAY_SECONDS: f32 = 4.0;

/// The three images and the running sum of one Y_lm on one probe.
struct Sums {
    images: [egui::TextureHandle; 3],
    partial: Vec<[f64; 3]>,
}

#[derive(Default)]
pub struct Projection {
    lm: (usize, i32),
    playing: bool,
    /// Rows summed so far (fractional while playing); None: all of them.
    rows_shown: Option<f32>,
    sums: Memo<(ProbeId, usize, i32, shlab_core::scene::ProbeRotation), Sums>,
}

impl Figure for Projection {
    fn id(&self) -> FigureId {
        FigureId::new("projection")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/projection.md")
    }

    fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![("projection sums", self.sums.computed())]
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let ctx = ui.ctx().clone();
        let (l, m) = &mut self.lm;
        let mut play = false;
        ui.horizontal_wrapped(|ui| {
            ui.add(egui::Slider::new(l, 0..=MAX_BAND).text("l"));
            let li = *l as i32;
            *m = (*m).clamp(-li, li);
            ui.add(egui::Slider::new(m, -li..=li).text("m"));
            play = ui.button(if self.playing { "pause" } else { "sum row by row" }).clicked();
        });
        let (l, m) = self.lm;
        let exposure = model.scene().exposure;
        let small = &model.probe().small;
        // The probe as the probe rotation turned it, and the turned L_lm.
        let turn = model.scene().probe_rotation;
        let sums = self.sums.get((model.probe_id(), l, m, turn), || sums(&ctx, small, &turn, l, m, exposure));
        let rows = sums.partial.len();
        if play {
            self.playing = !self.playing;
            if self.rows_shown.is_none_or(|r| r as usize >= rows) {
                self.rows_shown = Some(0.0);
            }
        }
        if self.playing {
            let r = self.rows_shown.unwrap_or(0.0) + ui.input(|i| i.stable_dt).min(0.1) * rows as f32 / PLAY_SECONDS;
            self.rows_shown = Some(r.min(rows as f32));
            self.playing = (r as usize) < rows;
            ctx.request_repaint();
        }
        let shown = self.rows_shown.map_or(rows, |r| r as usize).clamp(1, rows);
        let mean = |c: [f64; 3]| (c[0] + c[1] + c[2]) / 3.0;
        let sum = mean(sums.partial[shown - 1]);
        let full = mean(model.radiance().get(sh::index(l, m)).copied().unwrap_or([0.0; 3]));
        ui.label(format!(
            "L_{l}^{m} after {shown} of {rows} rows: {sum:.5}; the full-resolution projection gives {full:.5}."
        ));
        let (w, h) = (sums.images[0].size()[0] as f32, sums.images[0].size()[1] as f32);
        // Three images across, in at most half the height left (the plot takes the rest).
        let label = ui.text_style_height(&egui::TextStyle::Small) + 2.0 * ui.spacing().item_spacing.y;
        let by_height = ((ui.available_height() * 0.35 - label) * w / h).max(1.0);
        let size = ((ui.available_width() - 2.0 * ui.spacing().item_spacing.x) / 3.0).min(by_height).max(1.0);
        let img = egui::vec2(size, size * h / w);
        ui.horizontal(|ui| {
            for (tex, caption) in sums.images.iter().zip(["L(pixel)", "Y_lm · Δω (weight)", "L · Y_lm · Δω"]) {
                ui.vertical(|ui| {
                    let r = ui.image((tex.id(), img)).rect;
                    // The rows summed so far.
                    let y = r.top() + r.height() * shown as f32 / rows as f32;
                    ui.painter().hline(r.x_range(), y, egui::Stroke::new(1.5, egui::Color32::WHITE));
                    ui.label(egui::RichText::new(caption).small());
                });
            }
        });
        let points: PlotPoints =
            sums.partial.iter().take(shown).enumerate().map(|(r, c)| [r as f64, mean(*c)]).collect();
        Plot::new("partial sum")
            .height(ui.available_height().max(super::MIN_PLOT))
            // The sum starts at 0 on the left and settles on the right: the
            // legend takes the left corner away from where it settles.
            .legend(super::plot::legend().position(if full >= 0.0 { Corner::LeftTop } else { Corner::LeftBottom }))
            .x_axis_label("rows summed")
            .include_x(rows as f64)
            .show(ui, |p| {
                p.line(Line::new("running sum", points).color(ORANGE));
                p.hline(HLine::new("full-resolution L_lm", full).color(BLUE));
            });
        None
    }
}

fn sums(
    ctx: &egui::Context,
    small: &shlab_core::probe::Probe,
    turn: &shlab_core::scene::ProbeRotation,
    l: usize,
    m: i32,
    exposure: f32,
) -> Sums {
    let small = small.downsampled_to(TEXELS);
    let small =
        if turn.is_identity() { small } else { shlab_core::model::turned_equirect(&small, turn, small.height()) };
    let weights = shlab_core::project::weight_image(&small, l, m);
    let partial = shlab_core::project::row_partial_sums(&small, &weights);
    let max_w = weights.iter().fold(0.0f64, |a, w| a.max(w.abs())).max(1e-300);
    let products: Vec<f64> =
        weights.iter().zip(&small.pixels).map(|(w, t)| w * (t[0] + t[1] + t[2]) as f64 / 3.0).collect();
    let max_p = products.iter().fold(0.0f64, |a, w| a.max(w.abs())).max(1e-300);
    let (w, h) = (small.width(), small.height());
    let images = [
        super::plot::probe_texture(ctx, "proj-L", &small, exposure),
        ctx.load_texture("proj-w", color_image(w, h, |k| signed(weights[k] / max_w)), LINEAR),
        ctx.load_texture("proj-Lw", color_image(w, h, |k| signed(products[k] / max_p)), LINEAR),
    ];
    Sums { images, partial }
}
