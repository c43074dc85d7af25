//! Light probes: decoding, validation, layouts and sampling.
//!
//! A [`Probe`] is linear RGB radiance in f32 with a [`Layout`]. Everything
//! that reads pixels (projection, brute force, resampling, the GPU upload)
//! goes through [`Geometry`] for directions and solid angles, so a new layout
//! is one entry in `layout.rs`.
//!
//! # Input policy
//!
//! * Formats: OpenEXR (every compression the `exr` crate reads: none, RLE,
//!   ZIP, PIZ, PXR24, B44, DWAA/DWAB; half, float or uint; channels R,G,B
//!   (A ignored) or a single Y/luminance channel), Radiance `.hdr`, and PNG
//!   and JPEG, which are sRGB-decoded to linear.
//! * Bad pixels: NaN, ±Inf and negative values are replaced by 0 and
//!   counted in [`LoadReport`]; radiance is non-negative and finite by
//!   definition, and 0 is the one value that adds no energy.
//! * Size: zero-sized images are refused. Images above [`MAX_TEXELS`] are
//!   refused from their header, before any pixel is allocated. The app and
//!   the brute force reduce big probes with [`Probe::downsample`] (area
//!   averaging, which preserves ∫L dω) and say so.
//!
//! # Memory bounded by design
//!
//! A file from a stranger may claim anything in its header. Before any
//! pixel is read, the header alone must fit a decode budget, the same
//! natively and in the browser (whose wasm memory is 4 GiB at most):
//!
//! * OpenEXR: the headers are read first (exrs's meta data, validated);
//!   every layer's data window is within [`MAX_TEXELS`], the samples of
//!   its channels as stored (half 2 bytes, float and uint 4, subsampling
//!   counted) within [`MAX_DECODE_BYTES`], each block (tile or group of
//!   scan lines) within [`MAX_BLOCK_BYTES`], DWA blocks' section sizes
//!   within their block's, and the offset tables (one 8-byte entry per chunk, every mip
//!   level counted) fit in the file. Only the largest level of the first
//!   layer is decoded; the display window is never allocated.
//! * Radiance, PNG, JPEG: the dimensions from the header within
//!   [`MAX_TEXELS`], and image's [`image::Limits`] set to the same texel
//!   limit and [`MAX_DECODE_BYTES`] for the decoder's own allocations.
//! * Decoding then converts in place or streams (no second full-size copy
//!   per channel), so the largest accepted probe peaks at a stated
//!   multiple of its 400 MB of f32 RGB (docs/robustness.md).

mod decode;
mod layout;

pub use layout::{FACE_CELLS_IN_HCROSS, FACE_NAMES, Geometry, Layout, PixelPosition, probe_to_world, world_to_probe};

use decode::read_file;
pub use decode::write_image;
pub use decode::{MAX_BLOCK_BYTES, MAX_DECODE_BYTES, MAX_TEXELS, decode_image, linear_to_srgb, srgb_to_linear};
use decode::{check_dimensions, sanitize};
use std::fmt;

/// What went wrong reading a probe. Every message names the file.
#[derive(Debug)]
pub enum ProbeError {
    Io { file: String, reason: String },
    Empty { file: String },
    Decode { file: String, reason: String },
    Size { file: String, reason: String },
    Layout { file: String, reason: String },
    Write { file: String, reason: String },
}

impl fmt::Display for ProbeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProbeError::Io { file, reason } => write!(f, "{file}: cannot read: {reason}"),
            ProbeError::Empty { file } => write!(f, "{file}: the file is empty (0 bytes)"),
            ProbeError::Decode { file, reason } => {
                write!(f, "{file}: not a readable image: {reason}")
            }
            ProbeError::Size { file, reason } => write!(f, "{file}: unusable size: {reason}"),
            ProbeError::Layout { file, reason } => write!(f, "{file}: {reason}"),
            ProbeError::Write { file, reason } => write!(f, "{file}: cannot write: {reason}"),
        }
    }
}

impl std::error::Error for ProbeError {}

/// Which layout to read a probe as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LayoutChoice {
    /// From the aspect ratio: 2:1 equirect, 1:1 angular, 4:3 hcross, 3:4 vcross.
    Auto,
    Forced(Layout),
}

