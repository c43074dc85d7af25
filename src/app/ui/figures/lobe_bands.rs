//! `phong-lobe`: why diffuse needs 9 numbers and glossy many more. The
//! band weights Λ_l of a Phong lobe of the material's exponent s (by
//! quadrature, with Ramamoorthi & Hanrahan 2002's exp(−l²/2s) beside it)
//! and of the clamped cosine (Λ_l = Â_l/π), with the band where each falls
//! below 1% of band 0.

use super::plot::{BLUE, ORANGE};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Line, Plot, PlotPoints, Points};
use shlab_core::lesson::FigureId;
use shlab_core::model::Model;
use shlab_core::sh;

/// Highest band drawn.
const BANDS: usize = 40;
/// A band "still counts" while its weight is at least this share of band 0.
pub const KEPT: f64 = 0.01;

/// Caches the quadratures for one exponent.
#[derive(Default)]
pub struct LobeBands {
    cached: Option<(f32, Vec<f64>)>,
}

/// The last band (of `weights`, band 0 first) whose |weight| ≥ [`KEPT`].
pub fn last_kept(weights: &[f64]) -> usize {
    weights.iter().rposition(|w| w.abs() >= KEPT).unwrap_or(0)
}

impl Figure for LobeBands {
    fn id(&self) -> FigureId {
        FigureId::new("phong-lobe")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/phong-lobe.md")
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let s = model.scene().material.shininess;
        if self.cached.as_ref().is_none_or(|(c, _)| *c != s) {
            let weights = (0..=BANDS).map(|l| sh::phong_lobe(l, f64::from(s))).collect();
            self.cached = Some((s, weights));
        }
        let phong = self.cached.as_ref().map(|(_, w)| w.clone()).unwrap_or_default();
        let diffuse: Vec<f64> = (0..=BANDS).map(|l| sh::clamped_cosine(l) / std::f64::consts::PI).collect();
        ui.label(format!(
            "clamped cosine: bands above {} are below {:.0}% of band 0 (and 0–2 hold almost all of it); Phong s = {s:.0}: it keeps bands up to {}",
            last_kept(&diffuse).min(2),
            100.0 * KEPT,
            last_kept(&phong)
        ));
        let line = |w: &[f64]| -> PlotPoints { w.iter().enumerate().map(|(l, v)| [l as f64, *v]).collect() };
        let approx: PlotPoints = (0..=BANDS).map(|l| [l as f64, sh::phong_lobe_approx(l, f64::from(s))]).collect();
        let height = ui.available_height().max(super::MIN_PLOT);
        let plot =
            Plot::new("phong-lobe").height(height).legend(super::plot::legend()).x_axis_label("band l").show(ui, |p| {
                p.line(Line::new("clamped cosine Â_l/π (diffuse)", line(&diffuse)).color(BLUE));
                p.points(Points::new(format!("Phong lobe s = {s:.0}: Λ_l"), line(&phong)).radius(2.5).color(ORANGE));
                p.line(
                    Line::new("exp(−l²/2s) (R&H 2002)", approx)
                        .color(ORANGE)
                        .style(egui_plot::LineStyle::dashed_loose()),
                );
            });
        crate::ui::marks::place(ui, "phong-lobe", plot.response.rect);
        None
    }
}
