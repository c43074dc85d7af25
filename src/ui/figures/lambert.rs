//! `lambert-filter`: Â_l / π for l ≤ 16 beside the current window's w_l.

use super::plot::{BLUE, ORANGE};
use super::{Action, Figure};
use crate::lesson::FigureId;
use crate::model::Model;
use crate::sh;
use eframe::egui;
use egui_plot::{Bar, BarChart, Legend, Line, Plot, PlotPoints};

/// Highest band drawn.
const BANDS: usize = 16;

/// Nothing to cache: 17 values of a closed form.
pub struct Lambert;

impl Figure for Lambert {
    fn id(&self) -> FigureId {
        FigureId::new("lambert-filter")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../lessons/figures/lambert-filter.md")
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let window = model.window();
        let a: Vec<Bar> =
            (0..=BANDS).map(|l| Bar::new(l as f64, sh::clamped_cosine(l) / std::f64::consts::PI).width(0.6)).collect();
        let w: PlotPoints = (0..=BANDS).map(|l| [l as f64, window.weight(l)]).collect();
        Plot::new("lambert")
            .height(ui.available_height().max(super::MIN_PLOT))
            .legend(Legend::default())
            .x_axis_label("band l")
            // Every band numbered (the automatic spacing labels only a few).
            .x_grid_spacer(egui_plot::uniform_grid_spacer(|_| [8.0, 4.0, 1.0]))
            .show(ui, |p| {
                p.bar_chart(BarChart::new("Â_l / π", a).color(ORANGE));
                p.line(Line::new(format!("window w_l: {}", window.name()), w).color(BLUE));
            });
        None
    }
}
