//! What a student can change, as data: one [`Setting`] per control move.
//!
//! The controls panel and a lesson's `[[step]]` tables both change the
//! scene through [`Model::apply`], so a step does exactly what a student
//! would do with the mouse, and a lesson check measures what the student
//! would see.

use super::Model;
use crate::scene::{Effects, LightKind, MAX_LIGHTS, MAX_ORDER, MAX_SHININESS, MeshKind};
use crate::sh::WindowKind;

/// One light's values a step or the lights panel sets (the rest stay).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightChange {
    /// 0-based index into the scene's lights.
    pub index: usize,
    pub kind: Option<LightKind>,
    pub enabled: Option<bool>,
    pub color: Option<[f32; 3]>,
    pub intensity: Option<f32>,
    /// (a, b, c) of f_att = 1/(a + b·d + c·d²).
    pub attenuation: Option<[f32; 3]>,
    pub position: Option<[f32; 3]>,
}

/// One move of one control.
#[derive(Clone, Debug, PartialEq)]
pub enum Setting {
    /// The order slider (clamped to 0..=[`MAX_ORDER`]).
    Order(usize),
    /// The window menu.
    Window(WindowKind),
    /// The mesh menu.
    Mesh(MeshKind),
    /// Exactly these effects on.
    Effects(Effects),
    /// One effect checkbox.
    Effect(Effects, bool),
    /// A probe button: bundled, paper preset or generated, by name.
    Probe(String),
    /// The probe rotation slider, in degrees about world +Y.
    Rotation(f32),
    /// "turn the probe".
    Spin(bool),
    /// The exposure slider.
    Exposure(f32),
    /// The material sliders (k_a, k_d, k_s in 0..1, m in 1..10000).
    Material { ka: Option<f32>, kd: Option<f32>, ks: Option<f32>, m: Option<f32> },
    /// The bump strength slider (0..2).
    Bump(f32),
    /// A light's row in the lights panel.
    Light(LightChange),
    /// "add light" (up to [`MAX_LIGHTS`]).
    AddLight,
    /// Orbit and zoom in the viewport: yaw°, pitch°, distance.
    Camera([f32; 3]),
}

impl Model {
    /// Performs one control move: the one path the panel and lesson steps share.
    pub fn apply(&mut self, setting: &Setting) {
        let scene = &mut self.scene;
        match setting {
            Setting::Order(o) => scene.order = (*o).min(MAX_ORDER),
            Setting::Window(w) => self.window_choice = *w,
            Setting::Mesh(m) => scene.mesh = *m,
            Setting::Effects(e) => {
                scene.effects = *e;
                if self.state.coefficients_only {
                    scene.effects.set(self.exact_effects, false);
                }
            }
            Setting::Effect(e, on) => {
                let blocked = self.state.coefficients_only && e.intersects(self.exact_effects);
                if !blocked {
                    scene.effects.set(*e, *on);
                }
            }
            Setting::Probe(name) => self.open_named_probe(name),
            Setting::Rotation(deg) => {
                let pi = std::f32::consts::PI;
                scene.environment_rotation = (deg.to_radians() + pi).rem_euclid(std::f32::consts::TAU) - pi;
            }
            Setting::Spin(on) => self.spin = *on,
            Setting::Exposure(x) => scene.exposure = x.clamp(0.001, 100.0),
            Setting::Material { ka, kd, ks, m } => {
                let t = &mut scene.material;
                let unit = |v: Option<f32>, old: f32| v.map_or(old, |v| v.clamp(0.0, 1.0));
                t.ka = unit(*ka, t.ka);
                t.kd = unit(*kd, t.kd);
                t.ks = unit(*ks, t.ks);
                t.shininess = m.map_or(t.shininess, |m| m.clamp(1.0, MAX_SHININESS));
            }
            Setting::Bump(s) => scene.bump_strength = s.clamp(0.0, 2.0),
            Setting::Light(change) => {
                if let Some(light) = scene.lights.get_mut(change.index) {
                    light.kind = change.kind.unwrap_or(light.kind);
                    light.enabled = change.enabled.unwrap_or(light.enabled);
                    light.color = change.color.unwrap_or(light.color);
                    light.intensity = change.intensity.map_or(light.intensity, |i| i.clamp(0.0, 10.0));
                    light.attenuation = change.attenuation.map_or(light.attenuation, |a| a.map(|v| v.clamp(0.0, 10.0)));
                    light.position = change.position.unwrap_or(light.position);
                }
            }
            Setting::AddLight => {
                if scene.lights.len() < MAX_LIGHTS {
                    scene.lights.push(crate::scene::Light::point([-2.0, 1.0, 2.0], 0.8));
                }
            }
            Setting::Camera([yaw, pitch, distance]) => {
                let mut camera = crate::scene::Camera { yaw: yaw.to_radians(), ..Default::default() };
                camera.orbit(0.0, pitch.to_radians());
                camera.zoom(distance / camera.distance);
                scene.camera = camera;
            }
        }
        self.refresh();
    }
}