/// What decoding changed, for the user to see.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct LoadReport {
    /// Pixels with a NaN or infinite channel, set to 0.
    pub non_finite: usize,
    /// Pixels with a negative channel, set to 0 in that channel.
    pub negative: usize,
    /// Original size if the probe was area-downsampled.
    pub downsampled_from: Option<(usize, usize)>,
}

impl LoadReport {
    /// Human-readable warnings, one per line; empty if nothing changed.
    pub fn warnings(&self, file: &str) -> Vec<String> {
        let mut out = Vec::new();
        if self.non_finite > 0 {
            out.push(format!("{file}: {} pixel(s) had NaN or infinite values; set to 0", self.non_finite));
        }
        if self.negative > 0 {
            out.push(format!("{file}: {} pixel(s) had negative values; clamped to 0", self.negative));
        }
        if let Some((w, h)) = self.downsampled_from {
            out.push(format!("{file}: downsampled from {w}×{h} by area averaging"));
        }
        out
    }
}

/// A decoded light probe: linear RGB radiance, row-major, row 0 at the top.
#[derive(Clone, Debug)]
pub struct Probe {
    pub name: String,
    pub geometry: Geometry,
    pub pixels: Vec<[f32; 3]>,
    pub report: LoadReport,
}

/// A decoded image before a layout is chosen.
#[derive(Clone, Debug)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<[f32; 3]>,
}

impl Probe {
    /// A probe from linear pixels, validated like a decoded file.
    pub fn from_pixels(
        name: &str,
        layout: Layout,
        width: usize,
        height: usize,
        pixels: Vec<[f32; 3]>,
    ) -> Result<Probe, ProbeError> {
        let image = Image { width, height, pixels };
        Probe::from_image(name, image, LayoutChoice::Forced(layout))
    }

    /// Builds a probe from an image, choosing or checking the layout and
    /// replacing bad pixels.
    pub fn from_image(name: &str, mut image: Image, choice: LayoutChoice) -> Result<Probe, ProbeError> {
        check_dimensions(name, image.width, image.height)?;
        if image.pixels.len() != image.width * image.height {
            return Err(ProbeError::Size {
                file: name.into(),
                reason: format!("{} pixels given for {}×{}", image.pixels.len(), image.width, image.height),
            });
        }
        let layout = match choice {
            LayoutChoice::Forced(l) => {
                l.check_size(image.width, image.height).map_err(|reason| ProbeError::Layout { file: name.into(), reason })?;
                l
            }
            LayoutChoice::Auto => Layout::detect(image.width, image.height).ok_or_else(|| ProbeError::Layout {
                file: name.into(),
                reason: format!(
                    "cannot tell the layout of a {}×{} image (2:1 equirect, 1:1 angular, 4:3 hcross, 3:4 vcross); name one with --layout",
                    image.width, image.height
                ),
            })?,
        };
        let report = sanitize(&mut image.pixels);
        Ok(Probe {
            name: name.into(),
            geometry: Geometry::new(layout, image.width, image.height),
            pixels: image.pixels,
            report,
        })
    }

    /// Decodes a probe from file bytes; `name` is used in messages.
    pub fn decode(name: &str, bytes: &[u8], choice: LayoutChoice) -> Result<Probe, ProbeError> {
        Probe::from_image(name, decode_image(name, bytes)?, choice)
    }

    /// Reads a probe from disk. A path containing `{face}` names six face
    /// files, `{face}` standing for px, nx, py, ny, pz, nz in turn. (In
    /// the browser there are no files to read: an error says so.)
    pub fn load(path: &str, choice: LayoutChoice) -> Result<Probe, ProbeError> {
        if path.contains("{face}") {
            let mut faces = Vec::with_capacity(6);
            for f in FACE_NAMES {
                let p = path.replace("{face}", f);
                faces.push(decode_image(&p, &read_file(&p)?)?);
            }
            return Probe::from_faces(path, faces);
        }
        Probe::decode(path, &read_file(path)?, choice)
    }

