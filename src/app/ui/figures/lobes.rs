//! `sh-lobes`: |Y_lm| as a polar plot in the vertical plane where the lobe
//! is largest, for any l ≤ 6 and m, with its sign changes counted.

use super::plot::{BLUE, ORANGE};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Plot, PlotPoint, Points};
use shlab_core::lesson::FigureId;
use shlab_core::model::{Memo, Model};
use shlab_core::sh;

/// Highest band the sliders reach.
const MAX_BAND: usize = 6;
/// Points around the loop.
const STEPS: usize = 1440;

/// The plot of one Y_lm.
struct Lobe {
    positive: Vec<PlotPoint>,
    negative: Vec<PlotPoint>,
    sign_changes: usize,
    /// The plane's azimuth φ0.
    phi0: f64,
}

#[derive(Default)]
pub struct Lobes {
    lm: (usize, i32),
    lobe: Memo<(usize, i32), Lobe>,
}

impl Figure for Lobes {
    fn id(&self) -> FigureId {
        FigureId::new("sh-lobes")
    }

    fn caption(&self) -> &'static str {
        include_str!("../../../../lessons/figures/sh-lobes.md")
    }

    fn counters(&self) -> Vec<(&'static str, usize)> {
        vec![("sh-lobes points", self.lobe.computed())]
    }

    fn ui(&mut self, ui: &mut egui::Ui, _: &Model) -> Option<Action> {
        let (l, m) = &mut self.lm;
        ui.horizontal_wrapped(|ui| {
            ui.add(egui::Slider::new(l, 0..=MAX_BAND).text("l"));
            let li = *l as i32;
            *m = (*m).clamp(-li, li);
            ui.add(egui::Slider::new(m, -li..=li).text("m"));
        });
        let (l, m) = self.lm;
        let lobe = self.lobe.get((l, m), || lobe(l, m));
        ui.label(format!(
            "|Y_{l}^{m}| in the vertical plane at φ = {:.0}°: its sign changes {} times on the way round.",
            lobe.phi0.to_degrees(),
            lobe.sign_changes
        ));
        Plot::new("lobes")
            .data_aspect(1.0)
            .height(ui.available_height().max(super::MIN_PLOT))
            .legend(super::plot::legend())
            .show(ui, |p| {
                p.points(Points::new("Y > 0", lobe.positive.as_slice()).color(ORANGE).radius(1.5));
                p.points(Points::new("Y < 0", lobe.negative.as_slice()).color(BLUE).radius(1.5));
            });
        None
    }
}

fn lobe(l: usize, m: i32) -> Lobe {
    // The plane through the up axis where the lobe is largest: φ = 0 for
    // cos mφ, φ = π/(2|m|) for sin |m|φ.
    let phi0 = if m < 0 { std::f64::consts::PI / (2.0 * m.unsigned_abs() as f64) } else { 0.0 };
    let basis = sh::ShBasis::<f64>::new(l);
    let mut y = vec![0.0; basis.len()];
    let (mut positive, mut negative, mut sign_changes) = (Vec::new(), Vec::new(), 0);
    let mut last_sign = 0.0f64;
    for i in 0..STEPS {
        let t = std::f64::consts::TAU * i as f64 / STEPS as f64;
        basis.eval([t.sin() * phi0.cos(), t.sin() * phi0.sin(), t.cos()], &mut y);
        let v = y[sh::index(l, m)];
        let p = PlotPoint::new(v.abs() * t.sin(), v.abs() * t.cos());
        if v >= 0.0 {
            positive.push(p)
        } else {
            negative.push(p)
        }
        // Sign changes around the closed loop (zeros at the poles skipped).
        if v.abs() > 1e-9 {
            if last_sign != 0.0 && v.signum() != last_sign {
                sign_changes += 1;
            }
            last_sign = v.signum();
        }
    }
    Lobe { positive, negative, sign_changes, phi0 }
}
