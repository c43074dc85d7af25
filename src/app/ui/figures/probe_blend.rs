//! `probe-blend`: two probes blended along a line, as a game interpolates
//! between the probes an object walks past: E_t(n) of
//! `sh::blend(L_A, L_B, t)` for t from 0 to 1, toward up and toward the
//! horizon. Projection is linear, so each is a straight line from A's
//! value to B's. B is the blend probe chosen under Probe, or the paper's
//! Grace Cathedral table.

use super::plot::{BLUE, ORANGE};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Line, Plot, PlotPoints, Points};
use shlab_core::lesson::FigureId;
use shlab_core::model::Model;
use shlab_core::sh;

/// Values of t drawn.
const STEPS: usize = 21;

pub struct ProbeBlend;

impl Figure for ProbeBlend {
    fn id(&self) -> FigureId {
        FigureId::new("probe-blend")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/probe-blend.md")
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let a = &model.probe().radiance;
        let (name, b) = match model.blend_probe() {
            Some(p) => (p.name.clone(), p.radiance.clone()),
            None => {
                let (n, table) = &shlab_core::assets::PAPER_PRESETS[0];
                (n.to_string(), shlab_core::model::ProbeState::from_coefficients(n, table).radiance)
            }
        };
        let order = 2;
        let window = sh::Window::None;
        let mean = |v: [f64; 3]| (v[0] + v[1] + v[2]) / 3.0;
        // Probe-frame normals: up (+z) and the horizon forward (world −Z = probe −x).
        let normals = [("up", [0.0, 0.0, 1.0], BLUE), ("horizon, forward", [-1.0, 0.0, 0.0], ORANGE)];
        let t_now = f64::from(model.blend_t());
        ui.label(format!("A = {}, B = {name}; the blend now: t = {t_now:.2}", model.probe().probe.name));
        let height = ui.available_height().max(super::MIN_PLOT);
        let plot = Plot::new("probe-blend")
            .height(height)
            .legend(super::plot::legend())
            .x_axis_label("t, from probe A (0) to probe B (1)")
            .show(ui, |p| {
                for (label, n, colour) in normals {
                    let e_at = |t: f64| {
                        mean(sh::evaluate(&sh::irradiance_coefficients(&sh::blend(a, &b, t), order, &window), n))
                    };
                    let line: PlotPoints =
                        (0..STEPS).map(|i| i as f64 / (STEPS - 1) as f64).map(|t| [t, e_at(t)]).collect();
                    p.line(Line::new(format!("E toward {label}"), line).color(colour));
                    p.points(
                        Points::new(format!("now ({label})"), vec![[t_now, e_at(t_now)]]).radius(4.0).color(colour),
                    );
                }
            });
        crate::ui::marks::place(ui, "probe-blend", plot.response.rect);
        None
    }
}
