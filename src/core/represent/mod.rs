//! Irradiance representations side by side: SH of any order, non-linear
//! L1, ZH3, the ambient cube, Ambient Dice and spherical Gaussians, each
//! fitted to one probe and measured against the exact irradiance map.
//!
//! A [`Representation`] fits a probe ([`FitInput`]: its radiance, its SH
//! projection and the exact irradiance map; each row says which it reads)
//! and returns a [`Fit`]: k numbers per channel, any shared data, and E(n)
//! anywhere on the sphere of normals. Each row knows its name (the same in
//! the CLI, JSON, UI and lessons), a one-line citation, its bytes per probe
//! and its counted cost per pixel.
//!
//! One file per row; adding one touches its file and one line of
//! [`registry`]. SH math stays in [`crate::sh`] and is called from here.
//!
//! Room: uses `sh`, `probe`, `reference`, `parallel`, `platform` (its timer)
//! (ARCHITECTURE.md).
//!
//! # Cost per pixel
//!
//! Counted multiply-adds for all three channels at one normal, as a shader
//! written for the row evaluates it: a multiply, an add or a fused
//! multiply-add counts one; a square root, division, `exp`, `pow` or
//! `sinh` counts one too (listed in each row's docs); comparisons and
//! selects count nothing. Work that depends on the probe alone (an axis
//! normalised, a ratio) is counted when the row's usual shader does it per
//! pixel, and said so.

mod ambient_cube;
mod ambient_cube_nnls;
mod ambient_dice;
mod geomerics;
mod quantity;
mod sg;
mod sh_rows;
pub mod solve;
mod zh3;
mod zh3_hallucinated;

pub use ambient_cube::{AmbientCube, CUBE_AXES, CubeFit};
pub use ambient_cube_nnls::AmbientCubeNnls;
pub use ambient_dice::{AmbientDiceSrbf, DICE_AXES, srbf_weight};
pub use geomerics::{Geomerics, GeomericsConstants, GeomericsFit, geomerics_irradiance, geomerics_ratio};
pub use quantity::{Quantity, Row, RowQuantity};
pub use sg::{SG_BRDF_LAMBDA, SG_LAMBDA, SG_LOBES, SgFit, SphericalGaussians, sg_inner, sg_integral, vogel_direction};
pub use sh_rows::Sh;
pub use zh3::{Zh3, ZonalFit, projected_zonal};
pub use zh3_hallucinated::{Zh3Hallucinated, hallucinated_zonal};

use crate::parallel;
use crate::platform::Timer;
use crate::probe::Probe;
use crate::reference::{self, IrradianceMap};
use crate::sh::{self, Coefficients};

/// What a representation may read when it fits one probe.
#[derive(Clone, Copy, Debug)]
pub struct FitInput<'a> {
    /// The probe's radiance (the SG rows fit it directly).
    pub probe: &'a Probe,
    /// Its SH projection L_lm (the app's order 16; the SH, L1 and ZH3 rows
    /// read the bands they need).
    pub radiance: &'a [[f64; 3]],
    /// The exact irradiance map (the least-squares rows fit it).
    pub exact: &'a IrradianceMap,
}

/// Which of [`FitInput`]'s data a row fits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Source {
    /// The radiance (through its SH projection or its texels).
    Radiance,
    /// The exact irradiance map (what a baker that has it would fit).
    ExactMap,
}

/// Bytes one probe takes: as f32 (k numbers per channel plus what is
/// stored per probe besides) and, where an engine ships a packing, its size.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Bytes {
    pub f32: usize,
    /// An engine's packing: (bytes, what it is).
    pub packed: Option<(usize, &'static str)>,
}

impl Bytes {
    /// 3 channels × `k` f32 numbers plus `extra` f32 per probe.
    pub const fn floats(k: usize, extra: usize) -> Bytes {
        Bytes { f32: 4 * (3 * k + extra), packed: None }
    }

    pub const fn with_packing(self, bytes: usize, what: &'static str) -> Bytes {
        Bytes { f32: self.f32, packed: Some((bytes, what)) }
    }

    /// The smallest size shipped: the packing where there is one.
    pub fn smallest(&self) -> usize {
        self.packed.map_or(self.f32, |(b, _)| b.min(self.f32))
    }
}

/// A fitted representation of one probe.
pub trait Fit: Send + Sync {
    /// E(n) at a unit normal `n` (probe frame), in the exact map's units.
    fn evaluate(&self, n: [f64; 3]) -> [f64; 3];

    /// The k stored numbers per channel (R, G, B).
    fn coefficients(&self) -> Vec<[f64; 3]>;

    /// Data stored besides (an axis, lobe directions): empty if none.
    fn shared(&self) -> Vec<f64> {
        Vec::new()
    }

