//! `lambert-filter`: Â_l / π for l ≤ 16 beside the current window's w_l,
//! and the kernel itself: max(0, cos θ) beside its order-L reconstruction
//! Σ w_l A_l Y_l0(θ), with A_l and Â_l = √(4π/(2l+1))·A_l for the bands shown.

use super::plot::{BLUE, ORANGE};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Bar, BarChart, Line, Plot, PlotPoints};
use shlab_core::lesson::FigureId;
use shlab_core::model::Model;
use shlab_core::model::measurements::{KERNEL_SAMPLES, cosine_kernel, cosine_lobe};
use shlab_core::sh;

/// Highest band drawn.
const BANDS: usize = 16;

/// Nothing to cache: 17 values of a closed form.
pub struct Lambert;

impl Figure for Lambert {
    fn id(&self) -> FigureId {
        FigureId::new("lambert-filter")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/lambert-filter.md")
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let window = model.window();
        let a: Vec<Bar> =
            (0..=BANDS).map(|l| Bar::new(l as f64, sh::clamped_cosine(l) / std::f64::consts::PI).width(0.6)).collect();
        let w: PlotPoints = (0..=BANDS).map(|l| [l as f64, window.weight(l)]).collect();
        let order = model.scene().order;
        let text: Vec<String> = (0..=order.min(4))
            .map(|l| format!("A_{l} = {:.4}, Â_{l} = {:.4}", cosine_lobe(l), sh::clamped_cosine(l)))
            .collect();
        ui.label(text.join(" · "));
        let height = (ui.available_height() / 2.0).max(super::MIN_PLOT / 2.0);
        let angle = |i: usize| std::f64::consts::PI * i as f64 / KERNEL_SAMPLES as f64;
        let exact: PlotPoints =
            (0..=KERNEL_SAMPLES).map(|i| [angle(i).to_degrees(), angle(i).cos().max(0.0)]).collect();
        let rebuilt: PlotPoints =
            (0..=KERNEL_SAMPLES).map(|i| [angle(i).to_degrees(), cosine_kernel(order, &window, angle(i))]).collect();
        let kernel = Plot::new("kernel")
            .height(height)
            .legend(super::plot::legend())
            .x_axis_label("θ from the normal (degrees)")
            .show(ui, |p| {
                p.line(Line::new("max(0, cos θ)", exact).color(BLUE));
                p.line(Line::new(format!("order {order}, window {}", window.name()), rebuilt).color(ORANGE));
            });
        crate::ui::marks::place(ui, "kernel plot", kernel.response.rect);
        Plot::new("lambert")
            .height(height)
            .legend(super::plot::legend())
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
