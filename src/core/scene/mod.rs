//! What is shown: mesh, material, lights, camera, the environment's pose,
//! the SH order and window, and the [`Effects`] that are on.
//!
//! A `Scene` is plain data. The renderer turns `scene.effects` into one
//! shader variant, bind group layout and pipeline; nothing else decides
//! what gets computed.

pub mod bindings;
mod effects;
mod mesh;
mod pick;
mod teapot;

pub use bindings::Bindings;
pub use effects::Effects;
pub use mesh::{Mesh, MeshKind, Vertex};
pub use pick::{Hit, LightTerm, Terms, pick, terms_at};

use crate::sh::Window;

/// Phong material of the lecture's illumination equation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub ka: f32,
    pub kd: f32,
    pub ks: f32,
    /// Phong exponent m, 1..=10000.
    pub shininess: f32,
    /// Albedo colour (linear RGB) that k_a and k_d scale.
    pub color: [f32; 3],
}

impl Default for Material {
    fn default() -> Self {
        Material { ka: 0.15, kd: 0.8, ks: 0.4, shininess: 32.0, color: [1.0, 1.0, 1.0] }
    }
}

/// Largest Phong exponent the UI offers; the shader clamps there too.
pub const MAX_SHININESS: f32 = 10_000.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightKind {
    /// `position` is a point in world space.
    Point,
    /// `position` is the direction *towards* the light.
    Directional,
}

/// One light: I_i with attenuation f_att = 1 / (a + b·d + c·d²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    pub kind: LightKind,
    pub position: [f32; 3],
    pub color: [f32; 3],
    pub intensity: f32,
    /// (a, b, c) of f_att; directional lights ignore it.
    pub attenuation: [f32; 3],
    pub enabled: bool,
}

impl Light {
    pub fn point(position: [f32; 3], intensity: f32) -> Self {
        Light {
            kind: LightKind::Point,
            position,
            color: [1.0; 3],
            intensity,
            attenuation: [1.0, 0.0, 0.0],
            enabled: true,
        }
    }

    /// f_att at distance d (1 for directional lights).
    pub fn attenuation_at(&self, d: f32) -> f32 {
        match self.kind {
            LightKind::Directional => 1.0,
            LightKind::Point => {
                let [a, b, c] = self.attenuation;
                1.0 / (a + b * d + c * d * d).max(1e-6)
            }
        }
    }
}

/// At most this many lights (a fixed-size uniform array).
pub const MAX_LIGHTS: usize = 4;

/// An orbit camera around `target`: yaw about +Y, pitch above the horizon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
    pub target: [f32; 3],
    /// Vertical field of view in radians.
    pub fov_y: f32,
}

impl Default for Camera {
    fn default() -> Self {
        // Looking along −Z (forward) from in front of the object.
        Camera { yaw: 0.0, pitch: 0.0, distance: 3.2, target: [0.0; 3], fov_y: 45f32.to_radians() }
    }
}

impl Camera {
    /// The default camera turned to `yaw` and `pitch` (degrees, as the
    /// lessons, the URL hash and the settings give them; pitch clamped as
    /// [`Camera::orbit`] clamps it) at `distance` from the target.
    pub fn from_degrees(yaw: f32, pitch: f32, distance: f32) -> Camera {
        let mut camera = Camera { yaw: yaw.to_radians(), ..Default::default() };
        camera.orbit(0.0, pitch.to_radians());
        camera.zoom(distance / camera.distance);
        camera
    }

    /// Eye position in world space. yaw = 0, pitch = 0 puts the eye on +Z
    /// looking along −Z.
    pub fn eye(&self) -> [f32; 3] {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let t = self.target;
        [t[0] + self.distance * cp * sy, t[1] + self.distance * sp, t[2] + self.distance * cp * cy]
    }

    /// Column-major view-projection matrix (wgpu clip space, depth 0..1).
    pub fn view_projection(&self, aspect: f32) -> glam::Mat4 {
        use glam::{Mat4, Vec3, Vec4};
        let eye = Vec3::from(self.eye());
        // Right-handed look-at: the camera looks along −z of its frame.
        let f = (Vec3::from(self.target) - eye).normalize();
        let s = f.cross(Vec3::Y).normalize();
        let u = s.cross(f);
        let view = Mat4::from_cols(
            Vec4::new(s.x, u.x, -f.x, 0.0),
            Vec4::new(s.y, u.y, -f.y, 0.0),
            Vec4::new(s.z, u.z, -f.z, 0.0),
            Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
        );
        // Perspective to wgpu clip space (depth 0 at near, 1 at far).
        let (near, far) = (0.05, 100.0);
        let h = 1.0 / (0.5 * self.fov_y).tan();
        let w = h / aspect.max(1e-3);
        let r = far / (near - far);
        let proj = Mat4::from_cols(
            Vec4::new(w, 0.0, 0.0, 0.0),
            Vec4::new(0.0, h, 0.0, 0.0),
            Vec4::new(0.0, 0.0, r, -1.0),
            Vec4::new(0.0, 0.0, r * near, 0.0),
        );
        proj * view
    }

