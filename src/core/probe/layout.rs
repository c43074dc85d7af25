//! Where each texel of a probe image looks, how much of the sphere it covers,
//! and which texel a direction lands on — for every layout, in one place.
//!
//! # Frames
//!
//! * **Probe frame** (= the SH frame of [`crate::sh`]): z up. An equirect
//!   texel at row i, column j of an H×W map has θ = π(i+½)/H (row 0 at the
//!   top, +z) and φ = 2π(j+½)/W, direction (sinθ cosφ, sinθ sinφ, cosθ).
//!   Every number the CLI reports is in this frame.
//! * **World frame** (wgpu, and Debevec's light-probe pages): +Y up, −Z
//!   forward, +X right. [`world_to_probe`] maps it onto the probe frame:
//!   x_p = Z_w, y_p = −X_w, z_p = Y_w. So the centre column of an equirect
//!   map looks along −Z (forward), the column at ¾ width looks along +X
//!   (right), and a panorama seen from inside is not mirrored. This map is a
//!   reflection (det −1): it is the one place where handedness changes.
//!
//! # Layouts
//!
//! | layout | aspect | texel → direction (world frame unless said) | solid angle of a texel |
//! |---|---|---|---|
//! | equirect | 2:1 | probe frame, θ, φ as above | exact cell: (cosθ₀ − cosθ₁)·2π/W |
//! | angular (Debevec) | 1:1 | (a, b) ∈ disc, r = ‖(a,b)‖, α = πr from −Z: (sinα·a/r, sinα·b/r, −cosα) | ∬ π sin(πr)/r da db over texel ∩ disc |
//! | mirror ball | 1:1 | normal N = (a, b, √(1−r²)), seen from +Z: reflect (0,0,−1) about N | 4·area(texel ∩ disc) (the map is area-uniform) |
//! | hcross | 4:3 | faces −X −Z +X +Z in the middle row, +Y above and −Y below −Z | exact cube texel (atan formula) |
//! | vcross | 3:4 | −X −Z +X in row 1, +Y above, −Y below, +Z at the bottom turned 180° | exact cube texel |
//!
//! In the disc layouts (a, b) ∈ [−1, 1]² has a to the right and b up, and
//! texels outside the unit disc weigh 0. Their texel solid angles are exact
//! to round-off: the area integral is turned by Green's theorem into a line
//! integral of the radial antiderivative along the texel's edges, split
//! where they cross the rim, each piece by 16-point Gauss–Legendre on a
//! smooth integrand.

use std::f64::consts::PI;

/// A probe image layout.
/// Its name (CLI, lesson files, JSON) is serde's: [`Layout::name`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Layout {
    /// Latitude–longitude, 2:1.
    Equirect,
    /// Debevec's angular map, 1:1: radius proportional to angle from forward.
    Angular,
    /// A photographed mirror ball, 1:1 (never auto-detected: it shares its
    /// aspect with the angular map).
    MirrorBall,
    /// Horizontal cube cross, 4:3.
    HCross,
    /// Vertical cube cross, 3:4.
    VCross,
}

impl Layout {
    pub const ALL: [Layout; 5] =
        [Layout::Equirect, Layout::Angular, Layout::MirrorBall, Layout::HCross, Layout::VCross];

