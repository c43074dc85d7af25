//! `brute-force-cost`: the brute force and SH timed live as S grows, T
//! fixed (table, log-log plot, the ratio of the two largest sizes).

use super::plot::{BLUE, ORANGE, measurement, ms, table};
use super::{Action, Figure};
use crate::lesson::FigureId;
use crate::model::jobs::{Step, Stepped};
use crate::model::measure::{self, BruteForcePoint};
use crate::model::{Model, ProbeId};
use eframe::egui;
use egui_plot::{Legend, Line, Plot, PlotPoints, Points};

#[derive(Default)]
pub struct BruteForceCost {
    points: Option<(ProbeId, Stepped<BruteForcePoint>)>,
}

impl Figure for BruteForceCost {
    fn id(&self) -> FigureId {
        FigureId::new("brute-force-cost")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../lessons/figures/brute-force-cost.md")
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        if model.probe().coefficients_only {
            ui.label("A coefficient-only preset has no probe to sum over: open a probe.");
            return None;
        }
        let (gw, gh) = measure::SCALING_GRID;
        let caption = format!("T = {gw}×{gh} normals; S grows. Measured here, now.");
        let probe = &model.probe().probe;
        let points = measurement(&mut self.points, ui, model, model.probe_id(), &caption, || {
            measure::scaling_factors(probe)
                .into_iter()
                .map(|f| {
                    let p = probe.clone();
                    Box::new(move || measure::measure_brute_force(&p, f)) as Step<BruteForcePoint>
                })
                .collect()
        })?;
        // The two largest S, where fixed per-call costs matter least.
        if let [.., a, b] = points.as_slice() {
            ui.label(format!(
                "From S = {} to {} (×{:.0}) the brute force took ×{:.1} the time (O(S·T) predicts ×{:.0}); at \
                 S = {}, SH is {:.0}× faster.",
                a.texels,
                b.texels,
                b.texels as f64 / a.texels as f64,
                b.brute_seconds / a.brute_seconds.max(1e-12),
                b.texels as f64 / a.texels as f64,
                b.texels,
                b.brute_seconds / b.sh_seconds.max(1e-12)
            ));
        }
        table(ui, "brute table", &["S (texels)", "S·T", "brute force", "SH (order 2)", "ratio"], |ui| {
            for p in &points {
                ui.label(p.texels.to_string());
                ui.label(format!("{:.2e}", (p.texels * p.normals) as f64));
                ui.label(ms(p.brute_seconds));
                ui.label(ms(p.sh_seconds));
                ui.label(format!("{:.0}×", p.brute_seconds / p.sh_seconds.max(1e-12)));
                ui.end_row();
            }
        });
        let line = |f: fn(&BruteForcePoint) -> f64| -> PlotPoints {
            points.iter().map(|p| [((p.texels * p.normals) as f64).log10(), (f(p) * 1e3).max(1e-6).log10()]).collect()
        };
        Plot::new("brute plot")
            .height(ui.available_height().max(super::MIN_PLOT))
            .legend(Legend::default())
            .x_axis_label("log10 S·T")
            .y_axis_label("log10 ms")
            .show(ui, |p| {
                p.line(Line::new("brute force", line(|p| p.brute_seconds)).color(ORANGE));
                p.points(Points::new("brute force", line(|p| p.brute_seconds)).color(ORANGE).radius(3.0));
                p.line(Line::new("SH", line(|p| p.sh_seconds)).color(BLUE));
                p.points(Points::new("SH", line(|p| p.sh_seconds)).color(BLUE).radius(3.0));
            });
        None
    }
}
