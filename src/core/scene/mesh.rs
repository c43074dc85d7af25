//! Meshes: UV sphere, torus, a plane for bump mapping, the Utah teapot, and
//! a few of them together on a floor (one SH probe lighting several objects).
//! Each vertex carries a tangent along +u and a uv for the bump height map.

use super::teapot;
use std::f32::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshKind {
    Sphere,
    Torus,
    Plane,
    Teapot,
    Objects,
}

impl MeshKind {
    pub const ALL: [MeshKind; 5] =
        [MeshKind::Sphere, MeshKind::Torus, MeshKind::Plane, MeshKind::Teapot, MeshKind::Objects];

    /// "sphere", "torus", "plane", "teapot", "objects" (serde's names).
    pub fn name(self) -> &'static str {
        crate::names::name(&self)
    }

    pub fn from_name(name: &str) -> Option<MeshKind> {
        crate::names::parse(name)
    }

    /// Every name, for messages: "sphere, torus, …".
    pub fn names() -> String {
        MeshKind::ALL.map(MeshKind::name).join(", ")
    }

    /// Parses a name, or says which names there are (a clap value parser).
    pub fn parse(name: &str) -> Result<MeshKind, String> {
        MeshKind::from_name(name).ok_or_else(|| format!("unknown mesh '{name}' ({})", MeshKind::names()))
    }
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// Unit tangent along increasing u.
    pub tangent: [f32; 3],
    pub uv: [f32; 2],
}

/// An indexed triangle list.
#[derive(Clone, Debug)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

