//! Ground truth: the exact irradiance, and how far SH is from it.
//!
//! E(n) = ∫ L(ω) max(0, n·ω) dω, summed over every texel of the probe for
//! every normal of an equirect grid. Summed texel by texel
//! ([`brute_force_irradiance`]) that is O(S·T), the cost the lecture's
//! "problem with traditional irradiance maps" slide is about. The same sum
//! regrouped ([`hierarchy`], used by [`exact_irradiance`]: one arc per
//! texel row on an equirect probe ([`arcs`]), a tile hierarchy on the other
//! layouts) is still exact but costs about O(T·√S). Normals use
//! the probe frame and pixel centres of [`crate::probe`] (θ = π(i+½)/H,
//! φ = 2π(j+½)/W), and each normal cell is weighted by its exact solid angle
//! in the error metrics.

pub mod arcs;
pub mod hierarchy;

pub use arcs::RowArcs;
pub use hierarchy::{IrradianceHierarchy, TileHierarchy};

use crate::parallel;
use crate::probe::{Geometry, Layout, Probe};
use crate::sh::{self, Coefficients, ShBasis};
use std::sync::atomic::{AtomicUsize, Ordering};

/// An irradiance environment map on an equirect grid of normals (probe
/// frame), in W/m² per unit radiance: a unit white environment gives π.
#[derive(Clone, Debug)]
pub struct IrradianceMap {
    pub width: usize,
    pub height: usize,
    pub values: Vec<[f64; 3]>,
}

impl IrradianceMap {
    pub fn geometry(&self) -> Geometry {
        Geometry::new(Layout::Equirect, self.width, self.height)
    }

    /// Normal (probe frame) at the centre of cell (row, col).
    pub fn normal(&self, row: usize, col: usize) -> [f64; 3] {
        grid_normal(self.width, self.height, row, col)
    }

    pub fn to_f32(&self) -> Vec<[f32; 3]> {
        self.values.iter().map(|v| v.map(|x| x as f32)).collect()
    }

    /// Irradiance at the unit normal `d` (probe frame), bilinear between
    /// cell centres, wrapping in φ and clamping in θ: the lookup
    /// shaders/common.wgsl `equirect_bilinear` does on the GPU.
    pub fn sample(&self, d: [f64; 3]) -> [f64; 3] {
        let (w, h) = (self.width as i64, self.height as i64);
        let phi = d[1].atan2(d[0]).rem_euclid(std::f64::consts::TAU);
        let theta = d[2].clamp(-1.0, 1.0).acos();
        let x = phi / std::f64::consts::TAU * w as f64 - 0.5;
        let y = (theta / std::f64::consts::PI * h as f64 - 0.5).clamp(0.0, (h - 1) as f64);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xa, ya) = ((x0 as i64).rem_euclid(w), y0 as i64);
        let (xb, yb) = ((xa + 1) % w, (ya + 1).min(h - 1));
        let at = |r: i64, c: i64| self.values[(r * w + c) as usize];
        let (a, b, c, e) = (at(ya, xa), at(ya, xb), at(yb, xa), at(yb, xb));
        [0, 1, 2].map(|ch| {
            let top = a[ch] + (b[ch] - a[ch]) * fx;
            let bottom = c[ch] + (e[ch] - c[ch]) * fx;
            top + (bottom - top) * fy
        })
    }

    /// The map of the environment turned by `turn` (probe frame): the value
    /// at n is this map's at turnᵀ·n, looked up as [`IrradianceMap::sample`]
    /// (so it carries the same bilinear error the shader's lookup does).
    pub fn turned(&self, turn: &sh::rotation::Matrix3) -> IrradianceMap {
        let inverse = sh::rotation::transpose(turn);
        let values = (0..self.height)
            .flat_map(|row| (0..self.width).map(move |col| (row, col)))
            .map(|(row, col)| self.sample(sh::rotation::apply(&inverse, self.normal(row, col))))
            .collect();
        IrradianceMap { width: self.width, height: self.height, values }
    }
}

