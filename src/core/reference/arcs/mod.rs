//! The exact irradiance of an equirect probe in O(H) per normal: each texel
//! row is one arc.
//!
//! # Why a row costs O(1)
//!
//! On the latitude–longitude grid a probe is stored in, row i is a circle
//! of constant θ_i, and its texel j points along
//! ω = (sin θ_i cos φ_j, sin θ_i sin φ_j, cos θ_i). For a normal n with
//! ρ = √(n_x² + n_y²) and azimuth φ_n,
//!
//! n·ω = a cos(φ_j − φ_n) + b,  a = ρ sin θ_i,  b = n_z cos θ_i,
//!
//! so the texels of the row with n·ω > 0 are those with
//! cos(φ_j − φ_n) > −b/a: ONE contiguous arc of columns around φ_n, of
//! half-width acos(−b/a), or the whole row (b > a), or none (b < −a). On
//! that arc the clamp max(0, ·) does nothing and the row's share of the
//! brute force's sum Σ L Δω max(0, n·ω) is linear in n:
//!
//! Σ_arc P_j (n·ω_j) = n_x sin θ_i C + n_y sin θ_i S + n_z cos θ_i P,
//!
//! with P, C, S the sums of P_j = L_j Δω_i, P_j cos φ_j and P_j sin φ_j over
//! the arc. Prefix sums of those along the row (f64, per channel) give any
//! arc's sums in O(1), so E(n) costs O(H) instead of the brute force's
//! O(W·H), and T normals O(T·H) instead of O(T·W·H).
//!
//! # Why it is exact
//!
//! Nothing is approximated: the arc's terms are the brute force's terms
//! regrouped (texel centres, the same point samples and solid angles). Three
//! things keep the round-off at the brute force's own level:
//!
//! * Which texels are summed as moments is decided with a margin: a texel
//!   goes into the prefix-sum part only when n·ω exceeds [`VALUE_MARGIN`]
//!   there (the arc's half-width is shrunk by that margin), and is skipped
//!   only when n·ω is below −[`VALUE_MARGIN`]. The
//!   few columns in between, at the two ends of the arc, are summed one by
//!   one with the brute force's own max(0, n·ω), so no texel's sign is ever
//!   decided by round-off in acos.
//! * The prefix sums are kept per [`BLOCK`] columns, not per column, in
//!   double-double (f64 pair) arithmetic: the difference of two prefixes
//!   next to a 10⁵ sun would otherwise lose the digits of the faint sky.
//!   The partial blocks at the ends of an arc are summed texel by texel.
//! * The moment combination n·M is the same regrouping the tile hierarchy
//!   ([`super::hierarchy`]) uses for every tile, with f64 moments.
//!
//! Other layouts (angular, mirror ball, crosses) have no rows of constant
//! θ; they keep the tile hierarchy.

use crate::parallel;
use crate::probe::Probe;
use crate::sh;
use std::f64::consts::TAU;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

mod grid;

/// Columns per prefix-sum block. A row's arc costs two block prefixes plus
/// the texels of its (at most two) partial end blocks, so small blocks do
/// less texel-by-texel work and large blocks hold fewer prefixes (memory:
/// 9 double-doubles per block per row, 36 bytes per texel at 4, what the
/// tile hierarchy's texel arrays took; measured 4 faster than 8).
pub const BLOCK: usize = 4;

/// |n·ω| below which a texel's sign is left to the brute force's own
/// max(0, ·) rather than to the closed-form arc (n and ω are unit, so
/// round-off in n·ω is about 1e-16: this is far above it, and far below
/// anything that would cost time).
pub const VALUE_MARGIN: f64 = 1e-10;

/// ⌊x⌋ for |x| < 2⁶², without a libm call (the library targets baseline
/// x86-64, which has no rounding instruction).
#[inline(always)]
fn floor(x: f64) -> i64 {
    let t = x as i64;
    t - ((t as f64) > x) as i64
}

/// ⌈x⌉ for |x| < 2⁶².
#[inline(always)]
fn ceil(x: f64) -> i64 {
    let t = x as i64;
    t + ((t as f64) < x) as i64
}

/// A double-double number hi + lo (|lo| ≤ ulp(hi)/2 up to accumulated
/// round-off): sums of many terms keep about 32 digits.
#[derive(Clone, Copy, Debug, Default)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    /// Adds x exactly (Knuth's two-sum; the error goes into `lo`).
    #[inline]
    fn add(&mut self, x: f64) {
        let s = self.hi + x;
        let bb = s - self.hi;
        let err = (self.hi - (s - bb)) + (x - bb);
        self.hi = s;
        self.lo += err;
    }

    /// self − other, rounded to f64 once: the hi parts' difference is one
    /// rounding, the lo parts' correct it.
    #[inline]
    fn minus(self, other: Dd) -> f64 {
        (self.hi - other.hi) + (self.lo - other.lo)
    }
}