fn normalize(v: [f32; 3]) -> [f32; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if n > 1e-20 { [v[0] / n, v[1] / n, v[2] / n] } else { [0.0, 1.0, 0.0] }
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// Triangles of a (rows+1)×(cols+1) vertex grid starting at `base`,
/// counter-clockwise (front-facing) seen from the side where columns run
/// to the right and rows run down.
fn grid_indices(base: u32, rows: u32, cols: u32, indices: &mut Vec<u32>) {
    for r in 0..rows {
        for c in 0..cols {
            let i0 = base + r * (cols + 1) + c;
            let i1 = i0 + 1;
            let i2 = i0 + cols + 1;
            let i3 = i2 + 1;
            indices.extend_from_slice(&[i0, i2, i3, i0, i3, i1]);
        }
    }
}

impl Mesh {
    pub fn build(kind: MeshKind) -> Mesh {
        match kind {
            MeshKind::Sphere => Mesh::sphere(64, 32),
            MeshKind::Torus => Mesh::torus(0.7, 0.3, 64, 32),
            MeshKind::Plane => Mesh::plane(1.6, 32),
            MeshKind::Teapot => Mesh::teapot(10),
            MeshKind::Objects => Mesh::objects(),
        }
    }

    /// Unit sphere; u = longitude (from +Z towards +X), v = latitude from the top.
    pub fn sphere(segments: u32, rings: u32) -> Mesh {
        let mut vertices = Vec::new();
        for r in 0..=rings {
            let v = r as f32 / rings as f32;
            let theta = PI * v;
            for s in 0..=segments {
                let u = s as f32 / segments as f32;
                let phi = 2.0 * PI * u;
                let n = [theta.sin() * phi.sin(), theta.cos(), theta.sin() * phi.cos()];
                vertices.push(Vertex { position: n, normal: n, tangent: [phi.cos(), 0.0, -phi.sin()], uv: [u, v] });
            }
        }
        let mut indices = Vec::new();
        grid_indices(0, rings, segments, &mut indices);
        Mesh { vertices, indices }
    }

    /// Torus about +Y with ring radius `major` and tube radius `minor`.
    pub fn torus(major: f32, minor: f32, segments: u32, sides: u32) -> Mesh {
        let mut vertices = Vec::new();
        for r in 0..=sides {
            let v = r as f32 / sides as f32;
            let psi = 2.0 * PI * v;
            for s in 0..=segments {
                let u = s as f32 / segments as f32;
                let phi = 2.0 * PI * u;
                let (sp, cp) = phi.sin_cos();
                let n = [psi.cos() * sp, psi.sin(), psi.cos() * cp];
                let ring = major + minor * psi.cos();
                let position = [ring * sp, minor * psi.sin(), ring * cp];
                vertices.push(Vertex { position, normal: n, tangent: [cp, 0.0, -sp], uv: [u, v] });
            }
        }
        let mut indices = Vec::new();
        grid_indices(0, sides, segments, &mut indices);
        // Rows run up the tube's outside: flip the winding.
        for tri in indices.chunks_exact_mut(3) {
            tri.swap(1, 2);
        }
        Mesh { vertices, indices }
    }

    /// A square in the XY plane facing +Z (the camera), side `size`, two-sided.
    pub fn plane(size: f32, divisions: u32) -> Mesh {
        let mut vertices = Vec::new();
        for r in 0..=divisions {
            let v = r as f32 / divisions as f32;
            for c in 0..=divisions {
                let u = c as f32 / divisions as f32;
                vertices.push(Vertex {
                    position: [(u - 0.5) * size, (0.5 - v) * size, 0.0],
                    normal: [0.0, 0.0, 1.0],
                    tangent: [1.0, 0.0, 0.0],
                    uv: [u, v],
                });
            }
        }
        let mut indices = Vec::new();
        grid_indices(0, divisions, divisions, &mut indices);
        Mesh { vertices, indices }.two_sided()
    }

    /// This mesh and its mirror image facing the other way (reversed
    /// winding, negated normals): the renderer culls back faces, so an open
    /// surface seen from both sides needs both.
    pub fn two_sided(mut self) -> Mesh {
        let base = self.vertices.len() as u32;
        let back: Vec<Vertex> = self.vertices.iter().map(|v| Vertex { normal: v.normal.map(|x| -x), ..*v }).collect();
        self.vertices.extend(back);
        let reversed: Vec<u32> =
            self.indices.chunks_exact(3).flat_map(|t| [t[0] + base, t[2] + base, t[1] + base]).collect();
        self.indices.extend(reversed);
        self
    }

    /// The Utah teapot, each of its 32 patches tessellated n×n, centred
    /// and scaled to about the unit sphere's size.
    pub fn teapot(n: u32) -> Mesh {
        const SCALE: f32 = 1.0 / 3.0;
        const CENTRE: [f32; 3] = [0.26, 1.575, 0.0];
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        for patch in teapot::patches() {
            let base = vertices.len() as u32;
            for r in 0..=n {
                let v = r as f32 / n as f32;
                for c in 0..=n {
                    let u = c as f32 / n as f32;
                    let (p, du, dv) = teapot::evaluate(&patch, v, u);
                    let mut normal = cross(du, dv);
                    if normal.iter().map(|x| x * x).sum::<f32>() < 1e-12 {
                        // Degenerate corner (lid top, bottom centre): step inside.
                        let (_, du2, dv2) = teapot::evaluate(&patch, (v - 0.5).abs().min(0.49) + 0.01, u);
                        normal = cross(du2, dv2);
                    }
                    vertices.push(Vertex {
                        position: [(p[0] - CENTRE[0]) * SCALE, (p[1] - CENTRE[1]) * SCALE, (p[2] - CENTRE[2]) * SCALE],
                        normal: normalize(normal),
                        tangent: normalize(dv),
                        uv: [u, v],
                    });
                }
            }
            grid_indices(base, n, n, &mut indices);
        }
        Mesh { vertices, indices }
    }

    /// A teapot, a sphere and a lying torus on a floor (y = −0.6), about the
    /// origin the camera orbits: what a game lights with one SH probe.
    pub fn objects() -> Mesh {
        let mut floor = Mesh::plane(3.2, 16);
        // Rotate the plane about X by −90° (a proper rotation keeps the
        // winding): it faces +Y.
        for v in &mut floor.vertices {
            let [x, y, _] = v.position;
            v.position = [x, -0.6, -y];
            // (0, 0, ±1) turned with the plane: ±Y (both sides).
            v.normal = [0.0, v.normal[2], 0.0];
        }
        let mut all = floor;
        all.append(Mesh::teapot(8).placed(0.6, [-0.55, -0.29, -0.1]));
        all.append(Mesh::sphere(48, 24).placed(0.38, [0.75, -0.22, -0.25]));
        all.append(Mesh::torus(0.7, 0.3, 48, 24).placed(0.5, [0.2, -0.45, 0.85]));
        all
    }

    /// Scaled uniformly (normals and tangents unchanged) and moved.
    fn placed(mut self, scale: f32, offset: [f32; 3]) -> Mesh {
        for v in &mut self.vertices {
            v.position = [0, 1, 2].map(|k| v.position[k] * scale + offset[k]);
        }
        self
    }

    fn append(&mut self, other: Mesh) {
        let base = self.vertices.len() as u32;
        self.vertices.extend(other.vertices);
        self.indices.extend(other.indices.into_iter().map(|i| i + base));
    }
}