/// Normal (probe frame) at the centre of cell (row, col) of a
/// `width`×`height` equirect grid: θ = π(row+½)/H, φ = 2π(col+½)/W.
pub fn grid_normal(width: usize, height: usize, row: usize, col: usize) -> [f64; 3] {
    sh::grid_direction(row, col, width, height)
}

/// Exact irradiance of `probe` on a `width`×`height` grid of normals, by
/// the hierarchy ([`IrradianceHierarchy`]: row arcs or tiles): the brute force's sum,
/// regrouped, at about O(T·√S) instead of O(S·T). `progress` is called
/// with the finished fraction (0..=1) from worker threads as rows complete.
pub fn exact_irradiance(probe: &Probe, width: usize, height: usize, progress: &(dyn Fn(f64) + Sync)) -> IrradianceMap {
    let hierarchy = IrradianceHierarchy::new(probe);
    hierarchy_irradiance(&hierarchy, width, height, progress)
}

/// Exact irradiance from a hierarchy built once ([`IrradianceHierarchy::new`]),
/// in parallel natively: the whole grid at once by the row arcs when the
/// probe's width is a multiple of the grid's ([`RowArcs::irradiance_grid`]),
/// otherwise ring by ring.
pub fn hierarchy_irradiance(
    hierarchy: &IrradianceHierarchy,
    width: usize,
    height: usize,
    progress: &(dyn Fn(f64) + Sync),
) -> IrradianceMap {
    if let IrradianceHierarchy::Rows(arcs) = hierarchy
        && let Some(values) = arcs.irradiance_grid(width, height, progress)
    {
        return IrradianceMap { width, height, values };
    }
    let done = AtomicUsize::new(0);
    let rows = parallel::map(height, |row| {
        let out = hierarchy.irradiance_grid_row(width, height, row);
        let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
        progress(finished as f64 / height as f64);
        out
    });
    IrradianceMap { width, height, values: rows.concat() }
}

/// The plain brute force, O(S·T): every texel for every normal, in f64.
/// The reference the hierarchy is tested against, and the cost the
/// lecture's O(S·T) slide is about. Rows in parallel natively.
pub fn brute_force_irradiance(
    probe: &Probe,
    width: usize,
    height: usize,
    progress: &(dyn Fn(f64) + Sync),
) -> IrradianceMap {
    let job = BruteForceJob::new(probe, width, height);
    let done = AtomicUsize::new(0);
    let rows = parallel::map(height, |row| {
        let out = job.row(row);
        let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
        progress(finished as f64 / height as f64);
        out
    });
    IrradianceMap { width, height, values: rows.concat() }
}

/// Brute-force irradiance at a list of normals (for timing the brute force
/// on a subset of a grid and scaling, as the benchmark does).
pub fn brute_force_at(probe: &Probe, normals: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let job = BruteForceJob::new(probe, 1, 1);
    parallel::map(normals.len(), |i| job.irradiance(normals[i]))
}

/// What a [`RowJob`] evaluates at each normal of its grid.
pub trait Irradiance {
    /// E(n) for a unit normal `n` in the probe frame.
    fn irradiance(&self, n: [f64; 3]) -> [f64; 3];

    /// E at every normal of row `row` of a `width`×`height` grid.
    fn grid_row(&self, width: usize, height: usize, row: usize) -> Vec<[f64; 3]> {
        (0..width).map(|col| self.irradiance(grid_normal(width, height, row, col))).collect()
    }
}

impl Irradiance for IrradianceHierarchy {
    fn irradiance(&self, n: [f64; 3]) -> [f64; 3] {
        IrradianceHierarchy::irradiance(self, n)
    }

    fn grid_row(&self, width: usize, height: usize, row: usize) -> Vec<[f64; 3]> {
        self.irradiance_grid_row(width, height, row)
    }
}

