//! `phong-terms` and `light-terms`: the illumination equation along one
//! line across the sphere, as the viewport's camera sees it. `phong-terms`
//! plots its terms (ambient, diffuse, specular and their sum);
//! `light-terms` what each light adds (its diffuse and specular together).
//! The values are [`shlab_core::scene::terms_at`]'s, the same arithmetic
//! as the shader, at points of the unit sphere on its horizontal great
//! circle facing the camera.

use super::plot::{BLUE, GREEN, ORANGE};
use super::{Action, Figure};
use eframe::egui;
use egui_plot::{Line, Plot, PlotPoints};
use shlab_core::lesson::FigureId;
use shlab_core::model::Model;
use shlab_core::scene::{Hit, Scene, terms_at};

/// Points along the line.
const SAMPLES: usize = 241;

/// Which split of the equation the figure plots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Split {
    /// Ambient, diffuse, specular.
    Terms,
    /// One curve per light.
    Lights,
}

pub struct LightingLine(pub Split);

fn mean(v: [f32; 3]) -> f64 {
    f64::from(v[0] + v[1] + v[2]) / 3.0
}

/// Surface point of the unit sphere at `s` (−1..1) across the camera's
/// view, limb to limb, on the great circle through the point facing the
/// eye and the first light's highlight (the half vector of the light and
/// the eye), so the line crosses the highlight; horizontal without lights.
fn point(scene: &Scene, s: f64) -> Hit {
    let unit = |v: [f32; 3]| {
        let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt().max(1e-12);
        v.map(|x| x / len)
    };
    let dot = |a: [f32; 3], b: [f32; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let eye = unit(scene.camera.eye());
    // +Y × eye: the camera's right, horizontal.
    let right = if eye[0].abs() + eye[2].abs() > 1e-6 { unit([eye[2], 0.0, -eye[0]]) } else { [1.0, 0.0, 0.0] };
    let side = scene
        .lights
        .iter()
        .find(|l| l.enabled)
        .map(|l| {
            let h = unit([0, 1, 2].map(|k| unit(l.position)[k] + eye[k]));
            [0, 1, 2].map(|k| h[k] - dot(h, eye) * eye[k])
        })
        .filter(|v| dot(*v, *v) > 1e-6)
        .map(|v| {
            let v = unit(v);
            // Left to right as seen: the side's right-hand half first.
            if dot(v, right) < 0.0 { v.map(|x| -x) } else { v }
        })
        .unwrap_or(right);
    let angle = (s * std::f64::consts::FRAC_PI_2) as f32;
    let n = unit([0, 1, 2].map(|k| eye[k] * angle.cos() + side[k] * angle.sin()));
    Hit { position: n, normal: n }
}

impl Figure for LightingLine {
    fn id(&self) -> FigureId {
        FigureId::new(match self.0 {
            Split::Terms => "phong-terms",
            Split::Lights => "light-terms",
        })
    }

    fn caption(&self) -> &'static str {
        match self.0 {
            Split::Terms => include_str!("../../../../lessons/figures/phong-terms.md"),
            Split::Lights => include_str!("../../../../lessons/figures/light-terms.md"),
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Option<Action> {
        let scene = model.scene();
        let at: Vec<(f64, shlab_core::scene::Terms)> = (0..SAMPLES)
            .map(|i| -1.0 + 2.0 * i as f64 / (SAMPLES - 1) as f64)
            .map(|s| (s, terms_at(scene, &point(scene, s))))
            .collect();
        let curve = |f: &dyn Fn(&shlab_core::scene::Terms) -> f64| -> PlotPoints {
            at.iter().map(|(s, t)| [*s, f(t)]).collect()
        };
        let colours = [ORANGE, BLUE, GREEN, egui::Color32::from_rgb(200, 90, 200)];
        let height = ui.available_height().max(super::MIN_PLOT);
        let m = scene.material.shininess;
        let plot = Plot::new(self.id().as_str())
            .height(height)
            .legend(super::plot::legend())
            .x_axis_label("across the sphere, limb to limb (−1 … +1)")
            .show(ui, |p| match self.0 {
                Split::Terms => {
                    p.line(Line::new("ambient I_a k_a", curve(&|t| mean(t.ambient))).color(colours[3]));
                    let diffuse = |t: &shlab_core::scene::Terms| t.lights.iter().map(|l| mean(l.diffuse)).sum::<f64>();
                    let specular =
                        |t: &shlab_core::scene::Terms| t.lights.iter().map(|l| mean(l.specular)).sum::<f64>();
                    p.line(Line::new("diffuse Σ k_d (N·L)", curve(&diffuse)).color(BLUE));
                    p.line(Line::new(format!("specular Σ k_s (R·V)^{m:.0}"), curve(&specular)).color(ORANGE));
                    p.line(Line::new("sum I", curve(&|t| mean(t.total()))).color(egui::Color32::GRAY));
                }
                Split::Lights => {
                    let lights = at.first().map_or(0, |(_, t)| t.lights.len());
                    for k in 0..lights {
                        let light = |t: &shlab_core::scene::Terms| {
                            t.lights.get(k).map_or(0.0, |l| mean(l.diffuse) + mean(l.specular))
                        };
                        p.line(
                            Line::new(format!("light {}: f_att I (k_d N·L + k_s (R·V)^m)", k + 1), curve(&light))
                                .color(colours[k % 3]),
                        );
                    }
                    p.line(Line::new("ambient", curve(&|t| mean(t.ambient))).color(colours[3]));
                    p.line(Line::new("sum I", curve(&|t| mean(t.total()))).color(egui::Color32::GRAY));
                }
            });
        crate::ui::marks::place(ui, self.id().as_str(), plot.response.rect);
        None
    }
}