/// The nine running sums of one prefix: P, P cos φ, P sin φ per channel.
type Moments = [Dd; 9];

/// What a row does for one normal's grid row: decided once per (θ of the
/// normal, row), shared by every normal of that ring.
#[derive(Clone, Copy, Debug)]
enum Span {
    /// Every texel below the horizon (or the row is black): adds 0.
    None,
    /// Every texel above it by more than the margin: the row's total moment.
    Whole,
    /// The texels within `inner` columns of the normal's azimuth are summed
    /// as moments, those within `outer` (but not `inner`) one by one; the
    /// rest are below the horizon. `inner` < 0: none as moments. `outer`
    /// ≥ W/2: the whole row is within reach.
    Arc { inner: f64, outer: f64 },
    /// The row is nearly level with the horizon (a ≈ 0): one by one.
    Brute,
}

/// Row prefix sums over an equirect probe: build once, evaluate E(n) for
/// any number of normals in O(H) each.
#[derive(Clone, Debug)]
pub struct RowArcs {
    width: usize,
    height: usize,
    blocks: usize,
    sin_theta: Vec<f64>,
    cos_theta: Vec<f64>,
    solid_angle: Vec<f64>,
    cos_phi: Vec<f64>,
    sin_phi: Vec<f64>,
    /// The probe's radiance (f32, as the brute force reads it).
    pixels: Vec<[f32; 3]>,
    /// Per row, `blocks + 1` prefixes at columns min(k·BLOCK, W), built on
    /// the first single-normal or single-ring query (the whole-grid path,
    /// [`RowArcs::irradiance_grid`], builds each row's own prefixes as it
    /// goes and never needs them).
    prefix: OnceLock<Vec<Moments>>,
    /// Rows with any light (black rows are skipped).
    lit: Vec<bool>,
    texels: usize,
}

impl RowArcs {
    /// Prepares an equirect `probe` for exact irradiance queries (the
    /// per-row prefix sums are built on first need).
    pub fn new(probe: &Probe) -> Self {
        let g = probe.geometry;
        let (width, height) = (g.width, g.height);
        let blocks = width.div_ceil(BLOCK);
        let (sin_theta, cos_theta): (Vec<f64>, Vec<f64>) =
            (0..height).map(|i| sh::grid_theta(i, height).sin_cos()).unzip();
        let (sin_phi, cos_phi): (Vec<f64>, Vec<f64>) = (0..width).map(|j| sh::grid_phi(j, width).sin_cos()).unzip();
        let solid_angle: Vec<f64> = (0..height).map(|i| g.texel_solid_angle(i, 0)).collect();
        let mut lit = Vec::with_capacity(height);
        let mut texels = 0;
        for i in 0..height {
            let row = &probe.pixels[i * width..(i + 1) * width];
            let count = if solid_angle[i] > 0.0 { row.iter().filter(|&&p| p != [0.0; 3]).count() } else { 0 };
            texels += count;
            lit.push(count > 0);
        }
        RowArcs {
            width,
            height,
            blocks,
            sin_theta,
            cos_theta,
            solid_angle,
            cos_phi,
            sin_phi,
            pixels: probe.pixels.clone(),
            prefix: OnceLock::new(),
            lit,
            texels,
        }
    }

    /// The per-block prefix sums of every row (built once).
    fn prefix(&self) -> &[Moments] {
        self.prefix.get_or_init(|| {
            let mut prefix = Vec::with_capacity(self.height * (self.blocks + 1));
            for i in 0..self.height {
                let w = self.solid_angle[i];
                let mut run: Moments = [Dd::default(); 9];
                prefix.push(run);
                for j in 0..self.width {
                    let texel = self.pixels[i * self.width + j];
                    if texel != [0.0; 3] && w > 0.0 {
                        for ch in 0..3 {
                            let p = texel[ch] as f64 * w;
                            run[ch].add(p);
                            run[3 + ch].add(p * self.cos_phi[j]);
                            run[6 + ch].add(p * self.sin_phi[j]);
                        }
                    }
                    if (j + 1) % BLOCK == 0 || j + 1 == self.width {
                        prefix.push(run);
                    }
                }
            }
            prefix
        })
    }

    /// Non-black texels (the ones the brute force sums).
    pub fn texel_count(&self) -> usize {
        self.texels
    }