/// An irradiance map a few rows at a time, for a UI thread that must keep
/// drawing (the browser build): `step` until `done`, then `finish`. The
/// parallel functions ([`exact_irradiance`], [`brute_force_irradiance`])
/// run the same rows and give the same values bit for bit.
#[derive(Debug)]
pub struct RowJob<E> {
    eval: E,
    width: usize,
    height: usize,
    values: Vec<[f64; 3]>,
    next_row: usize,
}

/// The exact irradiance by the hierarchy (row arcs or tiles), built when the job is created.
pub type ExactIrradianceJob = RowJob<IrradianceHierarchy>;
/// The plain brute force: every texel for every normal.
pub type BruteForceJob = RowJob<BruteForceSum>;

impl<E: Irradiance> RowJob<E> {
    fn with(eval: E, width: usize, height: usize) -> Self {
        RowJob { eval, width, height, values: Vec::with_capacity(width * height), next_row: 0 }
    }

    /// E(n) at one normal.
    pub fn irradiance(&self, n: [f64; 3]) -> [f64; 3] {
        self.eval.irradiance(n)
    }

    /// E for every normal of one grid row.
    fn row(&self, row: usize) -> Vec<[f64; 3]> {
        self.eval.grid_row(self.width, self.height, row)
    }

    /// Computes up to `rows` more rows; true when all are done.
    pub fn step(&mut self, rows: usize) -> bool {
        for _ in 0..rows {
            if self.next_row >= self.height {
                break;
            }
            let r = self.row(self.next_row);
            self.values.extend(r);
            self.next_row += 1;
        }
        self.done()
    }

    pub fn done(&self) -> bool {
        self.next_row >= self.height
    }

    pub fn progress(&self) -> f64 {
        self.next_row as f64 / self.height.max(1) as f64
    }

    pub fn finish(self) -> IrradianceMap {
        IrradianceMap { width: self.width, height: self.height, values: self.values }
    }
}

impl ExactIrradianceJob {
    pub fn new(probe: &Probe, width: usize, height: usize) -> Self {
        RowJob::with(IrradianceHierarchy::new(probe), width, height)
    }
}

/// Every non-black texel's direction and L·Δω, structure of arrays: the
/// brute force's sum Σ L Δω max(0, n·ω).
#[derive(Debug)]
pub struct BruteForceSum {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    power: [Vec<f64>; 3],
}

impl Irradiance for BruteForceSum {
    /// E(n) = Σ L Δω max(0, n·ω) over every texel.
    fn irradiance(&self, n: [f64; 3]) -> [f64; 3] {
        let [r, g, b] = &self.power;
        let mut sum = [0.0f64; 3];
        for i in 0..self.x.len() {
            let c = (n[0] * self.x[i] + n[1] * self.y[i] + n[2] * self.z[i]).max(0.0);
            sum[0] += c * r[i];
            sum[1] += c * g[i];
            sum[2] += c * b[i];
        }
        sum
    }
}

impl BruteForceJob {
    pub fn new(probe: &Probe, width: usize, height: usize) -> Self {
        let g = probe.geometry;
        let (mut x, mut y, mut z) = (Vec::new(), Vec::new(), Vec::new());
        let mut power = [Vec::new(), Vec::new(), Vec::new()];
        for row in 0..g.height {
            for col in 0..g.width {
                let p = probe.texel(row, col);
                if p == [0.0; 3] {
                    continue;
                }
                let Some(d) = g.texel_direction(row, col) else { continue };
                let w = g.texel_solid_angle(row, col);
                x.push(d[0]);
                y.push(d[1]);
                z.push(d[2]);
                for ch in 0..3 {
                    power[ch].push(p[ch] as f64 * w);
                }
            }
        }
        RowJob::with(BruteForceSum { x, y, z, power }, width, height)
    }
}

