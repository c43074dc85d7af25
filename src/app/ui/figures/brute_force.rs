//! `brute-force-cost`: three ways to the same irradiance map timed live as
//! S grows, T fixed: the O(S·T) brute force, the exact hierarchy
//! ([`shlab_core::reference::IrradianceHierarchy`]: the same sum regrouped, one
//! arc of prefix sums per texel row on an equirect probe, about O(T·√S)
//! once built) and SH (project to 9 numbers, evaluate T normals);
//! a table, a log-log plot and the exponent of each fitted over the points.

use super::plot::{BLUE, GREEN, ORANGE, measurement, ms, table};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Line, Plot, PlotPoints, Points};
use shlab_core::lesson::FigureId;
use shlab_core::model::jobs::{Step, Stepped};
use shlab_core::model::measure::{self, BruteForcePoint};
use shlab_core::model::{Model, ProbeId};

/// One plotted cost: its legend, its seconds per point, its colour.
type Series = (&'static str, fn(&BruteForcePoint) -> f64, egui::Color32);

/// The tabs' labels, one per [`Part`], in order.
const TABS: [&str; 2] = ["the plot", "exponents and table"];

/// What the figure shows below its caption: the plot (the default: it
/// needs the height) or the fitted exponents and the table, one at a time
/// so that neither is squeezed (a presenter's 521×403 left the plot 60 px).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Part {
    #[default]
    Plot,
    Table,
}

#[derive(Default)]
pub struct BruteForceCost {
    points: Option<(ProbeId, Stepped<BruteForcePoint>)>,
    part: Part,
}

impl Figure for BruteForceCost {
    fn id(&self) -> FigureId {
        FigureId::new("brute-force-cost")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/brute-force-cost.md")
    }

    fn measuring(&self) -> bool {
        self.points.as_ref().is_some_and(|(_, job)| !job.done())
    }

    fn tabs(&self) -> &'static [&'static str] {
        &TABS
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
        ui.horizontal_wrapped(|ui| {
            for (part, name) in [Part::Plot, Part::Table].into_iter().zip(&TABS) {
                ui.selectable_value(&mut self.part, part, egui::RichText::new(*name).small());
            }
        });
        if self.part == Part::Table {
            table_ui(ui, &points);
            return None;
        }
        let line = |f: fn(&BruteForcePoint) -> f64| -> PlotPoints {
            points.iter().map(|p| [(p.texels as f64).log10(), (f(p) * 1e3).max(1e-6).log10()]).collect()
        };
        let series: [Series; 3] = [
            ("brute force O(S·T)", |p| p.brute_seconds, ORANGE),
            ("hierarchy (row arcs) ≈ O(S + T·√S), exact", BruteForcePoint::hierarchy_seconds, GREEN),
            ("SH O(9·S + 9·T)", |p| p.sh_seconds, BLUE),
        ];
        Plot::new("brute plot")
            .height(ui.available_height().max(super::MIN_PLOT))
            .legend(super::plot::legend())
            .x_axis_label("log10 S (T fixed)")
            .y_axis_label("log10 ms")
            .show(ui, |plot| {
                for (name, f, colour) in series {
                    plot.line(Line::new(name, line(f)).color(colour));
                    plot.points(Points::new(name, line(f)).color(colour).radius(3.0));
                }
            });
        None
    }
}

/// The fitted exponents, the speed-ups at the largest S, and every point.
fn table_ui(ui: &mut egui::Ui, points: &[BruteForcePoint]) {
    // Exponents over every point; ratios at the largest S, where fixed
    // per-call costs matter least.
    let exponent = |f: fn(&BruteForcePoint) -> f64| {
        let pts: Vec<(f64, f64)> = points.iter().map(|p| (p.texels as f64, f(p))).collect();
        measure::fitted_exponent(&pts).map_or("—".to_string(), |a| format!("{a:.2}"))
    };
    if let Some(b) = points.last() {
        ui.label(format!(
                "Measured time grows as S^a: brute force a = {}, hierarchy map a = {} (its one-off build a = {}), SH a = {}. \
                 At S = {} the hierarchy is {:.0}× faster than the brute force and gives the same E to round-off; \
                 SH is {:.0}× faster still, but approximate.",
                exponent(|p| p.brute_seconds),
                exponent(|p| p.hierarchy_map_seconds),
                exponent(|p| p.hierarchy_build_seconds),
                exponent(|p| p.sh_seconds),
                b.texels,
                b.brute_seconds / b.hierarchy_seconds().max(1e-12),
                b.hierarchy_seconds() / b.sh_seconds.max(1e-12),
            ));
    }
    let header = ["S (texels)", "S·T", "brute force", "hierarchy", "SH (order 2)", "brute ÷ hier."];
    table(ui, "brute table", &header, |ui| {
        for p in points {
            ui.label(p.texels.to_string());
            ui.label(format!("{:.2e}", (p.texels * p.normals) as f64));
            ui.label(ms(p.brute_seconds));
            ui.label(ms(p.hierarchy_seconds())).on_hover_text(format!(
                "build {} + map {}",
                ms(p.hierarchy_build_seconds),
                ms(p.hierarchy_map_seconds)
            ));
            ui.label(ms(p.sh_seconds));
            ui.label(format!("{:.1}×", p.brute_seconds / p.hierarchy_seconds().max(1e-12)));
            ui.end_row();
        }
    });
}
