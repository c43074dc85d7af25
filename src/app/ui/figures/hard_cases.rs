//! `hard-cases`: every window at the current order on the loaded probe
//! (min E_L certified over the whole sphere, nrms, max error) as a table and
//! as bars side by side (the price of non-negativity), and their weights w_l.

use super::plot::{error_cells, table};
use super::{Action, Figure};
use crate::ui::style::MAGENTA;
use eframe::egui;
use egui_plot::{Bar, BarChart, Line, Plot, PlotPoints};
use shlab_core::lesson::FigureId;
use shlab_core::model::measure::{self, WindowRow};
use shlab_core::model::{Memo, Model, Needs, ProbeId, SUN_PROBE_NAME};

#[derive(Default)]
pub struct HardCases {
    /// (probe, order, exact known) → every window's row: the auto window
    /// bisects and every row measures its error, so not per frame.
    rows: Memo<(ProbeId, usize, bool), Vec<WindowRow>>,
}

impl Figure for HardCases {
    fn id(&self) -> FigureId {
        FigureId::new("hard-cases")
    }

    fn needs(&self) -> Needs {
        Needs { exact: true }
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/hard-cases.md")
    }

    fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![("hard-cases rows", self.rows.computed())]
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let state = model.probe();
        let order = model.scene().order;
        let mut action = None;
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("{} at order {order}:", state.probe.name));
            for name in [SUN_PROBE_NAME, shlab_core::assets::DEFAULT_PROBE_NAME] {
                if ui.add_enabled(state.probe.name != name, egui::Button::new(format!("use {name}"))).clicked() {
                    action = Some(Action::OpenProbe(name.to_string()));
                }
            }
        });
        let rows =
            self.rows.get((model.probe_id(), order, state.exact.is_some()), || measure::window_table(state, order));
        // "as used" (the resolved weights) is the window's tooltip, to keep the table narrow.
        table(ui, "windows table", &["window", "min E_L / πL̄", "nrms", "max rel"], |ui| {
            for r in rows {
                // The window's name in its line's colour: the table is the weights plot's legend.
                let colour = line_colour(r.kind);
                ui.colored_label(colour, format!("— {}", r.kind.label()))
                    .on_hover_text(format!("as used: {}", r.window.name()));
                let text = format!("{:+.4}", r.relative_min);
                if r.relative_min < 0.0 {
                    ui.colored_label(MAGENTA, format!("{text} rings"));
                } else {
                    ui.label(text);
                }
                error_cells(ui, r.error.as_ref());
                ui.end_row();
            }
        });
        // The two plots share the height left, side by side.
        let plot_height = ui.available_height().max(super::MIN_PLOT);
        let half = ((ui.available_width() - ui.spacing().item_spacing.x) / 2.0).max(super::MIN_PLOT);
        ui.horizontal(|ui| {
            price_ui(ui, rows, half, plot_height);
            weights_ui(ui, rows, order, half, plot_height);
        });
        action
    }
}

/// One colour per window, told apart also by lightness (the table lists them).
fn line_colour(kind: shlab_core::sh::WindowKind) -> egui::Color32 {
    const COLOURS: [egui::Color32; 7] = [
        egui::Color32::from_rgb(230, 230, 230),
        egui::Color32::from_rgb(86, 180, 233),
        egui::Color32::from_rgb(230, 159, 0),
        egui::Color32::from_rgb(0, 158, 115),
        egui::Color32::from_rgb(240, 228, 66),
        egui::Color32::from_rgb(213, 94, 0),
        egui::Color32::from_rgb(204, 121, 167),
    ];
    let i = shlab_core::sh::WindowKind::ALL.iter().position(|(k, _)| *k == kind).unwrap_or(0);
    COLOURS[i % COLOURS.len()]
}

/// Each window's weights w_l, band by band.
fn weights_ui(ui: &mut egui::Ui, rows: &[WindowRow], order: usize, width: f32, height: f32) {
    Plot::new("window weights")
        .width(width)
        .height(height)
        // No legend over the curves: the table above names each colour.
        .include_y(0.0)
        .include_y(1.05)
        .x_axis_label("band l")
        .y_axis_label("w_l")
        .show(ui, |p| {
            for r in rows {
                let pts: PlotPoints = (0..=order.max(1)).map(|l| [l as f64, r.window.weight(l)]).collect();
                p.line(Line::new(r.kind.label(), pts).color(line_colour(r.kind)));
            }
        });
}

/// Per window, three bars: min E_L / (π·mean L) in % (certified; below 0 it
/// rings), nrms in % and max relative error in % ÷ 10 (one scale for all).
fn price_ui(ui: &mut egui::Ui, rows: &[WindowRow], width: f32, height: f32) {
    let series = |name: &str, offset: f64, value: &dyn Fn(&WindowRow) -> Option<f64>| {
        let bars: Vec<Bar> = rows
            .iter()
            .enumerate()
            .filter_map(|(i, r)| value(r).map(|v| Bar::new(i as f64 + offset, v).name(r.kind.label()).width(0.25)))
            .collect();
        BarChart::new(name.to_string(), bars)
    };
    let labels: Vec<String> = rows.iter().map(|r| r.kind.name().to_string()).collect();
    Plot::new("price of non-negativity")
        .width(width)
        .height(height)
        .legend(super::plot::legend())
        .x_axis_formatter(move |mark, _| {
            let i = mark.value.round();
            if (mark.value - i).abs() < 1e-6 && i >= 0.0 {
                labels.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_axis_label("%")
        .show(ui, |p| {
            p.bar_chart(series("min E_L/πL̄", -0.27, &|r| Some(100.0 * r.relative_min)).color(MAGENTA));
            p.bar_chart(series("nrms", 0.0, &|r| r.error.as_ref().map(|e| 100.0 * e.nrms[3])));
            p.bar_chart(series("max rel ÷ 10", 0.27, &|r| r.error.as_ref().map(|e| 10.0 * e.max_rel[3])));
        });
}
