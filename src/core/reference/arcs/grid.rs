//! The exact map on a regular grid of normals whose width divides the
//! probe's: the row arcs of [`super::RowArcs`] shifted along each ring
//! instead of worked out per normal (see [`RowArcs::irradiance_grid`]).

use super::*;

impl RowArcs {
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
        crate::platform::enable_simd();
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