    /// "equirect", "angular", "mirrorball", "hcross", "vcross" (serde's names).
    pub fn name(self) -> &'static str {
        crate::names::name(&self)
    }

    pub fn from_name(name: &str) -> Option<Layout> {
        crate::names::parse(name)
    }

    /// Guesses a layout from the aspect ratio alone.
    pub fn detect(width: usize, height: usize) -> Option<Layout> {
        match (width, height) {
            (w, h) if w == 2 * h => Some(Layout::Equirect),
            (w, h) if w == h => Some(Layout::Angular),
            (w, h) if 3 * w == 4 * h && w % 4 == 0 => Some(Layout::HCross),
            (w, h) if 4 * w == 3 * h && w % 3 == 0 => Some(Layout::VCross),
            _ => None,
        }
    }

    /// Why `width`×`height` cannot hold this layout, if it cannot.
    pub fn check_size(self, width: usize, height: usize) -> Result<(), String> {
        let ok = match self {
            Layout::Equirect => width == 2 * height,
            Layout::Angular | Layout::MirrorBall => width == height,
            Layout::HCross => 3 * width == 4 * height && width.is_multiple_of(4),
            Layout::VCross => 4 * width == 3 * height && width.is_multiple_of(3),
        };
        if ok {
            return Ok(());
        }
        let want = match self {
            Layout::Equirect => "2:1 (width = 2 × height)",
            Layout::Angular | Layout::MirrorBall => "1:1 (square)",
            Layout::HCross => "4:3 with width a multiple of 4",
            Layout::VCross => "3:4 with width a multiple of 3",
        };
        Err(format!("{}×{} does not fit layout {}: it needs {want}", width, height, self.name()))
    }

    /// Size of an image of this layout with resolution parameter `n`:
    /// equirect 2n×n, disc layouts n×n, crosses with faces of n×n.
    pub fn image_size(self, n: usize) -> (usize, usize) {
        match self {
            Layout::Equirect => (2 * n, n),
            Layout::Angular | Layout::MirrorBall => (n, n),
            Layout::HCross => (4 * n, 3 * n),
            Layout::VCross => (3 * n, 4 * n),
        }
    }
}

/// World (Y up, −Z forward, X right) to probe frame (z up): (Z, −X, Y).
#[inline]
pub fn world_to_probe(d: [f64; 3]) -> [f64; 3] {
    [d[2], -d[0], d[1]]
}

/// Probe frame to world: the inverse of [`world_to_probe`].
#[inline]
pub fn probe_to_world(d: [f64; 3]) -> [f64; 3] {
    [-d[1], d[2], d[0]]
}

/// A cube face: direction = forward + a·right + b·up (world frame), with
/// (a, b) ∈ [−1, 1]², a to the right and b up in the image.
#[derive(Clone, Copy, Debug)]
struct Face {
    forward: [f64; 3],
    right: [f64; 3],
    up: [f64; 3],
}

const NEG_Z: Face = Face { forward: [0.0, 0.0, -1.0], right: [1.0, 0.0, 0.0], up: [0.0, 1.0, 0.0] };
const POS_X: Face = Face { forward: [1.0, 0.0, 0.0], right: [0.0, 0.0, 1.0], up: [0.0, 1.0, 0.0] };
const POS_Z: Face = Face { forward: [0.0, 0.0, 1.0], right: [-1.0, 0.0, 0.0], up: [0.0, 1.0, 0.0] };
const NEG_X: Face = Face { forward: [-1.0, 0.0, 0.0], right: [0.0, 0.0, -1.0], up: [0.0, 1.0, 0.0] };
const POS_Y: Face = Face { forward: [0.0, 1.0, 0.0], right: [1.0, 0.0, 0.0], up: [0.0, 0.0, 1.0] };
const NEG_Y: Face = Face { forward: [0.0, -1.0, 0.0], right: [1.0, 0.0, 0.0], up: [0.0, 0.0, -1.0] };
/// +Z at the bottom of a vertical cross, turned 180° so it continues −Y.
const POS_Z_TURNED: Face = Face { forward: [0.0, 0.0, 1.0], right: [1.0, 0.0, 0.0], up: [0.0, -1.0, 0.0] };

/// (cell row, cell column, face) of each face of a cross.
const HCROSS: [(usize, usize, Face); 6] =
    [(0, 1, POS_Y), (1, 0, NEG_X), (1, 1, NEG_Z), (1, 2, POS_X), (1, 3, POS_Z), (2, 1, NEG_Y)];
const VCROSS: [(usize, usize, Face); 6] =
    [(0, 1, POS_Y), (1, 0, NEG_X), (1, 1, NEG_Z), (1, 2, POS_X), (2, 1, NEG_Y), (3, 1, POS_Z_TURNED)];

/// Six face files are given in this order (OpenGL names), each image
/// oriented as that face appears in the horizontal cross.
pub const FACE_NAMES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];

/// Cell (row, column) in the horizontal cross of each of [`FACE_NAMES`].
pub const FACE_CELLS_IN_HCROSS: [(usize, usize); 6] = [(1, 2), (1, 0), (0, 1), (2, 1), (1, 3), (1, 1)];