    /// Assembles six square faces (order px, nx, py, ny, pz, nz) into a
    /// horizontal cross.
    pub fn from_faces(name: &str, faces: Vec<Image>) -> Result<Probe, ProbeError> {
        let bad = |reason: String| ProbeError::Layout { file: name.into(), reason };
        if faces.len() != 6 {
            return Err(bad(format!("six faces are needed, {} given", faces.len())));
        }
        let n = faces[0].width;
        for (face, name) in faces.iter().zip(FACE_NAMES) {
            if face.width != n || face.height != n {
                return Err(bad(format!(
                    "face {name} is {}×{}; all faces must be square and {n}×{n}",
                    face.width, face.height
                )));
            }
        }
        let (w, h) = Layout::HCross.image_size(n);
        let mut pixels = vec![[0.0f32; 3]; w * h];
        for (face, (cr, cc)) in faces.iter().zip(FACE_CELLS_IN_HCROSS) {
            for r in 0..n {
                let dst = (cr * n + r) * w + cc * n;
                pixels[dst..dst + n].copy_from_slice(&face.pixels[r * n..(r + 1) * n]);
            }
        }
        Probe::from_image(name, Image { width: w, height: h, pixels }, LayoutChoice::Forced(Layout::HCross))
    }

    pub fn layout(&self) -> Layout {
        self.geometry.layout
    }

    pub fn width(&self) -> usize {
        self.geometry.width
    }

    pub fn height(&self) -> usize {
        self.geometry.height
    }

    pub fn texel(&self, row: usize, col: usize) -> [f32; 3] {
        self.pixels[row * self.width() + col]
    }

    /// Radiance in direction `d` (probe frame, unit), bilinear between texel
    /// centres; equirect wraps in longitude, cube faces clamp at their edges.
    pub fn sample(&self, d: [f64; 3]) -> [f32; 3] {
        let p = self.geometry.direction_to_pixel(d);
        let [x0b, y0b, x1b, y1b] = p.bounds;
        let fx = p.x - 0.5;
        let fy = (p.y - 0.5).clamp(y0b as f64, (y1b - 1) as f64);
        let (ix, iy) = (fx.floor(), fy.floor());
        let (tx, ty) = ((fx - ix) as f32, (fy - iy) as f32);
        let width = (x1b - x0b) as i64;
        let col = |c: i64| -> usize {
            if p.wrap_x {
                (c - x0b as i64).rem_euclid(width) as usize + x0b
            } else {
                c.clamp(x0b as i64, x1b as i64 - 1) as usize
            }
        };
        let row = |r: i64| r.clamp(y0b as i64, y1b as i64 - 1) as usize;
        let (c0, c1) = (col(ix as i64), col(ix as i64 + 1));
        let (r0, r1) = (row(iy as i64), row(iy as i64 + 1));
        let (a, b, c, d) = (self.texel(r0, c0), self.texel(r0, c1), self.texel(r1, c0), self.texel(r1, c1));
        let mut out = [0.0; 3];
        for ch in 0..3 {
            let top = a[ch] + (b[ch] - a[ch]) * tx;
            let bottom = c[ch] + (d[ch] - c[ch]) * tx;
            out[ch] = top + (bottom - top) * ty;
        }
        out
    }