    /// Drag to orbit; pitch stays short of the poles.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx;
        self.pitch = (self.pitch + dy).clamp(-1.5, 1.5);
    }

    /// Wheel to zoom, multiplicatively.
    pub fn zoom(&mut self, factor: f32) {
        self.distance = (self.distance * factor).clamp(1.2, 20.0);
    }
}

/// The turn of the probe, in radians, about the world's axes (+Y up, −Z
/// forward, +X right): first `roll` about the forward axis −Z, then `pitch`
/// about +X, then `yaw` about +Y, each right-handed. A light that was at
/// world direction d ends at R·d with R = R_Y(yaw)·R_X(pitch)·R_−Z(roll).
///
/// Turning the lighting, not the normals, is the point of the "SH lighting
/// in games" slide: R acts on the coefficients band by band
/// (`sh::rotation`), so M and every exported number change with it, while
/// the background, the reflection and the exact map are looked up at R⁻¹·d.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProbeRotation {
    pub yaw: f32,
    pub pitch: f32,
    pub roll: f32,
}

impl ProbeRotation {
    /// A turn about +Y only (what "turn the probe" spins).
    pub fn yaw(yaw: f32) -> ProbeRotation {
        ProbeRotation { yaw, ..Default::default() }
    }

    /// Whether nothing is turned.
    pub fn is_identity(&self) -> bool {
        *self == ProbeRotation::default()
    }

    /// R in the world frame (row-major, acting on column vectors).
    pub fn world_matrix(&self) -> crate::sh::rotation::Matrix3 {
        use crate::sh::rotation::{axis_angle, multiply};
        let yaw = axis_angle([0.0, 1.0, 0.0], self.yaw as f64);
        let pitch = axis_angle([1.0, 0.0, 0.0], self.pitch as f64);
        let roll = axis_angle([0.0, 0.0, -1.0], self.roll as f64);
        multiply(&yaw, &multiply(&pitch, &roll))
    }

    /// Each angle wrapped into −π..π (the sliders' range); one already in
    /// it is kept as it is (wrapping would round it by an ulp of π).
    pub fn wrapped(self) -> ProbeRotation {
        ProbeRotation { yaw: wrap_angle(self.yaw), pitch: wrap_angle(self.pitch), roll: wrap_angle(self.roll) }
    }
}

/// An angle in radians wrapped into −π..π (the sliders' range); one already
/// in it is kept as it is (wrapping would round it by an ulp of π).
pub fn wrap_angle(a: f32) -> f32 {
    let pi = std::f32::consts::PI;
    if (-pi..pi).contains(&a) { a } else { (a + pi).rem_euclid(std::f32::consts::TAU) - pi }
}

/// Everything the renderer needs to draw one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub mesh: MeshKind,
    pub material: Material,
    /// I_a of the ambient term.
    pub ambient: [f32; 3],
    pub lights: Vec<Light>,
    pub camera: Camera,
    pub effects: Effects,
    /// SH order 0..=16 shown (the projection is kept at the maximum).
    pub order: usize,
    pub window: Window,
    /// How the probe (the lighting) is turned: its coefficients, the
    /// background, the reflection and the exact map all follow it.
    pub probe_rotation: ProbeRotation,
    /// Linear exposure of the image-based terms (SH and exact irradiance,
    /// reflection, background): chosen for the probe, it leaves the point and
    /// directional lights and the ambient term as they are.
    pub exposure: f32,
    /// Bump height scale (0 = flat).
    pub bump_strength: f32,
    /// Error view: relative error mapped to the top of the colour scale.
    pub error_range: f32,
    /// Split view: where the divider stands, as a fraction of the
    /// viewport's width from its left edge (exact to the left, SH to the right).
    pub split: f32,
}

/// Highest order the app shows and the GPU evaluates.
pub const MAX_ORDER: usize = 16;

impl Scene {
    /// The scene SH Lab starts on and every lesson opens on before its own
    /// `[scene]`: the defaults without the ambient term (k_a = 0: with a
    /// probe, the probe's lighting is the ambient).
    pub fn fresh() -> Scene {
        Scene { material: Material { ka: 0.0, ..Material::default() }, ..Scene::default() }
    }
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            mesh: MeshKind::Sphere,
            material: Material::default(),
            ambient: [1.0; 3],
            lights: vec![Light::point([2.0, 2.0, 3.0], 1.0)],
            camera: Camera::default(),
            effects: Effects::AMBIENT | Effects::DIFFUSE | Effects::SPECULAR,
            order: 2,
            window: Window::None,
            probe_rotation: ProbeRotation::default(),
            exposure: 1.0,
            bump_strength: 0.5,
            split: 0.5,
            error_range: 0.25,
        }
    }
}
