//! The exact irradiance without the O(S·T) cost: a tile hierarchy over the
//! probe.
//!
//! # Why it is exact
//!
//! The brute force sums E(n) = Σ_i L_i Δω_i max(0, n·ω_i) over every texel
//! i for every normal n. The `max` is the only thing that stops the sum
//! from being linear in n. For a set of texels that all lie above n's
//! horizon (n·ω_i ≥ 0 for each), the `max` does nothing, and
//!
//! Σ_i L_i Δω_i (n·ω_i) = n · (Σ_i L_i Δω_i ω_i) = n · M,
//!
//! one dot product with the set's *first moment* M (a 3-vector per colour
//! channel, computed once). A set entirely below the horizon adds 0. Only
//! the texels near the terminator (the great circle n·ω = 0) need their
//! own `max`. Nothing is approximated: the sums are regrouped, so the
//! result equals the brute force up to floating-point round-off (f64
//! moments, measured ~1e-15 relative).
//!
//! # The hierarchy
//!
//! The probe image is split recursively into tiles (halving the longer
//! side of a pixel rectangle, whatever the layout) down to leaves of at
//! most [`LEAF_TEXELS`] texels. Each tile keeps its moments and a bounding
//! cone (axis a, half-angle α) of its texel directions. For a normal n,
//! with t = n·a: the tile is all above the horizon when t > sin α, all
//! below when t < −sin α, otherwise the terminator cuts it and its children
//! are visited. A great circle crosses about O(√S) of the S texels' tiles
//! at the finest level, so E(n) costs about O(√S) instead of O(S): T
//! normals cost O(T·√S) instead of the brute force's O(S·T).
//!
//! # Equirect probes: one arc per row
//!
//! [`IrradianceHierarchy`] picks the cheaper exact method per layout. On the
//! latitude–longitude grid every texel row is a circle of constant θ, whose
//! texels above a normal's horizon form one arc: with prefix sums along the
//! rows ([`super::arcs`]) a row costs O(1), so E(n) costs O(H) = O(√S) with
//! a far smaller constant than the tiles (measured: the tiles visit about
//! 5% of the texels per normal on a 1024×512 probe, the arcs about 0.5%).
//! The other layouts keep the tile hierarchy.

use super::arcs::RowArcs;
use crate::probe::{Layout, Probe};

/// The exact irradiance of a probe, Σ L Δω max(0, n·ω) regrouped so that
/// it costs far less than the brute force: row arcs on an equirect probe,
/// the tile hierarchy on every other layout. Build once, evaluate E(n) for
/// any number of normals.
#[derive(Clone, Debug)]
pub enum IrradianceHierarchy {
    /// Prefix sums along the rows of an equirect probe ([`RowArcs`]).
    Rows(RowArcs),
    /// The tile hierarchy with bounding cones ([`TileHierarchy`]).
    Tiles(TileHierarchy),
}

impl IrradianceHierarchy {
    /// Builds the fastest exact structure for `probe`'s layout.
    pub fn new(probe: &Probe) -> Self {
        match probe.geometry.layout {
            Layout::Equirect => IrradianceHierarchy::Rows(RowArcs::new(probe)),
            _ => IrradianceHierarchy::Tiles(TileHierarchy::new(probe)),
        }
    }

    /// Number of texels summed (non-black, inside the layout's domain).
    pub fn texel_count(&self) -> usize {
        match self {
            IrradianceHierarchy::Rows(r) => r.texel_count(),
            IrradianceHierarchy::Tiles(t) => t.texel_count(),
        }
    }

    /// E(n) = Σ L Δω max(0, n·ω) for a unit normal n (probe frame), per
    /// channel: the same sum as the brute force, regrouped.
    pub fn irradiance(&self, n: [f64; 3]) -> [f64; 3] {
        match self {
            IrradianceHierarchy::Rows(r) => r.irradiance(n),
            IrradianceHierarchy::Tiles(t) => t.irradiance(n),
        }
    }

    /// E at every normal of row `row` of a `width`×`height` grid of normals
    /// ([`crate::sh::grid_direction`]).
    pub fn irradiance_grid_row(&self, width: usize, height: usize, row: usize) -> Vec<[f64; 3]> {
        match self {
            IrradianceHierarchy::Rows(r) => r.irradiance_grid_row(width, height, row),
            IrradianceHierarchy::Tiles(t) => {
                (0..width).map(|col| t.irradiance(crate::sh::grid_direction(row, col, width, height))).collect()
            }
        }
    }

    /// What E(n) cost: (tiles or rows visited, texels summed one by one).
    pub fn work(&self, n: [f64; 3]) -> (usize, usize) {
        match self {
            IrradianceHierarchy::Rows(r) => r.work(n),
            IrradianceHierarchy::Tiles(t) => t.work(n),
        }
    }
}