fn faces(layout: Layout) -> &'static [(usize, usize, Face); 6] {
    match layout {
        Layout::VCross => &VCROSS,
        _ => &HCROSS,
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn normalize(v: [f64; 3]) -> [f64; 3] {
    let n = dot(v, v).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// Geometry of one probe image: layout and size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Geometry {
    pub layout: Layout,
    pub width: usize,
    pub height: usize,
}

/// A continuous pixel position (x right, y down, texel centres at +½) plus
/// the texel rectangle bilinear filtering must stay in (a cube face, or the
/// whole image). `wrap_x` for equirect longitude.
#[derive(Clone, Copy, Debug)]
pub struct PixelPosition {
    pub x: f64,
    pub y: f64,
    pub bounds: [usize; 4], // x0, y0, x1, y1 (exclusive)
    pub wrap_x: bool,
}

impl Geometry {
    pub fn new(layout: Layout, width: usize, height: usize) -> Self {
        Geometry { layout, width, height }
    }

    fn face_size(&self) -> usize {
        match self.layout {
            Layout::HCross => self.width / 4,
            Layout::VCross => self.width / 3,
            _ => 0,
        }
    }

    /// Normalised disc coordinates of texel corners: a in [−1, 1] left to
    /// right, b in [−1, 1] bottom to top.
    fn disc_coords(&self, x: f64, y: f64) -> (f64, f64) {
        (2.0 * x / self.width as f64 - 1.0, 1.0 - 2.0 * y / self.height as f64)
    }

    /// The cube face and face coordinates of texel (row, col), if on a face.
    fn cube_texel(&self, row: usize, col: usize) -> Option<(Face, usize, usize, usize)> {
        let n = self.face_size();
        if n == 0 {
            return None;
        }
        let (cr, cc) = (row / n, col / n);
        faces(self.layout).iter().find(|(r, c, _)| *r == cr && *c == cc).map(|(_, _, f)| (*f, row % n, col % n, n))
    }

    /// Direction (probe frame, unit) of the centre of texel (row, col), or
    /// None if the texel lies outside the layout's domain (exactly the
    /// texels whose solid angle is 0).
    pub fn texel_direction(&self, row: usize, col: usize) -> Option<[f64; 3]> {
        let (x, y) = (col as f64 + 0.5, row as f64 + 0.5);
        match self.layout {
            Layout::Equirect => Some(crate::sh::grid_direction(row, col, self.width, self.height)),
            Layout::Angular | Layout::MirrorBall => {
                let (a, b) = self.disc_coords(x, y);
                if let Some(d) = disc_direction(self.layout, a, b) {
                    return Some(world_to_probe(d));
                }
                // A rim texel whose centre is outside the disc but which
                // still overlaps it: its solid angle counts, so it gets the
                // direction of the nearest rim point.
                if self.texel_solid_angle(row, col) > 0.0 {
                    let r = (a * a + b * b).sqrt();
                    return disc_direction(self.layout, a / r, b / r).map(world_to_probe);
                }
                None
            }
            Layout::HCross | Layout::VCross => {
                let (face, fr, fc, n) = self.cube_texel(row, col)?;
                let a = 2.0 * (fc as f64 + 0.5) / n as f64 - 1.0;
                let b = 1.0 - 2.0 * (fr as f64 + 0.5) / n as f64;
                Some(world_to_probe(face_direction(&face, a, b)))
            }
        }
    }

    /// Exact solid angle of texel (row, col) in steradians; 0 outside the
    /// layout's domain. Over all texels these sum to 4π.
    pub fn texel_solid_angle(&self, row: usize, col: usize) -> f64 {
        match self.layout {
            Layout::Equirect => {
                let h = self.height as f64;
                let t0 = PI * row as f64 / h;
                let t1 = PI * (row + 1) as f64 / h;
                // cos t0 − cos t1 = 2 sin((t0+t1)/2) sin((t1−t0)/2): no cancellation near the poles.
                2.0 * (0.5 * (t0 + t1)).sin() * (0.5 * (t1 - t0)).sin() * 2.0 * PI / self.width as f64
            }
            Layout::Angular | Layout::MirrorBall => {
                let (a0, b1) = self.disc_coords(col as f64, row as f64);
                let (a1, b0) = self.disc_coords(col as f64 + 1.0, row as f64 + 1.0);
                disc_solid_angle(self.layout, a0, a1, b0, b1)
            }
            Layout::HCross | Layout::VCross => match self.cube_texel(row, col) {
                None => 0.0,
                Some((_, fr, fc, n)) => {
                    let s = 2.0 / n as f64;
                    let a0 = -1.0 + s * fc as f64;
                    let b1 = 1.0 - s * fr as f64;
                    cube_solid_angle(a0, a0 + s, b1 - s, b1)
                }
            },
        }
    }

    /// Where direction `d` (probe frame, unit) lands in the image.
    pub fn direction_to_pixel(&self, d: [f64; 3]) -> PixelPosition {
        let (w, h) = (self.width, self.height);
        let whole = [0, 0, w, h];
        match self.layout {
            Layout::Equirect => {
                let theta = d[2].clamp(-1.0, 1.0).acos();
                let mut phi = d[1].atan2(d[0]);
                if phi < 0.0 {
                    phi += 2.0 * PI;
                }
                PixelPosition { x: phi / (2.0 * PI) * w as f64, y: theta / PI * h as f64, bounds: whole, wrap_x: true }
            }
            Layout::Angular | Layout::MirrorBall => {
                let (a, b) = disc_coords_of(self.layout, probe_to_world(d));
                PixelPosition {
                    x: (a + 1.0) * 0.5 * w as f64,
                    y: (1.0 - b) * 0.5 * h as f64,
                    bounds: whole,
                    wrap_x: false,
                }
            }
            Layout::HCross | Layout::VCross => {
                let dw = probe_to_world(d);
                let n = self.face_size();
                let (r, c, face) = faces(self.layout)
                    .iter()
                    .max_by(|p, q| dot(dw, p.2.forward).total_cmp(&dot(dw, q.2.forward)))
                    .copied()
                    .unwrap_or(HCROSS[2]);
                let t = dot(dw, face.forward);
                let a = (dot(dw, face.right) / t).clamp(-1.0, 1.0);
                let b = (dot(dw, face.up) / t).clamp(-1.0, 1.0);
                let x0 = c * n;
                let y0 = r * n;
                PixelPosition {
                    x: x0 as f64 + (a + 1.0) * 0.5 * n as f64,
                    y: y0 as f64 + (1.0 - b) * 0.5 * n as f64,
                    bounds: [x0, y0, x0 + n, y0 + n],
                    wrap_x: false,
                }
            }
        }
    }
}

/// World direction of disc point (a, b), or None outside the unit disc.
fn disc_direction(layout: Layout, a: f64, b: f64) -> Option<[f64; 3]> {
    let r2 = a * a + b * b;
    if r2 > 1.0 + 1e-12 {
        return None;
    }
    let r2 = r2.min(1.0);
    let r = r2.sqrt();
    match layout {
        Layout::Angular => {
            // sin(πr)/r, finite at the centre.
            let alpha = PI * r;
            let s = if r < 1e-12 { PI } else { alpha.sin() / r };
            Some([s * a, s * b, -alpha.cos()])
        }
        _ => {
            // Mirror ball photographed from +Z: reflect the view ray (0,0,−1) about N.
            let nz = (1.0 - r2).max(0.0).sqrt();
            Some([2.0 * nz * a, 2.0 * nz * b, 2.0 * nz * nz - 1.0])
        }
    }
}

/// Disc coordinates (a, b) of world direction d (inverse of disc_direction).
fn disc_coords_of(layout: Layout, d: [f64; 3]) -> (f64, f64) {
    let d = normalize(d);
    let planar = (d[0] * d[0] + d[1] * d[1]).sqrt();
    match layout {
        Layout::Angular => {
            let r = (-d[2]).clamp(-1.0, 1.0).acos() / PI;
            if planar < 1e-300 { (r, 0.0) } else { (r * d[0] / planar, r * d[1] / planar) }
        }
        _ => {
            // N ∝ d − v with v = (0,0,−1); (a, b) = (N_x, N_y).
            let n = [d[0], d[1], d[2] + 1.0];
            let len = dot(n, n).sqrt();
            if len < 1e-300 { (1.0, 0.0) } else { (n[0] / len, n[1] / len) }
        }
    }
}

fn face_direction(f: &Face, a: f64, b: f64) -> [f64; 3] {
    normalize([
        f.forward[0] + a * f.right[0] + b * f.up[0],
        f.forward[1] + a * f.right[1] + b * f.up[1],
        f.forward[2] + a * f.right[2] + b * f.up[2],
    ])
}

/// Solid angle of the face rectangle [a0,a1]×[b0,b1] of a unit cube face:
/// Σ ± atan(ab / sqrt(a² + b² + 1)) over the corners.
fn cube_solid_angle(a0: f64, a1: f64, b0: f64, b1: f64) -> f64 {
    let f = |a: f64, b: f64| (a * b / (a * a + b * b + 1.0).sqrt()).atan();
    f(a1, b1) - f(a0, b1) - f(a1, b0) + f(a0, b0)
}

/// h(r) = H(r)/r², where H is the radial antiderivative ∫₀ʳ g(s) s ds of
/// the layout's solid-angle density g = dω/dA; smooth at r = 0.
fn disc_h(layout: Layout, r2: f64) -> f64 {
    if r2 >= 1.0 {
        return 2.0 / r2; // all 4π is inside the disc: H = 2 beyond the rim
    }
    match layout {
        Layout::Angular => {
            // H = 1 − cos(πr) = 2 sin²(πr/2).
            let r = r2.sqrt();
            if r < 1e-8 {
                PI * PI / 2.0
            } else {
                let s = (0.5 * PI * r).sin();
                2.0 * s * s / r2
            }
        }
        _ => 2.0, // mirror ball: g = 4, H = 2r²
    }
}

/// 16-point Gauss–Legendre nodes and weights on [−1, 1].
const GL16: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_7, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_09),
];

