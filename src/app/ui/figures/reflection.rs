//! `reflection-vector`: Blinn and Newell's lookup on a 2D cut through the
//! sphere and the eye: at points of the circle, the normal N, the view
//! direction V toward the eye, and the reflected direction
//! R = 2(N·V)N − V the environment map is read along.

use super::plot::{BLUE, GREEN, ORANGE};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Arrows, Line, Plot, PlotPoints, Points};
use shlab_core::lesson::FigureId;
use shlab_core::model::Model;

/// Points of the circle where the vectors are drawn.
const POINTS: usize = 7;
/// Length of the drawn N and R (the sphere's radius is 1).
const ARROW: f64 = 0.8;

pub struct Reflection;

/// R = 2(N·V)N − V in the plane.
pub fn reflect(n: [f64; 2], v: [f64; 2]) -> [f64; 2] {
    let d = n[0] * v[0] + n[1] * v[1];
    [2.0 * d * n[0] - v[0], 2.0 * d * n[1] - v[1]]
}

impl Figure for Reflection {
    fn id(&self) -> FigureId {
        FigureId::new("reflection-vector")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/reflection-vector.md")
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        // The cut through the eye and the sphere's centre, the eye on +y.
        let d = f64::from(model.scene().camera.distance);
        let eye = [0.0, d];
        let circle: PlotPoints =
            (0..=128).map(|i| std::f64::consts::TAU * i as f64 / 128.0).map(|a| [a.cos(), a.sin()]).collect();
        let (mut at, mut n_tips, mut r_tips, mut v_tips) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        // Points the eye sees: within the visible cap, |angle from +y| < acos(1/d).
        let cap = (1.0 / d).acos() * 0.95;
        for k in 0..POINTS {
            let a = std::f64::consts::FRAC_PI_2 - cap + 2.0 * cap * k as f64 / (POINTS - 1) as f64;
            let p = [a.cos(), a.sin()];
            let to_eye = [eye[0] - p[0], eye[1] - p[1]];
            let len = (to_eye[0] * to_eye[0] + to_eye[1] * to_eye[1]).sqrt();
            let v = [to_eye[0] / len, to_eye[1] / len];
            let r = reflect(p, v);
            at.push(p);
            n_tips.push([p[0] + ARROW * p[0], p[1] + ARROW * p[1]]);
            r_tips.push([p[0] + ARROW * r[0], p[1] + ARROW * r[1]]);
            v_tips.push([p[0] + 0.5 * v[0], p[1] + 0.5 * v[1]]);
        }
        let height = ui.available_height().max(super::MIN_PLOT);
        let plot = Plot::new("reflection-vector").height(height).data_aspect(1.0).legend(super::plot::legend()).show(
            ui,
            |p| {
                p.line(Line::new("the sphere (a cut through the eye)", circle).color(egui::Color32::GRAY));
                p.points(Points::new("eye", vec![eye]).radius(5.0).color(egui::Color32::WHITE));
                p.arrows(Arrows::new("N", at.clone(), n_tips).color(BLUE));
                p.arrows(Arrows::new("V (toward the eye)", at.clone(), v_tips).color(GREEN));
                p.arrows(Arrows::new("R = 2(N·V)N − V: where the map is read", at, r_tips).color(ORANGE));
            },
        );
        crate::ui::marks::place(ui, "reflection-vector", plot.response.rect);
        None
    }
}