/// Texels per leaf tile at most: a leaf that the terminator cuts is summed
/// texel by texel, so small leaves do less brute force and large leaves
/// walk fewer tiles (measured best between 16 and 64).
pub const LEAF_TEXELS: usize = 32;

/// A tile is "all above" only when n·a exceeds sin α by this much, so that
/// round-off in the cone test never drops a texel that lies a hair below
/// the horizon into the moment sum (it would add w·(n·ω) ≈ −1e-16·w).
const CLASSIFY_MARGIN: f64 = 1e-12;

/// One tile: the cone around its texel directions, its moments, and either
/// two children or a leaf range of texels.
#[derive(Clone, Debug)]
struct Tile {
    /// Unit axis of the bounding cone.
    axis: [f64; 3],
    /// sin of the cone's half-angle; 2 (never passes a test) when the cone
    /// is not inside one hemisphere.
    sin_half_angle: f64,
    /// Σ L Δω ω per channel: `moment[ch]` is a 3-vector.
    moment: [[f64; 3]; 3],
    /// Children (indices into the tile list), or none for a leaf.
    children: Option<[u32; 2]>,
    /// The tile's texels in the reordered arrays: start..end.
    start: u32,
    end: u32,
}

/// The tile hierarchy of one probe (any layout): build once, evaluate E(n)
/// for any number of normals.
#[derive(Clone, Debug)]
pub struct TileHierarchy {
    tiles: Vec<Tile>,
    root: Option<u32>,
    /// Texel directions (probe frame), structure of arrays, in leaf order.
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    /// L Δω per channel, same order.
    power: [Vec<f64>; 3],
}

impl TileHierarchy {
    /// Builds the hierarchy over every texel of `probe` (black texels and
    /// texels outside the layout's domain add nothing and are left out).
    pub fn new(probe: &Probe) -> Self {
        let g = probe.geometry;
        let mut h = TileHierarchy {
            tiles: Vec::new(),
            root: None,
            x: Vec::new(),
            y: Vec::new(),
            z: Vec::new(),
            power: [Vec::new(), Vec::new(), Vec::new()],
        };
        h.root = h.build(probe, 0, g.height, 0, g.width);
        h
    }

    /// Number of texels the hierarchy holds (non-black, inside the domain).
    pub fn texel_count(&self) -> usize {
        self.x.len()
    }

    fn build(&mut self, probe: &Probe, r0: usize, r1: usize, c0: usize, c1: usize) -> Option<u32> {
        let (rows, cols) = (r1 - r0, c1 - c0);
        if rows * cols <= LEAF_TEXELS {
            return self.leaf(probe, r0, r1, c0, c1);
        }
        let children = if cols >= rows {
            let mid = c0 + cols / 2;
            [self.build(probe, r0, r1, c0, mid), self.build(probe, r0, r1, mid, c1)]
        } else {
            let mid = r0 + rows / 2;
            [self.build(probe, r0, mid, c0, c1), self.build(probe, mid, r1, c0, c1)]
        };
        match children {
            [None, None] => None,
            [Some(a), None] | [None, Some(a)] => Some(a),
            [Some(a), Some(b)] => {
                let (ta, tb) = (&self.tiles[a as usize], &self.tiles[b as usize]);
                let moment = std::array::from_fn(|ch| std::array::from_fn(|k| ta.moment[ch][k] + tb.moment[ch][k]));
                // Children's texels are appended one after the other.
                let (start, end) = (ta.start.min(tb.start), ta.end.max(tb.end));
                Some(self.push(moment, Some([a, b]), start, end))
            }
        }
    }

    fn leaf(&mut self, probe: &Probe, r0: usize, r1: usize, c0: usize, c1: usize) -> Option<u32> {
        let g = probe.geometry;
        let start = self.x.len();
        let mut moment = [[0.0f64; 3]; 3];
        for row in r0..r1 {
            for col in c0..c1 {
                let texel = probe.texel(row, col);
                if texel == [0.0; 3] {
                    continue;
                }
                let Some(d) = g.texel_direction(row, col) else { continue };
                let w = g.texel_solid_angle(row, col);
                if w == 0.0 {
                    continue;
                }
                self.x.push(d[0]);
                self.y.push(d[1]);
                self.z.push(d[2]);
                for ch in 0..3 {
                    let p = texel[ch] as f64 * w;
                    self.power[ch].push(p);
                    for k in 0..3 {
                        moment[ch][k] += p * d[k];
                    }
                }
            }
        }
        let end = self.x.len();
        (end > start).then(|| self.push(moment, None, start as u32, end as u32))
    }