    /// Resamples into another layout: each output texel averages 2×2
    /// bilinear samples of this probe (n is the resolution parameter of
    /// [`Layout::image_size`]).
    /// Resampling into the probe's own layout and size is an exact copy.
    pub fn resample(&self, layout: Layout, n: usize) -> Probe {
        let (w, h) = layout.image_size(n.max(1));
        let geometry = Geometry::new(layout, w, h);
        if geometry == self.geometry {
            return self.clone();
        }
        let sub = Geometry::new(layout, 2 * w, 2 * h);
        let mut pixels = vec![[0.0f32; 3]; w * h];
        for row in 0..h {
            for col in 0..w {
                if geometry.texel_solid_angle(row, col) == 0.0 {
                    continue;
                }
                let mut sum = [0.0f32; 3];
                let mut count = 0.0f32;
                for (sr, sc) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                    if let Some(d) = sub.texel_direction(2 * row + sr, 2 * col + sc) {
                        let v = self.sample(d);
                        for ch in 0..3 {
                            sum[ch] += v[ch];
                        }
                        count += 1.0;
                    }
                }
                if count > 0.0 {
                    pixels[row * w + col] = sum.map(|v| v / count);
                }
            }
        }
        Probe { name: format!("{} as {}", self.name, layout.name()), geometry, pixels, report: self.report.clone() }
    }

    /// Area-averaging downsample by an integer factor (each output texel is
    /// the solid-angle-weighted mean of a factor×factor block), so ∫L dω is
    /// preserved. The size must divide; crosses keep whole faces.
    pub fn downsample(&self, factor: usize) -> Probe {
        if factor <= 1 || !self.width().is_multiple_of(factor) || !self.height().is_multiple_of(factor) {
            return self.clone();
        }
        let (w, h) = (self.width() / factor, self.height() / factor);
        let mut pixels = vec![[0.0f32; 3]; w * h];
        for row in 0..h {
            for col in 0..w {
                let mut sum = [0.0f64; 3];
                let mut weight = 0.0;
                for r in row * factor..(row + 1) * factor {
                    for c in col * factor..(col + 1) * factor {
                        let sa = self.geometry.texel_solid_angle(r, c);
                        let v = self.texel(r, c);
                        for ch in 0..3 {
                            sum[ch] += sa * v[ch] as f64;
                        }
                        weight += sa;
                    }
                }
                if weight > 0.0 {
                    pixels[row * w + col] = sum.map(|v| (v / weight) as f32);
                }
            }
        }
        let mut report = self.report.clone();
        report.downsampled_from.get_or_insert((self.width(), self.height()));
        Probe { name: self.name.clone(), geometry: Geometry::new(self.layout(), w, h), pixels, report }
    }

    /// The smallest power-of-two factor that brings the probe to at most
    /// `max_texels` texels (1 if it is already within budget).
    pub fn downsample_factor_for(&self, max_texels: usize) -> usize {
        let mut factor = 1;
        while (self.width() / factor) * (self.height() / factor) > max_texels
            && self.width().is_multiple_of(2 * factor)
            && self.height().is_multiple_of(2 * factor)
        {
            factor *= 2;
        }
        factor
    }

    /// Area-downsampled by [`Probe::downsample_factor_for`] `max_texels`
    /// (an exact copy when it is within budget).
    pub fn downsampled_to(&self, max_texels: usize) -> Probe {
        self.downsample(self.downsample_factor_for(max_texels))
    }
}

impl Probe {
    /// A generated hard case: a small sun on black (equirect, `width`×`width/2`).
    /// Texels whose centre lies within `radius` radians of `direction` (probe
    /// frame) get `radiance`; every other texel is `sky`. With the sun 10⁵
    /// times the sky, low orders ring below zero.
    pub fn sun(name: &str, width: usize, direction: [f64; 3], radius: f64, radiance: f32, sky: f32) -> Probe {
        let height = (width / 2).max(1);
        let width = 2 * height;
        let geometry = Geometry::new(Layout::Equirect, width, height);
        let n = (direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]).sqrt();
        let s = direction.map(|v| v / n.max(1e-300));
        let cos_radius = radius.cos();
        let pixels = (0..height)
            .flat_map(|row| (0..width).map(move |col| (row, col)))
            .map(|(row, col)| {
                let d = geometry.texel_direction(row, col).unwrap_or([0.0, 0.0, 1.0]);
                let inside = d[0] * s[0] + d[1] * s[1] + d[2] * s[2] >= cos_radius;
                [if inside { radiance } else { sky }; 3]
            })
            .collect();
        Probe { name: name.into(), geometry, pixels, report: LoadReport::default() }
    }

    /// A deterministic HDR-like equirect probe (`width`×`height`, at least
    /// 1×1): a smooth sky, a 5000× sun and per-texel noise from a fixed seed.
    /// The input of the benchmarks and `shlab bench`, so their figures are
    /// comparable run to run.
    pub fn seeded_sky(width: usize, height: usize) -> Probe {
        let (width, height) = (width.max(1), height.max(1));
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut noise = move || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut pixels = Vec::with_capacity(width * height);
        for row in 0..height {
            for col in 0..width {
                let sky = 1.0 - row as f32 / height as f32;
                let sun = if row * 8 / height == 2 && col * 64 / width == 10 { 5000.0 } else { 0.0 };
                let n = noise();
                pixels.push([sky + sun + 0.1 * n, 0.8 * sky + sun, 0.5 + sun * 0.9 + 0.05 * n]);
            }
        }
        let geometry = Geometry::new(Layout::Equirect, width, height);
        Probe { name: "seeded".into(), geometry, pixels, report: LoadReport::default() }
    }
}