    /// For the polynomial rows (SH, ZH3): E as SH irradiance coefficients
    /// E_lm, so its minimum over the whole sphere can be certified.
    fn polynomial(&self) -> Option<Coefficients> {
        None
    }
}

/// One row of the comparison: how a probe is stored and lit.
pub trait Representation: Send + Sync {
    /// The row's name everywhere (CLI, JSON, UI, lessons): `sh2`, `zh3`, ….
    fn name(&self) -> String;
    /// A one-line label for menus.
    fn label(&self) -> String;
    /// A one-line citation.
    fn citation(&self) -> &'static str;
    /// Numbers stored per channel.
    fn coefficients_per_channel(&self) -> usize;
    /// Bytes per probe.
    fn bytes(&self) -> Bytes;
    /// Counted multiply-adds per pixel (module docs).
    fn cost_per_pixel(&self) -> usize;
    /// What the fit reads.
    fn source(&self) -> Source;
    /// Fits one probe.
    fn fit(&self, input: &FitInput) -> Box<dyn Fit>;
}

/// Every row, in the order tables list them: one line per row.
pub fn registry() -> Vec<Box<dyn Representation>> {
    vec![
        Box::new(Sh::plain(1)),
        Box::new(Geomerics),
        Box::new(Zh3Hallucinated),
        Box::new(Zh3),
        Box::new(AmbientCube),
        Box::new(AmbientCubeNnls),
        Box::new(Sh::plain(2)),
        Box::new(Sh::optimal(2)),
        Box::new(AmbientDiceSrbf),
        Box::new(SphericalGaussians::least_squares()),
        Box::new(SphericalGaussians::non_negative()),
        Box::new(Sh::plain(4)),
    ]
}

/// The names of [`registry`], in its order.
pub fn names() -> Vec<String> {
    registry().iter().map(|r| r.name()).collect()
}

/// A row by name: one of [`registry`], or `shN` / `shN-optimal` for any
/// order N ≤ 16.
pub fn by_name(name: &str) -> Option<Box<dyn Representation>> {
    if let Some(r) = registry().into_iter().find(|r| r.name() == name) {
        return Some(r);
    }
    Sh::from_name(name).map(|s| Box::new(s) as Box<dyn Representation>)
}

/// A fit evaluated at every normal of a `width`×`height` equirect grid
/// (the exact map's grid): what the app's sphere, error and split views
/// show, so no row needs a shader of its own.
pub fn irradiance_map(fit: &dyn Fit, width: usize, height: usize) -> IrradianceMap {
    let rows = parallel::map(height, |row| {
        (0..width).map(|col| fit.evaluate(reference::grid_normal(width, height, row, col))).collect::<Vec<_>>()
    });
    IrradianceMap { width, height, values: rows.concat() }
}

/// One row measured on one probe against the exact map.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Measured {
    pub representation: String,
    pub coefficients_per_channel: usize,
    /// f32 bytes per probe.
    pub bytes: usize,
    /// An engine's packing, where one ships.
    pub packed_bytes: Option<usize>,
    pub packing: Option<&'static str>,
    /// The mean of R, G, B: the definition of `shlab error`.
    pub nrms: f64,
    pub max_rel: f64,
    /// Share of the sphere (by solid angle) where any channel is < 0.
    pub negative_share: f64,
    /// Σ_RGB Σ w (E − E_exact)² over the same for `sh2`: Probulator's ratio.
    pub mse_ratio_to_sh2: f64,
    pub fit_seconds: f64,
    pub cost_per_pixel: usize,
    /// The certified minimum of E over the whole sphere (min over R, G, B),
    /// for polynomial rows.
    pub certified_min: Option<f64>,
    pub source: Source,
    pub citation: &'static str,
    #[serde(skip)]
    pub mse: f64,
}

/// Σ_RGB Σ_cells Δω (a − e)²: the MSE the ratios compare.
pub fn weighted_mse(approx: &IrradianceMap, exact: &IrradianceMap) -> f64 {
    let g = exact.geometry();
    let mut sum = 0.0;
    for row in 0..exact.height {
        let w = g.texel_solid_angle(row, 0);
        for col in 0..exact.width {
            let k = row * exact.width + col;
            for ch in 0..3 {
                let d = approx.values[k][ch] - exact.values[k][ch];
                sum += w * d * d;
            }
        }
    }
    sum
}

/// Share of the sphere, by solid angle, where any channel of `map` is < 0.
pub fn negative_share(map: &IrradianceMap) -> f64 {
    let g = map.geometry();
    let mut neg = 0.0;
    for row in 0..map.height {
        let w = g.texel_solid_angle(row, 0);
        for col in 0..map.width {
            if map.values[row * map.width + col].iter().any(|&v| v < 0.0) {
                neg += w;
            }
        }
    }
    neg / (4.0 * std::f64::consts::PI)
}