/// ∫ h(r) (x dy − y dx) along the segment p → q, split where it crosses the
/// unit circle so that each piece is smooth.
fn edge_integral(layout: Layout, p: (f64, f64), q: (f64, f64)) -> f64 {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    // |p + t(q−p)|² = 1 → A t² + B t + C = 0.
    let qa = dx * dx + dy * dy;
    let qb = 2.0 * (p.0 * dx + p.1 * dy);
    let qc = p.0 * p.0 + p.1 * p.1 - 1.0;
    let mut cuts = vec![0.0, 1.0];
    let disc = qb * qb - 4.0 * qa * qc;
    if qa > 0.0 && disc >= 0.0 {
        let sq = disc.sqrt();
        for t in [(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)] {
            if t > 0.0 && t < 1.0 {
                cuts.push(t);
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    let cross = p.0 * dy - p.1 * dx; // x dy − y dx is constant along a line: (p × (q−p)) dt
    let mut total = 0.0;
    for w in cuts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let (mid, half) = (0.5 * (t0 + t1), 0.5 * (t1 - t0));
        let mut piece = 0.0;
        for &(x, wt) in GL16.iter() {
            for t in [mid - half * x, mid + half * x] {
                let (px, py) = (p.0 + t * dx, p.1 + t * dy);
                piece += wt * disc_h(layout, px * px + py * py);
            }
        }
        total += piece * half;
    }
    total * cross
}

/// Solid angle covered by the disc-coordinate rectangle [a0,a1]×[b0,b1].
fn disc_solid_angle(layout: Layout, a0: f64, a1: f64, b0: f64, b1: f64) -> f64 {
    // Entirely outside the disc: nothing.
    let nearest = |lo: f64, hi: f64| {
        if lo > 0.0 {
            lo
        } else if hi < 0.0 {
            hi
        } else {
            0.0
        }
    };
    let (na, nb) = (nearest(a0, a1), nearest(b0, b1));
    if na * na + nb * nb >= 1.0 {
        return 0.0;
    }
    // Counter-clockwise in (a, b).
    let corners = [(a0, b0), (a1, b0), (a1, b1), (a0, b1)];
    (0..4).map(|i| edge_integral(layout, corners[i], corners[(i + 1) % 4])).sum()
}
