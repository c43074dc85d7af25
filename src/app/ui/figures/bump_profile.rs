//! `bump-profile`: Blinn's bump mapping along one line of a flat patch
//! facing up: the height field h(u), the normals it perturbs, and the
//! irradiance each perturbed normal looks up in the loaded probe's
//! order-2 SH, beside the flat normal's. The height field is the shader's
//! (shaders/scene.wgsl, `bumped_normal`): h = sin(2πku) sin(2πkv) / (2πk),
//! k = 8, along the line v = 1/(4k) where sin(2πkv) = 1.

use super::plot::{BLUE, GREEN, ORANGE};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Arrows, Line, Plot, PlotPoints};
use shlab_core::lesson::FigureId;
use shlab_core::model::Model;
use shlab_core::sh;

/// Bumps per unit of uv, as in the shader.
const K: f64 = 8.0;
/// Points along the line (two bumps: u from 0 to 2/k).
const SAMPLES: usize = 161;
/// Normals drawn.
const ARROWS: usize = 17;

pub struct BumpProfile;

/// The perturbed normal at u (world frame, the patch facing +Y, tangent
/// +X): n' = normalize(n − s·∂h/∂u·t) on the line where ∂h/∂v = 0.
pub fn bumped(u: f64, strength: f64) -> [f64; 3] {
    let w = 2.0 * std::f64::consts::PI * K;
    let (x, y) = (-strength * (w * u).cos(), 1.0);
    let len = (x * x + y * y).sqrt();
    [x / len, y / len, 0.0]
}

impl Figure for BumpProfile {
    fn id(&self) -> FigureId {
        FigureId::new("bump-profile")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/bump-profile.md")
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let s = f64::from(model.scene().bump_strength);
        let w = 2.0 * std::f64::consts::PI * K;
        let span = 2.0 / K;
        let u = |i: usize, n: usize| span * i as f64 / (n - 1) as f64;
        // Heights drawn 4× taller than they are, so the bumps read.
        let scale = 4.0 * s.max(0.25);
        let height: PlotPoints = (0..SAMPLES).map(|i| [u(i, SAMPLES), scale * (w * u(i, SAMPLES)).sin() / w]).collect();
        let (mut at, mut tips) = (Vec::new(), Vec::new());
        for i in 0..ARROWS {
            let x = u(i, ARROWS);
            let n = bumped(x, s);
            let base = [x, scale * (w * x).sin() / w];
            at.push(base);
            tips.push([base[0] + 0.03 * n[0], base[1] + 0.03 * n[1]]);
        }
        // E of a world normal from the probe's order-2 SH: probe = (Z, −X, Y).
        let e = sh::irradiance_coefficients(model.radiance(), 2, &model.window());
        let irradiance = |n: [f64; 3]| {
            let v = sh::evaluate(&e, [n[2], -n[0], n[1]]);
            (v[0] + v[1] + v[2]) / 3.0
        };
        let flat = irradiance([0.0, 1.0, 0.0]);
        let bumped_e: PlotPoints =
            (0..SAMPLES).map(|i| [u(i, SAMPLES), irradiance(bumped(u(i, SAMPLES), s)) / flat.max(1e-12)]).collect();
        let half = (ui.available_height() / 2.0).max(super::MIN_PLOT / 2.0);
        // The normals' tips in the bounds too (they stick out above the bumps).
        let (low, high) = tips.iter().fold((0.0f64, 0.0f64), |(l, h), t| (l.min(t[1]), h.max(t[1])));
        let plot = Plot::new("bump height").height(half).legend(super::plot::legend()).data_aspect(1.0);
        plot.include_y(low - 0.02).include_y(high + 0.02).show(ui, |p| {
            p.line(Line::new(format!("height h(u), drawn ×{scale:.1}"), height).color(GREEN));
            p.arrows(Arrows::new(format!("perturbed normal, strength {s:.2}"), at, tips).color(BLUE));
        });
        let plot = Plot::new("bump irradiance")
            .height(half)
            .legend(super::plot::legend())
            .x_axis_label("u along the patch (two bumps)")
            .show(ui, |p| {
                p.line(Line::new("E(n') / E(flat n), order-2 SH of the probe", bumped_e).color(ORANGE));
                p.line(Line::new("flat", PlotPoints::from(vec![[0.0, 1.0], [span, 1.0]])).color(egui::Color32::GRAY));
            });
        crate::ui::marks::place(ui, "bump-profile", plot.response.rect);
        None
    }
}