    /// How every row meets the horizon of a normal with horizontal length
    /// `rho` and vertical component `nz` (the same for every normal of a
    /// ring of constant θ).
    fn spans(&self, rho: f64, nz: f64) -> Vec<Span> {
        (0..self.height).map(|i| self.span(rho, nz, i)).collect()
    }

    /// How row i meets the horizon of a normal with horizontal length `rho`
    /// and vertical component `nz`.
    #[inline(always)]
    fn span(&self, rho: f64, nz: f64, i: usize) -> Span {
        let columns_per_radian = self.width as f64 / TAU;
        if !self.lit[i] {
            return Span::None;
        }
        let a = rho * self.sin_theta[i];
        let b = nz * self.cos_theta[i];
        if b - a > VALUE_MARGIN {
            return Span::Whole;
        }
        if b + a < -VALUE_MARGIN {
            return Span::None;
        }
        if a < VALUE_MARGIN {
            return Span::Brute;
        }
        // n·ω = a cos δ + b, δ = φ − φ_n: above the margin where
        // cos δ > (−b + margin)/a, possibly above 0 where
        // cos δ ≥ (−b − margin)/a.
        let half = |c: f64| {
            if c <= -1.0 {
                std::f64::consts::PI
            } else if c >= 1.0 {
                0.0
            } else {
                c.acos()
            }
        };
        let inner_c = (-b + VALUE_MARGIN) / a;
        // No column margin is needed on top: acos's round-off moves
        // an arc end by about 1e-16/a of the distance the value
        // margin already keeps (both scale as 1/√(1 − c²)).
        let inner = if inner_c >= 1.0 { -1.0 } else { half(inner_c) * columns_per_radian };
        let outer = half((-b - VALUE_MARGIN) / a) * columns_per_radian;
        Span::Arc { inner, outer }
    }

    /// E(n) for a unit normal n (probe frame), per channel.
    pub fn irradiance(&self, n: [f64; 3]) -> [f64; 3] {
        let spans = self.spans(n[0].hypot(n[1]), n[2]);
        self.irradiance_with(n, &spans)
    }

    /// E at every normal of row `row` of a `width`×`height` grid of normals
    /// (the rows' arcs are worked out once for the whole ring).
    pub fn irradiance_grid_row(&self, width: usize, height: usize, row: usize) -> Vec<[f64; 3]> {
        let (rho, nz) = sh::grid_theta(row, height).sin_cos();
        let spans = self.spans(rho, nz);
        let normals: Vec<[f64; 3]> = (0..width).map(|col| sh::grid_direction(row, col, width, height)).collect();
        let centres: Vec<f64> = normals.iter().map(|&n| self.centre(n)).collect();
        let mut tallies: Vec<Tally> = (0..width).map(|_| Tally::default()).collect();
        // Texel rows outside, normals inside: one row's prefixes and pixels
        // stay in cache for the whole ring of normals (the other order
        // misses the cache on every row, measured about 2× slower).
        for (i, &span) in spans.iter().enumerate() {
            for ((tally, &n), &centre) in tallies.iter_mut().zip(&normals).zip(&centres) {
                self.add_row(tally, n, centre, i, span);
            }
        }
        tallies.into_iter().map(|t| t.sum).collect()
    }

    /// The normal's azimuth in column units (column j's centre is at j).
    fn centre(&self, n: [f64; 3]) -> f64 {
        n[1].atan2(n[0]).rem_euclid(TAU) * self.width as f64 / TAU - 0.5
    }

    fn irradiance_with(&self, n: [f64; 3], spans: &[Span]) -> [f64; 3] {
        let mut tally = Tally::default();
        self.accumulate(&mut tally, n, spans);
        tally.sum
    }

    /// Adds every row's share of E(n) to `tally`.
    fn accumulate(&self, tally: &mut Tally, n: [f64; 3], spans: &[Span]) {
        let centre = self.centre(n);
        for (i, &span) in spans.iter().enumerate() {
            self.add_row(tally, n, centre, i, span);
        }
    }

