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
    /// A lesson's `rotation`: the probe's yaw, in degrees about world +Y.
    Rotation(f32),
    /// The probe yaw, pitch and roll sliders (radians).
    Turn(crate::scene::ProbeRotation),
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
    /// The probe's layout menu: the shown probe file is read again as this
    /// layout (natively), and so is every probe opened after.
    Layout(crate::probe::LayoutChoice),
}

impl Model {
    /// Reads the shown probe file again with the chosen layout (a bundled
    /// probe or a file path; nothing to read for presets, the generated sun
    /// or, in the browser, a dropped file).
    fn reread_probe(&mut self) {
        let state = &self.state;
        if state.coefficients_only || state.probe.name == super::SUN_PROBE_NAME {
            return;
        }
        let name = state.probe.name.clone();
        self.remembered.retain(|s| s.probe.name != name);
        #[cfg(not(target_arch = "wasm32"))]
        {
            let bytes = crate::assets::bundled_probe(&name).map(<[u8]>::to_vec).or_else(|| std::fs::read(&name).ok());
            match bytes {
                Some(bytes) => self.jobs.load(name, bytes),
                None => self.messages.push(format!("{name}: cannot read it again: open it with the layout chosen")),
            }
        }
        #[cfg(target_arch = "wasm32")]
        self.messages.push(format!("{name}: open the probe again to read it with the layout chosen"));
    }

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
                scene.probe_rotation.yaw = (deg.to_radians() + pi).rem_euclid(std::f32::consts::TAU) - pi;
            }
            Setting::Turn(turn) => {
                let pi = std::f32::consts::PI;
                let wrap = |a: f32| (a + pi).rem_euclid(std::f32::consts::TAU) - pi;
                scene.probe_rotation =
                    crate::scene::ProbeRotation { yaw: wrap(turn.yaw), pitch: wrap(turn.pitch), roll: wrap(turn.roll) };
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
            Setting::Layout(choice) => {
                self.jobs.layout = *choice;
                self.reread_probe();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ProbeState;
    use crate::probe::{Layout, LayoutChoice};

    fn model() -> Model {
        let state = ProbeState::from_coefficients("Grace Cathedral (paper)", &crate::assets::PAPER_PRESETS[0].1);
        let scene = crate::scene::Scene::default();
        Model::new(state, scene, WindowKind::None, std::sync::Arc::new(|| {}), Effects::EXACT_IRRADIANCE)
    }

    #[test]
    fn each_setting_moves_what_its_control_moves() {
        let mut m = model();
        m.apply(&Setting::Order(40));
        assert_eq!(m.scene.order, MAX_ORDER, "the slider's range");
        m.apply(&Setting::Window(WindowKind::Hann));
        assert_eq!(m.window(), crate::sh::Window::Hann((MAX_ORDER + 1) as f64), "resolved at once");
        m.apply(&Setting::Effects(Effects::SH_IRRADIANCE | Effects::EXACT_IRRADIANCE));
        assert_eq!(m.scene.effects, Effects::SH_IRRADIANCE, "a coefficient table has no exact view");
        m.apply(&Setting::Effect(Effects::BACKGROUND, true));
        assert!(m.scene.effects.contains(Effects::BACKGROUND));
        m.apply(&Setting::Rotation(270.0));
        assert!((m.scene.probe_rotation.yaw.to_degrees() + 90.0).abs() < 1e-3, "wrapped into −180..180");
        m.apply(&Setting::Material { ka: Some(2.0), kd: None, ks: None, m: Some(0.0) });
        assert_eq!((m.scene.material.ka, m.scene.material.shininess), (1.0, 1.0), "clamped to the sliders");
        m.apply(&Setting::AddLight);
        let change = LightChange { index: 1, kind: Some(LightKind::Directional), ..Default::default() };
        m.apply(&Setting::Light(change));
        assert_eq!((m.scene.lights.len(), m.scene.lights[1].kind), (2, LightKind::Directional));
        m.apply(&Setting::Layout(LayoutChoice::Forced(Layout::MirrorBall)));
        assert_eq!(m.jobs.layout, LayoutChoice::Forced(Layout::MirrorBall));
    }

    #[test]
    fn a_square_image_is_a_mirror_ball_only_when_chosen() {
        let mut png = Vec::new();
        let img = image::RgbImage::from_pixel(16, 16, image::Rgb([200, 100, 50]));
        img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).expect("encode a PNG");
        let auto = crate::model::state::decode("ball.png", &png).expect("decodes");
        let chosen = crate::model::state::decode_as("ball.png", &png, LayoutChoice::Forced(Layout::MirrorBall))
            .expect("decodes");
        assert_eq!((auto.layout(), chosen.layout()), (Layout::Angular, Layout::MirrorBall));
    }

    /// The controls panel moves the scene only through [`Model::apply`]:
    /// no slider or checkbox writes the fields a [`Setting`] owns.
    #[test]
    fn the_controls_panel_moves_the_scene_through_apply() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/ui/panels/controls.rs");
        let text = std::fs::read_to_string(&path).expect("controls.rs");
        for direct in [
            "&mut scene.order",
            "&mut model.scene.order",
            "&mut model.window_choice",
            "&mut model.scene.mesh",
            "effects.set(",
            "&mut model.scene.probe_rotation",
            "&mut model.spin",
            "&mut model.scene.material",
            "&mut model.scene.bump_strength",
            "lights.push(",
            "set_probe(",
        ] {
            assert!(!text.contains(direct), "controls.rs writes `{direct}` itself instead of calling Model::apply");
        }
        for used in [
            "Setting::Order",
            "Setting::Window",
            "Setting::Mesh",
            "Setting::Effect(",
            "Setting::Probe",
            "Setting::Turn",
            "Setting::Spin",
            "Setting::Exposure",
            "Setting::Material",
            "Setting::Bump",
            "Setting::Light(",
            "Setting::AddLight",
            "Setting::Layout",
        ] {
            assert!(text.contains(used), "controls.rs never applies {used}");
        }
    }
}