/// Fits and measures one row against `input.exact` (its `mse_ratio_to_sh2`
/// is left at NaN: [`measure_all`] fills it).
pub fn measure(rep: &dyn Representation, input: &FitInput) -> (Measured, Box<dyn Fit>) {
    let timer = Timer::start();
    let fit = rep.fit(input);
    let fit_seconds = timer.seconds();
    let exact = input.exact;
    let map = irradiance_map(fit.as_ref(), exact.width, exact.height);
    let metrics = reference::error_metrics(&map, exact);
    let certified_min = fit.polynomial().map(|e| sh::certified_minimum(&e).min());
    let bytes = rep.bytes();
    let measured = Measured {
        representation: rep.name(),
        coefficients_per_channel: rep.coefficients_per_channel(),
        bytes: bytes.f32,
        packed_bytes: bytes.packed.map(|p| p.0),
        packing: bytes.packed.map(|p| p.1),
        nrms: metrics.nrms[3],
        max_rel: metrics.max_rel[3],
        negative_share: negative_share(&map),
        mse_ratio_to_sh2: f64::NAN,
        fit_seconds,
        cost_per_pixel: rep.cost_per_pixel(),
        certified_min,
        source: rep.source(),
        citation: rep.citation(),
        mse: weighted_mse(&map, exact),
    };
    (measured, fit)
}

/// Every row of `reps` measured on one probe, with the MSE ratio to `sh2`
/// (fitted here if `reps` lacks it). `progress(done, total, name)` is called
/// before each fit.
pub fn measure_all(
    reps: &[Box<dyn Representation>],
    input: &FitInput,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Vec<Measured> {
    let mut rows = Vec::with_capacity(reps.len());
    for (i, rep) in reps.iter().enumerate() {
        progress(i, reps.len(), &rep.name());
        rows.push(measure(rep.as_ref(), input).0);
    }
    progress(reps.len(), reps.len(), "");
    let sh2_mse = match rows.iter().find(|r| r.representation == "sh2") {
        Some(r) => r.mse,
        None => measure(&Sh::plain(2), input).0.mse,
    };
    for r in &mut rows {
        r.mse_ratio_to_sh2 = if sh2_mse > 0.0 { r.mse / sh2_mse } else { f64::NAN };
    }
    rows
}

/// Fits every row of `reps` to one probe (the fit alone, as `shlab bench`
/// times it).
pub fn fit_all(reps: &[Box<dyn Representation>], input: &FitInput) -> Vec<Box<dyn Fit>> {
    reps.iter().map(|r| r.fit(input)).collect()
}

/// Luminance weights of the ZH3 rows' shared axis (Rec. 709 / sRGB, as
/// Probulator's `shEvaluateDiffuseL1ZH3Hallucinate`).
pub const LUMINANCE: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// The L1 vector (x, y, z) of one channel of radiance coefficients in k
/// order: (L_11, L_1−1, L_10), since Y_11 ∝ x, Y_1−1 ∝ y, Y_10 ∝ z.
pub fn l1_vector(radiance: &[[f64; 3]], ch: usize) -> [f64; 3] {
    [radiance[3][ch], radiance[1][ch], radiance[2][ch]]
}

/// The unit axis of the luminance L1 vector, +z when it vanishes.
pub fn luminance_axis(radiance: &[[f64; 3]]) -> [f64; 3] {
    let mut v = [0.0; 3];
    for (ch, w) in LUMINANCE.iter().enumerate() {
        let l1 = l1_vector(radiance, ch);
        for i in 0..3 {
            v[i] += w * l1[i];
        }
    }
    normalized(v).unwrap_or([0.0, 0.0, 1.0])
}

/// A direction in Probulator's frame turned into SH Lab's probe frame, so
/// a basis placed as Probulator places it sits on the same part of the same
/// equirect image. Probulator's `latLongTexcoordToCartesian` reads texel
/// (u, v) as (sin πv sin θ, cos πv, −sin πv cos θ) with θ = π(2u − 1); SH
/// Lab's probe frame reads it as (sin πv cos 2πu, sin πv sin 2πu, cos πv)
/// ([`crate::sh::grid_direction`]). So Probulator's (x, y, z) is SH Lab's
/// (−y, z, x), and SH Lab's direction is (z, −x, y) of Probulator's.
pub fn from_probulator(p: [f64; 3]) -> [f64; 3] {
    [p[2], -p[0], p[1]]
}

/// `v` / |v|, or None when |v| is 0.
pub fn normalized(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(v, v).sqrt();
    (n > 0.0).then(|| v.map(|x| x / n))
}

#[inline]
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
