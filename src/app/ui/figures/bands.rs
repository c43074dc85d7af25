//! `bands`: |L_l| and |E_l| = √(Σ_m ·²) per band for the loaded probe, each
//! relative to its band 0: the cosine lobe keeps bands 0–2.

use super::plot::{BLUE, ORANGE};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Bar, BarChart, Plot};
use shlab_core::lesson::FigureId;
use shlab_core::model::{Memo, Model, ProbeId};
use shlab_core::sh;

/// Bands plotted.
const BANDS: usize = 8;

/// Per band norms of radiance and irradiance, relative to band 0.
struct Norms {
    radiance: Vec<f64>,
    irradiance: Vec<f64>,
    /// Share of the irradiance's energy in bands 0–2.
    low_share: f64,
}

#[derive(Default)]
pub struct Bands {
    log: bool,
    norms: Memo<ProbeId, Norms>,
}

impl Figure for Bands {
    fn id(&self) -> FigureId {
        FigureId::new("bands")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/bands.md")
    }

    fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![("bands energies", self.norms.computed())]
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let radiance = &model.probe().radiance;
        let norms = self.norms.get(model.probe_id(), || norms(radiance));
        ui.label(format!(
            "{}: bands 0–2 hold {:.3}% of the irradiance's energy.",
            model.probe().probe.name,
            100.0 * norms.low_share
        ));
        ui.checkbox(&mut self.log, "log scale");
        let log = self.log;
        let value = |v: f64| if log { v.max(1e-12).log10() } else { v };
        let bars = |values: &[f64], offset: f64| -> Vec<Bar> {
            values.iter().enumerate().map(|(l, &v)| Bar::new(l as f64 + offset, value(v)).width(0.38)).collect()
        };
        Plot::new("bands")
            .height(ui.available_height().max(super::MIN_PLOT))
            .legend(super::plot::legend())
            .x_axis_label("band l")
            // Every band numbered (the automatic spacing labels only a few).
            .x_grid_spacer(egui_plot::uniform_grid_spacer(|_| [10.0, 5.0, 1.0]))
            .y_axis_label(if log { "log10 of |·| / band 0" } else { "|·| / band 0" })
            .show(ui, |p| {
                p.bar_chart(BarChart::new("radiance |L_l|", bars(&norms.radiance, -0.2)).color(ORANGE));
                p.bar_chart(BarChart::new("irradiance |E_l|", bars(&norms.irradiance, 0.2)).color(BLUE));
            });
        None
    }
}

fn norms(radiance: &[[f64; 3]]) -> Norms {
    // Per band √(Σ_m c²) (mean of R, G, B), relative to band 0.
    let norm = |c: &[[f64; 3]]| -> Vec<f64> {
        let n: Vec<f64> = sh::band_energies(c).iter().map(|e| ((e[0] + e[1] + e[2]) / 3.0).sqrt()).collect();
        let first = n.first().copied().unwrap_or(1.0).max(1e-300);
        n.iter().map(|v| v / first).collect()
    };
    let l = norm(&sh::windowed(radiance, BANDS, &sh::Window::None));
    let e = norm(&sh::irradiance_coefficients(radiance, BANDS, &sh::Window::None));
    let total: f64 = e.iter().map(|v| v * v).sum();
    let low: f64 = e.iter().take(3).map(|v| v * v).sum();
    Norms { radiance: l, irradiance: e, low_share: low / total.max(1e-300) }
}
