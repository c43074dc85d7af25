//! `order-cost`: error (nrms, max) and time (projection, evaluation, brute
//! force) per SH order, measured on the loaded probe: plots and a table.

use super::plot::{BLUE, ORANGE, error_cells, measurement, ms, table};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{HLine, Line, Plot, PlotPoints};
use shlab_core::lesson::FigureId;
use shlab_core::model::jobs::{Step, Stepped};
use shlab_core::model::measure::{self, EVAL_GRID, OrderCost};
use shlab_core::model::state::EXACT_GRID;
use shlab_core::model::{Model, Needs, ProbeId};
use shlab_core::reference::ErrorMetrics;
use shlab_core::scene::MAX_ORDER;
use shlab_core::sh::{self, WindowKind};
use std::sync::Arc;

/// The orders the table lists (the plots show every order).
const TABLE_ORDERS: [usize; 6] = [0, 1, 2, 4, 8, 16];

#[derive(Default)]
pub struct OrderCostFigure {
    rows: Option<((ProbeId, WindowKind, bool), Stepped<OrderCost>)>,
}

impl Figure for OrderCostFigure {
    fn id(&self) -> FigureId {
        FigureId::new("order-cost")
    }

    fn needs(&self) -> Needs {
        Needs { exact: true }
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/order-cost.md")
    }

    fn measuring(&self) -> bool {
        self.rows.as_ref().is_some_and(|(_, job)| !job.done())
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let state = model.probe();
        if state.exact.is_none() && !state.coefficients_only {
            ui.label("Computing the exact irradiance first (the truth each order is measured against)…");
            return None;
        }
        let window = model.window_choice();
        let key = (model.probe_id(), window, state.exact.is_some());
        let caption = format!(
            "{} with window {}; the exact map (tile hierarchy) took {} over {} texels for {} normals.",
            state.probe.name,
            window.label(),
            ms(state.exact_seconds),
            state.exact_texels,
            EXACT_GRID.0 * EXACT_GRID.1
        );
        let rows = measurement(&mut self.rows, ui, model, key, &caption, || {
            // The state shares its probe: cloning it copies coefficients and maps.
            let shared = Arc::new(state.clone());
            (0..=MAX_ORDER)
                .map(|order| {
                    let s = shared.clone();
                    Box::new(move || measure::measure_order(&s, order, window)) as Step<OrderCost>
                })
                .collect()
        })?;
        let half = (ui.available_width() / 2.0 - 8.0).max(200.0);
        let height = (0.45 * ui.available_height()).clamp(super::MIN_PLOT, 190.0);
        let log = |v: f64| v.max(1e-9).log10();
        ui.horizontal(|ui| {
            let error = |f: fn(&ErrorMetrics) -> f64| -> PlotPoints {
                rows.iter().filter_map(|r| r.error.as_ref().map(|e| [r.order as f64, log(100.0 * f(e))])).collect()
            };
            Plot::new("error per order")
                .width(half)
                .height(height)
                .legend(super::plot::legend())
                .x_axis_label("order L")
                .y_axis_label("log10 error %")
                .show(ui, |p| {
                    p.line(Line::new("nrms", error(|e| e.nrms[3])).color(ORANGE));
                    p.line(Line::new("max relative", error(|e| e.max_rel[3])).color(BLUE));
                });
            let time = |f: fn(&OrderCost) -> f64| -> PlotPoints {
                rows.iter().map(|r| [r.order as f64, log(f(r) * 1e3)]).collect()
            };
            let brute = log(state.exact_seconds * 1e3);
            let grid = format!("{}×{} normals", EVAL_GRID.0, EVAL_GRID.1);
            Plot::new("time per order")
                .width(half)
                .height(height)
                .include_y(if state.exact.is_some() { brute + 0.3 } else { 0.0 })
                .legend(super::plot::legend())
                .x_axis_label("order L")
                .y_axis_label("log10 ms")
                .show(ui, |p| {
                    p.line(Line::new("projection", time(|r| r.project_seconds)).color(ORANGE));
                    let eval = |r: &OrderCost| r.eval_seconds * (EVAL_GRID.0 * EVAL_GRID.1) as f64;
                    p.line(Line::new(format!("evaluate {grid}"), time(eval)).color(BLUE));
                    if state.exact.is_some() {
                        p.hline(HLine::new(format!("brute force, {grid}"), brute).color(egui::Color32::GRAY));
                    }
                });
        });
        table(ui, "order table", &["L", "terms", "nrms", "max rel", "projection", "per normal"], |ui| {
            // Every order is in the plots; the table keeps the ones that fit.
            for r in rows.iter().filter(|r| TABLE_ORDERS.contains(&r.order)) {
                ui.label(r.order.to_string());
                ui.label(sh::coefficient_count(r.order).to_string());
                error_cells(ui, r.error.as_ref());
                ui.label(ms(r.project_seconds));
                ui.label(format!("{:.0} ns", r.eval_seconds * 1e9));
                ui.end_row();
            }
        });
        None
    }
}
