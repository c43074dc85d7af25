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

    /// E at every normal of a `width`×`height` grid of normals
    /// ([`sh::grid_direction`]), row-major, when the probe's width is a
    /// multiple of `width`; `None` otherwise (then use
    /// [`RowArcs::irradiance_grid_row`] per ring). `progress` gets the
    /// finished fraction (0..=1) as texel rows complete, from worker threads
    /// natively.
    ///
    /// The same sum as [`RowArcs::irradiance_grid_row`], organised for a
    /// regular grid: with t = W/width texel columns per normal column, the
    /// normal in column k of a ring sits exactly t·k texel columns after
    /// the one in column 0, so every row's arc for it is column 0's arc
    /// shifted by t·k. The texel rows are the outer loop (each row's prefix
    /// sums are built once, per column, in a scratch laid out so that the
    /// shifted ends of a whole ring are contiguous) and a ring's normals
    /// are a plain loop over k that the compiler vectorises: nine prefix
    /// differences added into per-normal moment sums, E = n · Σ moments at
    /// the end. Rows are split into a fixed number of interleaved chunks
    /// whose sums are added in chunk order, so the result does not depend
    /// on the thread count.
    pub fn irradiance_grid(
        &self,
        width: usize,
        height: usize,
        progress: &(dyn Fn(f64) + Sync),
    ) -> Option<Vec<[f64; 3]>> {
        if width == 0 || height == 0 || !self.width.is_multiple_of(width) {
            return None;
        }
        let grid = Grid::new(self, width, height);
        let lit: Vec<usize> = (0..self.height).filter(|&i| self.lit[i]).collect();
        let done = AtomicUsize::new(0);
        // The loops over a ring's normals are compiled for the CPU's widest
        // vectors (AVX2 where present), chosen at run time.
        #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
        pulp::wasm::enable_simd128();
        let arch = pulp::Arch::new();
        let chunks = parallel::map(GRID_CHUNKS, |c| {
            let mut sums = GridSums::new(width, height);
            let mut scratch = RowScratch::new(self, &grid);
            for &i in lit.iter().skip(c).step_by(GRID_CHUNKS) {
                scratch.fill(self, &grid, i);
                arch.dispatch(|| self.grid_texel_row(&grid, &scratch, i, &mut sums));
                let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
                progress(finished as f64 / lit.len() as f64);
            }
            sums
        });
        if lit.is_empty() {
            progress(1.0);
        }
        let mut chunks = chunks.into_iter();
        let mut total = chunks.next().expect("GRID_CHUNKS > 0");
        for part in chunks {
            total.add(&part);
        }
        Some(total.irradiance(&grid))
    }

    /// Adds texel row i's share to every normal of the grid.
    #[inline(always)]
    fn grid_texel_row(&self, grid: &Grid, scratch: &RowScratch, i: usize, sums: &mut GridSums) {
        let row_w = self.width as i64;
        for (r, &(rho, nz)) in grid.rings.iter().enumerate() {
            match self.span(rho, nz, i) {
                Span::None => {}
                Span::Whole => {
                    let whole = &mut sums.whole[r * 9..(r + 1) * 9];
                    for (m, v) in whole.iter_mut().enumerate() {
                        *v += scratch.total[m];
                    }
                }
                Span::Brute => {
                    for j in 0..row_w {
                        sums.add_texel_column(grid, scratch, r, j);
                    }
                }
                Span::Arc { inner, outer } => {
                    let c = grid.centre;
                    // Columns within `outer` of the azimuth may be above the
                    // horizon, those within `inner` surely are; a column
                    // farther than `outer` has n·ω < −margin.
                    let (o0, o1) = (ceil(c - outer), floor(c + outer));
                    let (i0, i1) = (ceil(c - inner), floor(c + inner));
                    let outer_whole = o1 - o0 + 1 >= row_w;
                    if i1 < i0 {
                        let (s, e) = if outer_whole { (0, row_w - 1) } else { (o0, o1) };
                        for j in s..=e {
                            sums.add_texel_column(grid, scratch, r, j);
                        }
                    } else if i1 - i0 + 1 >= row_w {
                        let whole = &mut sums.whole[r * 9..(r + 1) * 9];
                        for (m, v) in whole.iter_mut().enumerate() {
                            *v += scratch.total[m];
                        }
                    } else {
                        sums.add_arc(grid, scratch, r, i0, i1);
                        if outer_whole {
                            for j in i1 + 1..i0 + row_w {
                                sums.add_texel_column(grid, scratch, r, j);
                            }
                        } else {
                            for j in (o0..i0).chain(i1 + 1..=o1) {
                                sums.add_texel_column(grid, scratch, r, j);
                            }
                        }
                    }
                }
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

/// Fixed number of interleaved texel-row chunks of [`RowArcs::irradiance_grid`]
/// (whatever the thread count, so the sums' order and bits are fixed; rows
/// near the poles cost less, and interleaving keeps the chunks even).
const GRID_CHUNKS: usize = 8;

/// The grid of normals of [`RowArcs::irradiance_grid`].
struct Grid {
    width: usize,
    /// Texel columns per normal column (t = W/width).
    step: usize,
    /// Column 0's azimuth in texel columns (column j's centre is at j):
    /// (½)·t − ½, exact in binary.
    centre: f64,
    /// Per ring: ρ = sin θ and n_z = cos θ.
    rings: Vec<(f64, f64)>,
    /// Per normal column: cos φ and sin φ.
    phi: Vec<(f64, f64)>,
    /// Offset of texel column −[`Grid::lead`] in the extended prefix.
    lead: i64,
    /// Extended prefix positions (columns −lead .. W + lead, wrapping).
    span: usize,
    /// Prefix positions per offset in the strided layout.
    per_offset: usize,
}

impl Grid {
    fn new(arcs: &RowArcs, width: usize, height: usize) -> Self {
        let step = arcs.width / width;
        // Arc ends lie within half a row of a normal's azimuth, which lies
        // in 0..W: positions −W/2 − 1 .. 3W/2 + 2 cover every end.
        let lead = (arcs.width / 2 + 2) as i64;
        let span = arcs.width + 2 * lead as usize + 2;
        Grid {
            width,
            step,
            centre: 0.5 * step as f64 - 0.5,
            rings: (0..height).map(|r| sh::grid_theta(r, height).sin_cos()).collect(),
            phi: (0..width).map(|k| sh::grid_phi(k, width).sin_cos()).map(|(s, c)| (c, s)).collect(),
            lead,
            span,
            per_offset: span.div_ceil(step),
        }
    }
}

/// One texel row, rebuilt per row: its prefix sums per column over a row
/// and a half (wrapping), and its texels, both laid out by column offset
/// modulo t so that the columns t·k + o of k = 0, 1, … are contiguous.
struct RowScratch {
    /// Double-double prefix (hi, lo) of moment m at extended position x:
    /// index (m·t + x mod t)·per_offset + x / t.
    hi: Vec<f64>,
    lo: Vec<f64>,
    /// The row's nine moment totals.
    total: [f64; 9],
    /// Per texel (index (j mod t)·width + j / t): sin θ cos φ, sin θ sin φ,
    /// and L Δω per channel.
    x: Vec<f64>,
    y: Vec<f64>,
    power: [Vec<f64>; 3],
    /// cos θ of the row.
    z: f64,
    /// The row's moments per column, in column order.
    moments: Vec<[f64; 9]>,
}

impl RowScratch {
    fn new(arcs: &RowArcs, grid: &Grid) -> Self {
        let n = 9 * grid.step * grid.per_offset;
        RowScratch {
            hi: vec![0.0; n],
            lo: vec![0.0; n],
            total: [0.0; 9],
            x: vec![0.0; arcs.width],
            y: vec![0.0; arcs.width],
            power: [vec![0.0; arcs.width], vec![0.0; arcs.width], vec![0.0; arcs.width]],
            z: 0.0,
            moments: vec![[0.0; 9]; arcs.width],
        }
    }

    /// Builds row i's prefixes and texels. Moment m = 3·kind + channel of
    /// a texel: L Δω sin θ cos φ (kind 0), L Δω sin θ sin φ (1), L Δω cos θ (2).
    fn fill(&mut self, arcs: &RowArcs, grid: &Grid, i: usize) {
        let (st, ct, w) = (arcs.sin_theta[i], arcs.cos_theta[i], arcs.solid_angle[i]);
        let (t, width) = (grid.step, grid.width);
        let row = &arcs.pixels[i * arcs.width..(i + 1) * arcs.width];
        let moments = &mut self.moments;
        for (j, texel) in row.iter().enumerate() {
            let slot = (j % t) * width + j / t;
            let (x, y) = (st * arcs.cos_phi[j], st * arcs.sin_phi[j]);
            self.x[slot] = x;
            self.y[slot] = y;
            for ch in 0..3 {
                let p = texel[ch] as f64 * w;
                self.power[ch][slot] = p;
                let lit = *texel != [0.0; 3];
                moments[j][ch] = if lit { p * x } else { 0.0 };
                moments[j][3 + ch] = if lit { p * y } else { 0.0 };
                moments[j][6 + ch] = if lit { p * ct } else { 0.0 };
            }
        }
        self.z = ct;
        let mut run = [Dd::default(); 9];
        let row_w = arcs.width as i64;
        let stride = grid.per_offset;
        for x in 0..grid.span {
            let (o, q) = (x % t, x / t);
            for m in 0..9 {
                let at = (m * t + o) * stride + q;
                self.hi[at] = run[m].hi;
                self.lo[at] = run[m].lo;
            }
            let j = (x as i64 - grid.lead).rem_euclid(row_w) as usize;
            for m in 0..9 {
                run[m].add(self.moments[j][m]);
            }
        }
        let mut total = [Dd::default(); 9];
        for texel in &self.moments {
            for m in 0..9 {
                total[m].add(texel[m]);
            }
        }
        self.total = total.map(|d| d.hi + d.lo);
    }
}

/// Per-normal running sums of [`RowArcs::irradiance_grid`].
struct GridSums {
    width: usize,
    /// Moment m of normal (ring r, column k): index (r·9 + m)·width + k.
    moments: Vec<f64>,
    /// Per ring: the moments of rows wholly above every normal's horizon.
    whole: Vec<f64>,
    /// Texels summed one by one, per channel: index (r·3 + ch)·width + k.
    texels: Vec<f64>,
}

impl GridSums {
    fn new(width: usize, height: usize) -> Self {
        GridSums {
            width,
            moments: vec![0.0; 9 * width * height],
            whole: vec![0.0; 9 * height],
            texels: vec![0.0; 3 * width * height],
        }
    }

    fn add(&mut self, other: &GridSums) {
        for (a, b) in self.moments.iter_mut().zip(&other.moments) {
            *a += b;
        }
        for (a, b) in self.whole.iter_mut().zip(&other.whole) {
            *a += b;
        }
        for (a, b) in self.texels.iter_mut().zip(&other.texels) {
            *a += b;
        }
    }

    /// Columns i0 + t·k ..= i1 + t·k as moments, for every normal k of ring r.
    #[inline(always)]
    fn add_arc(&mut self, grid: &Grid, scratch: &RowScratch, r: usize, i0: i64, i1: i64) {
        let (w, t, stride) = (grid.width, grid.step, grid.per_offset);
        let (xs, xe) = ((i0 + grid.lead) as usize, (i1 + 1 + grid.lead) as usize);
        debug_assert!(xe + t * (w - 1) < grid.span, "an arc end beyond the extended prefix");
        let (os, qs) = (xs % t, xs / t);
        let (oe, qe) = (xe % t, xe / t);
        for m in 0..9 {
            let s = (m * t + os) * stride + qs;
            let e = (m * t + oe) * stride + qe;
            let (hs, ls) = (&scratch.hi[s..s + w], &scratch.lo[s..s + w]);
            let (he, le) = (&scratch.hi[e..e + w], &scratch.lo[e..e + w]);
            let out = &mut self.moments[(r * 9 + m) * w..(r * 9 + m + 1) * w];
            for k in 0..w {
                out[k] += (he[k] - hs[k]) + (le[k] - ls[k]);
            }
        }
    }

    /// Texel column j + t·k (wrapping) for every normal k of ring r, with
    /// the brute force's own max(0, n·ω).
    #[inline(always)]
    fn add_texel_column(&mut self, grid: &Grid, scratch: &RowScratch, r: usize, j: i64) {
        let (w, t) = (grid.width, grid.step);
        let j = j.rem_euclid((w * t) as i64) as usize;
        let (o, q0) = (j % t, j / t);
        let (rho, nz) = grid.rings[r];
        let z = nz * scratch.z;
        let base = o * w;
        for k in 0..w {
            let q = if q0 + k >= w { q0 + k - w } else { q0 + k };
            let (cp, sp) = grid.phi[k];
            let c = ((rho * cp) * scratch.x[base + q] + (rho * sp) * scratch.y[base + q] + z).max(0.0);
            for ch in 0..3 {
                self.texels[(r * 3 + ch) * w + k] += c * scratch.power[ch][base + q];
            }
        }
    }

    /// E = n · (moments) + the texels summed one by one, per normal.
    fn irradiance(&self, grid: &Grid) -> Vec<[f64; 3]> {
        let w = self.width;
        let mut out = Vec::with_capacity(w * grid.rings.len());
        for r in 0..grid.rings.len() {
            for k in 0..w {
                let n = sh::grid_direction(r, k, w, grid.rings.len());
                let m = |m: usize| self.moments[(r * 9 + m) * w + k] + self.whole[r * 9 + m];
                out.push(
                    [0, 1, 2].map(|ch| {
                        n[0] * m(ch) + n[1] * m(3 + ch) + n[2] * m(6 + ch) + self.texels[(r * 3 + ch) * w + k]
                    }),
                );
            }
        }
        out
    }
}