    /// Adds row i's share of E(n) (`centre`: n's azimuth in columns).
    #[inline]
    fn add_row(&self, tally: &mut Tally, n: [f64; 3], centre: f64, i: usize, span: Span) {
        let w = self.width as i64;
        match span {
            Span::None => {}
            Span::Whole => self.add_moments(tally, n, i, 0, self.width),
            Span::Brute => self.add_texels(tally, n, i, 0, self.width),
            Span::Arc { inner, outer } => {
                let (o0, o1) = (floor(centre - outer), ceil(centre + outer));
                let outer_whole = o1 - o0 + 1 >= w;
                // inner < 0 leaves i1 < i0: nothing as moments.
                let (i0, i1) = (ceil(centre - inner), floor(centre + inner));
                if i1 < i0 {
                    if outer_whole {
                        self.add_texels(tally, n, i, 0, self.width);
                    } else {
                        self.cyclic(tally, n, i, o0, o1, false);
                    }
                } else if i1 - i0 + 1 >= w {
                    self.add_moments(tally, n, i, 0, self.width);
                } else {
                    self.cyclic(tally, n, i, i0, i1, true);
                    if outer_whole {
                        self.cyclic(tally, n, i, i1 + 1, i0 - 1 + w, false);
                    } else {
                        self.cyclic(tally, n, i, o0, i0 - 1, false);
                        self.cyclic(tally, n, i, i1 + 1, o1, false);
                    }
                }
            }
        }
    }

    /// Columns s..=e of row i, wrapping around the row (length 0..=W), as
    /// moments or one by one.
    #[inline(always)]
    fn cyclic(&self, tally: &mut Tally, n: [f64; 3], i: usize, s: i64, e: i64, moments: bool) {
        let len = e - s + 1;
        if len <= 0 {
            return;
        }
        let w = self.width as i64;
        debug_assert!((-w..2 * w).contains(&s), "column {s} is more than a row away");
        // s is within a row's width of 0..W: one step puts it inside.
        let start = if s < 0 {
            s + w
        } else if s >= w {
            s - w
        } else {
            s
        } as usize;
        let len = len.min(w) as usize;
        let mut add = |a: usize, b: usize| {
            if moments { self.add_moments(tally, n, i, a, b) } else { self.add_texels(tally, n, i, a, b) }
        };
        if start + len <= self.width {
            add(start, start + len);
        } else {
            add(start, self.width);
            add(0, start + len - self.width);
        }
    }

    /// Columns s..e of row i, all above the horizon: whole blocks from the
    /// prefix sums, the partial blocks at either end texel by texel.
    #[inline(always)]
    fn add_moments(&self, tally: &mut Tally, n: [f64; 3], i: usize, s: usize, e: usize) {
        let first = s.div_ceil(BLOCK);
        let last = if e == self.width { self.blocks } else { e / BLOCK };
        if first >= last {
            self.add_texels(tally, n, i, s, e);
            return;
        }
        let (cs, ce) = (first * BLOCK, (last * BLOCK).min(self.width));
        self.add_texels(tally, n, i, s, cs);
        self.add_texels(tally, n, i, ce, e);
        let row = i * (self.blocks + 1);
        let prefix = self.prefix();
        let (a, b) = (&prefix[row + first], &prefix[row + last]);
        let (st, ct) = (self.sin_theta[i], self.cos_theta[i]);
        for ch in 0..3 {
            let p = b[ch].minus(a[ch]);
            let c = b[3 + ch].minus(a[3 + ch]);
            let s = b[6 + ch].minus(a[6 + ch]);
            tally.sum[ch] += n[0] * (st * c) + n[1] * (st * s) + n[2] * (ct * p);
        }
    }

    /// Columns s..e of row i, texel by texel with the brute force's own
    /// max(0, n·ω) and L Δω.
    #[inline(always)]
    fn add_texels(&self, tally: &mut Tally, n: [f64; 3], i: usize, s: usize, e: usize) {
        if s >= e {
            return;
        }
        let (st, ct, w) = (self.sin_theta[i], self.cos_theta[i], self.solid_angle[i]);
        let z = n[2] * ct;
        tally.texels += e - s;
        let row = &self.pixels[i * self.width + s..i * self.width + e];
        for ((texel, &cp), &sp) in row.iter().zip(&self.cos_phi[s..e]).zip(&self.sin_phi[s..e]) {
            let c = (n[0] * (st * cp) + n[1] * (st * sp) + z).max(0.0);
            for ch in 0..3 {
                tally.sum[ch] += c * (texel[ch] as f64 * w);
            }
        }
    }

    /// Rows visited (lit, not wholly below the horizon) and texels summed
    /// one by one for normal n: what E(n) cost.
    pub fn work(&self, n: [f64; 3]) -> (usize, usize) {
        let spans = self.spans(n[0].hypot(n[1]), n[2]);
        let rows = spans.iter().filter(|s| !matches!(s, Span::None)).count();
        let mut tally = Tally::default();
        self.accumulate(&mut tally, n, &spans);
        (rows, tally.texels)
    }
}

/// A running E(n) per channel and the number of texels summed one by one.
#[derive(Default)]
struct Tally {
    sum: [f64; 3],
    texels: usize,
}