/// Irradiance from SH irradiance coefficients E_lm on the same grid.
pub fn sh_irradiance(irradiance: &[[f64; 3]], width: usize, height: usize) -> IrradianceMap {
    let order = sh::order_of(irradiance).unwrap_or(0);
    let basis = ShBasis::<f64>::new(order);
    let rows = parallel::map(height, |row| {
        let mut scratch = vec![0.0; basis.len()];
        (0..width)
            .map(|col| sh::evaluate_with(&basis, irradiance, grid_normal(width, height, row, col), &mut scratch))
            .collect::<Vec<_>>()
    });
    IrradianceMap { width, height, values: rows.concat() }
}

/// How far an approximation is from the truth, per channel (R, G, B) and
/// for the mean of the channels (index 3).
#[derive(Clone, Debug, serde::Serialize)]
pub struct ErrorMetrics {
    /// sqrt(Σ w (E_L − E)²) / sqrt(Σ w E²), w = solid angle of the cell.
    pub nrms: [f64; 4],
    /// max |E_L − E| / max(E, [`RELATIVE_FLOOR`]·max E).
    pub max_rel: [f64; 4],
    /// Smallest E_L (negative means ringing).
    pub min_irradiance: [f64; 4],
}

/// Cells darker than this fraction of the brightest irradiance are measured
/// against that floor, so a black hemisphere does not make relative error
/// infinite.
pub const RELATIVE_FLOOR: f64 = 1e-3;

/// Grid of normals of the exact irradiance map the renderer looks up and
/// every error is measured on: 1.4° cells, what issue 12 asks for. On an
/// equirect probe the row arcs ([`RowArcs`]) fill it from a
/// 2048×1024 probe in well under a second on 2 cores (`shlab bench`).
pub const EXACT_GRID: (usize, usize) = (256, 128);

/// Compares an approximation with the exact map (same grid).
pub fn error_metrics(approx: &IrradianceMap, exact: &IrradianceMap) -> ErrorMetrics {
    assert_eq!((approx.width, approx.height), (exact.width, exact.height), "grids differ");
    let g = exact.geometry();
    let channel = |v: &[f64; 3], ch: usize| {
        if ch == 3 { (v[0] + v[1] + v[2]) / 3.0 } else { v[ch] }
    };
    let mut out = ErrorMetrics { nrms: [0.0; 4], max_rel: [0.0; 4], min_irradiance: [f64::INFINITY; 4] };
    for ch in 0..4 {
        let max_exact = exact.values.iter().map(|v| channel(v, ch)).fold(0.0f64, f64::max);
        let floor = RELATIVE_FLOOR * max_exact;
        let (mut err2, mut ref2) = (0.0, 0.0);
        for row in 0..g.height {
            let w = g.texel_solid_angle(row, 0);
            for col in 0..g.width {
                let k = row * g.width + col;
                let (a, e) = (channel(&approx.values[k], ch), channel(&exact.values[k], ch));
                err2 += w * (a - e) * (a - e);
                ref2 += w * e * e;
                let denom = e.max(floor);
                if denom > 0.0 {
                    out.max_rel[ch] = out.max_rel[ch].max((a - e).abs() / denom);
                }
                out.min_irradiance[ch] = out.min_irradiance[ch].min(a);
            }
        }
        out.nrms[ch] = if ref2 > 0.0 { (err2 / ref2).sqrt() } else { err2.sqrt() };
    }
    out
}

/// Convenience: SH irradiance of `radiance` at `order` with `window`, on
/// the grid of `exact`, and its error.
pub fn sh_error(
    radiance: &Coefficients,
    order: usize,
    window: &sh::Window,
    exact: &IrradianceMap,
) -> (IrradianceMap, ErrorMetrics) {
    let e = sh::irradiance_coefficients(radiance, order, window);
    let approx = sh_irradiance(&e, exact.width, exact.height);
    let metrics = error_metrics(&approx, exact);
    (approx, metrics)
}