    /// Adds a tile with the bounding cone of texels start..end.
    fn push(&mut self, moment: [[f64; 3]; 3], children: Option<[u32; 2]>, start: u32, end: u32) -> u32 {
        let range = start as usize..end as usize;
        let mut sum = [0.0f64; 3];
        for i in range.clone() {
            sum[0] += self.x[i];
            sum[1] += self.y[i];
            sum[2] += self.z[i];
        }
        let len = (sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]).sqrt();
        let mut axis = [0.0, 0.0, 1.0];
        let mut sin_half_angle = 2.0;
        if len > 1e-9 * range.len() as f64 {
            axis = sum.map(|v| v / len);
            // sin α = max |a × ω| over the texels, valid while every
            // texel is within 90° of the axis (a · ω > 0).
            let mut max_sin2 = 0.0f64;
            let mut within = true;
            for i in range {
                let d = [self.x[i], self.y[i], self.z[i]];
                let dot = axis[0] * d[0] + axis[1] * d[1] + axis[2] * d[2];
                if dot <= 0.0 {
                    within = false;
                    break;
                }
                let c =
                    [axis[1] * d[2] - axis[2] * d[1], axis[2] * d[0] - axis[0] * d[2], axis[0] * d[1] - axis[1] * d[0]];
                max_sin2 = max_sin2.max(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
            }
            if within {
                // Round the sine up by a few ulps: the cone must contain
                // every texel, never just miss one.
                sin_half_angle = max_sin2.sqrt() * (1.0 + 1e-12) + 1e-15;
            }
        }
        self.tiles.push(Tile { axis, sin_half_angle, moment, children, start, end });
        (self.tiles.len() - 1) as u32
    }

    /// E(n) = Σ L Δω max(0, n·ω) for a unit normal n (probe frame), per
    /// channel: the same sum as the brute force, regrouped.
    pub fn irradiance(&self, n: [f64; 3]) -> [f64; 3] {
        let mut sum = [0.0f64; 3];
        let Some(root) = self.root else { return sum };
        // Depth-first; a binary tree over at most 2^26 texels is < 64 deep.
        let mut stack = [0u32; 128];
        stack[0] = root;
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let tile = &self.tiles[stack[top] as usize];
            let t = n[0] * tile.axis[0] + n[1] * tile.axis[1] + n[2] * tile.axis[2];
            if t > tile.sin_half_angle + CLASSIFY_MARGIN {
                for ch in 0..3 {
                    let m = &tile.moment[ch];
                    sum[ch] += n[0] * m[0] + n[1] * m[1] + n[2] * m[2];
                }
            } else if t < -tile.sin_half_angle - CLASSIFY_MARGIN {
                // Entirely below the horizon: adds nothing.
            } else if let Some([a, b]) = tile.children {
                stack[top] = a;
                stack[top + 1] = b;
                top += 2;
            } else {
                let leaf = self.leaf_sum(n, tile.start as usize, tile.end as usize);
                for ch in 0..3 {
                    sum[ch] += leaf[ch];
                }
            }
        }
        sum
    }

    /// The brute force over one leaf's texels (branch-free, so it
    /// vectorises).
    #[inline]
    fn leaf_sum(&self, n: [f64; 3], start: usize, end: usize) -> [f64; 3] {
        let (x, y, z) = (&self.x[start..end], &self.y[start..end], &self.z[start..end]);
        let (r, g, b) = (&self.power[0][start..end], &self.power[1][start..end], &self.power[2][start..end]);
        let mut sum = [0.0f64; 3];
        for i in 0..x.len() {
            let c = (n[0] * x[i] + n[1] * y[i] + n[2] * z[i]).max(0.0);
            sum[0] += c * r[i];
            sum[1] += c * g[i];
            sum[2] += c * b[i];
        }
        sum
    }

    /// Tiles visited and leaf texels summed for one normal: what E(n) cost
    /// (for the benchmark and the cost figure).
    pub fn work(&self, n: [f64; 3]) -> (usize, usize) {
        let (mut tiles, mut texels) = (0, 0);
        let Some(root) = self.root else { return (0, 0) };
        let mut stack = vec![root];
        while let Some(i) = stack.pop() {
            tiles += 1;
            let tile = &self.tiles[i as usize];
            let t = n[0] * tile.axis[0] + n[1] * tile.axis[1] + n[2] * tile.axis[2];
            if t.abs() > tile.sin_half_angle + CLASSIFY_MARGIN {
                continue;
            }
            match tile.children {
                Some([a, b]) => stack.extend([a, b]),
                None => texels += (tile.end - tile.start) as usize,
            }
        }
        (tiles, texels)
    }
}
