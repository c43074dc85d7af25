//! The pixel under the cursor: which surface point it shows, and the value
//! of every term of the illumination equation there (the same arithmetic
//! as shaders/scene.wgsl, on the CPU, for the lesson that names the terms).

use super::{Effects, LightKind, Mesh, Scene};
use glam::{Vec3, Vec4};

/// A surface point seen through a pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub position: [f32; 3],
    /// Interpolated unit normal of the front face the ray hits.
    pub normal: [f32; 3],
}

/// The first triangle of `mesh` along the ray through `ndc` (−1..1, y up)
/// of the scene's camera, for a viewport of `aspect` = width / height.
pub fn pick(scene: &Scene, mesh: &Mesh, aspect: f32, ndc: [f32; 2]) -> Option<Hit> {
    let inverse = scene.camera.view_projection(aspect).inverse();
    let unproject = |z: f32| {
        let p = inverse * Vec4::new(ndc[0], ndc[1], z, 1.0);
        p.truncate() / p.w
    };
    let origin = Vec3::from(scene.camera.eye());
    let direction = (unproject(1.0) - unproject(0.0)).normalize();
    let mut best: Option<(f32, usize, f32, f32)> = None;
    for (t, tri) in mesh.indices.chunks_exact(3).enumerate() {
        let [a, b, c] = [0, 1, 2].map(|i| Vec3::from(mesh.vertices[tri[i] as usize].position));
        // Möller–Trumbore.
        let (e1, e2) = (b - a, c - a);
        // Back faces are culled by the renderer: the ray sees a triangle
        // only from its front (counter-clockwise) side.
        if e1.cross(e2).dot(direction) >= 0.0 {
            continue;
        }
        let p = direction.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-12 {
            continue;
        }
        let s = origin - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = direction.dot(q) / det;
        let distance = e2.dot(q) / det;
        if u < 0.0 || v < 0.0 || u + v > 1.0 || distance <= 1e-4 {
            continue;
        }
        if best.is_none_or(|(d, ..)| distance < d) {
            best = Some((distance, t, u, v));
        }
    }
    let (distance, t, u, v) = best?;
    let tri = &mesh.indices[3 * t..3 * t + 3];
    let [na, nb, nc] = [0, 1, 2].map(|i| Vec3::from(mesh.vertices[tri[i] as usize].normal));
    let normal = (na * (1.0 - u - v) + nb * u + nc * v).normalize();
    Some(Hit { position: (origin + direction * distance).into(), normal: normal.into() })
}

/// One light's part of the equation at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTerm {
    pub f_att: f32,
    /// max(N·L, 0).
    pub n_dot_l: f32,
    /// (R·V) for Phong or (N·H) for Blinn, clamped at 0.
    pub cosine: f32,
    /// f_att I_i k_d (N·L) · albedo.
    pub diffuse: [f32; 3],
    /// f_att I_i k_s cosine^m.
    pub specular: [f32; 3],
}

/// Every term of I = I_a k_a + Σ f_att I_i [k_d (N·L_i) + k_s (R_i·V)^m]
/// at `hit`, for the terms `scene.effects` has on (others are 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Terms {
    pub ambient: [f32; 3],
    pub lights: Vec<LightTerm>,
}

impl Terms {
    /// The sum of the terms (before exposure).
    pub fn total(&self) -> [f32; 3] {
        let mut t = self.ambient;
        for l in &self.lights {
            for k in 0..3 {
                t[k] += l.diffuse[k] + l.specular[k];
            }
        }
        t
    }
}

pub fn terms_at(scene: &Scene, hit: &Hit) -> Terms {
    let e = scene.effects;
    let m = &scene.material;
    let n = Vec3::from(hit.normal);
    let p = Vec3::from(hit.position);
    let view = (Vec3::from(scene.camera.eye()) - p).normalize();
    let albedo = Vec3::from(m.color);
    let ambient = if e.contains(Effects::AMBIENT) { Vec3::from(scene.ambient) * m.ka * albedo } else { Vec3::ZERO };
    let lights = scene
        .lights
        .iter()
        .filter(|l| l.enabled)
        .map(|light| {
            let (l, f_att) = match light.kind {
                LightKind::Point => {
                    let to_light = Vec3::from(light.position) - p;
                    let d = to_light.length();
                    (to_light / d.max(1e-6), light.attenuation_at(d))
                }
                LightKind::Directional => (Vec3::from(light.position).normalize(), 1.0),
            };
            let n_dot_l = n.dot(l).max(0.0);
            let cosine = if e.contains(Effects::BLINN) {
                n.dot((l + view).normalize()).max(0.0)
            } else {
                (2.0 * n.dot(l) * n - l).dot(view).max(0.0)
            };
            let intensity = Vec3::from(light.color) * light.intensity;
            let diffuse =
                if e.contains(Effects::DIFFUSE) { f_att * intensity * m.kd * n_dot_l * albedo } else { Vec3::ZERO };
            let highlight = if cosine > 0.0 && n_dot_l > 0.0 { cosine.powf(m.shininess) } else { 0.0 };
            let specular =
                if e.contains(Effects::SPECULAR) { f_att * intensity * m.ks * highlight } else { Vec3::ZERO };
            LightTerm { f_att, n_dot_l, cosine, diffuse: diffuse.into(), specular: specular.into() }
        })
        .collect();
    Terms { ambient: ambient.into(), lights }
}
