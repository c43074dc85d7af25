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
//!   multiple of its 400 MB of f32 RGB (README, "Robustness").

mod layout;

pub use layout::{FACE_CELLS_IN_HCROSS, FACE_NAMES, Geometry, Layout, PixelPosition, probe_to_world, world_to_probe};

use std::fmt;
use std::io::Cursor;

/// Largest probe decoded: 8192×4096 texels (400 MB as f32 RGB). Larger files
/// are refused from their header, before decoding.
pub const MAX_TEXELS: usize = 8192 * 4096;

/// Bytes the decoders may hold for one probe's samples as the file stores
/// them, checked from the header before any pixel is read: 8192×4096
/// texels × 4 channels × 4 bytes = 512 MiB (an RGBA float EXR or a
/// float Radiance file at the largest accepted size fits; more channels,
/// more layers' worth, or a larger claim is refused).
pub const MAX_DECODE_BYTES: usize = MAX_TEXELS * 16;

/// Bytes of one OpenEXR block as stored (a tile or a group of scan lines),
/// 64 MiB: DWA decodes a block in f32 at up to 8 bytes per stored byte, so
/// a block costs at most 512 MiB. A 256-line DWAB block of an 8192-wide
/// RGBA float image holds 32 MiB.
pub const MAX_BLOCK_BYTES: usize = 64 << 20;

/// Refuses a header whose samples would need more than [`MAX_DECODE_BYTES`].
fn check_decode_bytes(name: &str, width: usize, height: usize, what: &str, bytes: usize) -> Result<(), ProbeError> {
    if bytes > MAX_DECODE_BYTES {
        return Err(ProbeError::Size {
            file: name.into(),
            reason: format!(
                "{width}×{height} with {what} needs {} MiB to decode, over the budget of {} MiB",
                bytes >> 20,
                MAX_DECODE_BYTES >> 20
            ),
        });
    }
    Ok(())
}

/// The decode budget of an OpenEXR file, from its headers alone: every
/// layer's data window within [`MAX_TEXELS`], its channels' samples within
/// [`MAX_DECODE_BYTES`], tiles no larger than the limit, and offset tables
/// that fit in the file (each chunk has an 8-byte entry). The display
/// window is never allocated (only the data window is decoded).
fn check_exr_headers(name: &str, headers: &[exr::meta::header::Header], file_len: usize) -> Result<(), ProbeError> {
    let mut chunks = 0usize;
    for header in headers {
        let (width, height) = (header.layer_size.width(), header.layer_size.height());
        check_dimensions(name, width, height)?;
        let mut bytes = 0usize;
        for channel in &header.channels.list {
            let (sx, sy) = (channel.sampling.x().max(1), channel.sampling.y().max(1));
            let samples = width.div_ceil(sx).saturating_mul(height.div_ceil(sy));
            bytes = bytes.saturating_add(samples.saturating_mul(channel.sample_type.bytes_per_sample()));
        }
        let what = format!("{} channel(s)", header.channels.list.len());
        check_decode_bytes(name, width, height, &what, bytes)?;
        // One block (a tile, or a group of scan lines) is decompressed at
        // once, and DWA's DCT works on it in f32 at up to 8 bytes per stored
        // byte: bound it (the fuzz test found a 1.5 GiB request from one
        // block of a mutated file within the texel limit).
        let block_texels = match &header.blocks {
            exr::meta::BlockDescription::Tiles(tiles) => {
                tiles.tile_size.width().saturating_mul(tiles.tile_size.height())
            }
            exr::meta::BlockDescription::ScanLines => header.compression.scan_lines_per_block().saturating_mul(width),
        }
        .min(width.saturating_mul(height));
        let block_bytes = block_texels.saturating_mul(header.channels.bytes_per_pixel);
        // DWA's DCT keeps 768 bytes (3 × 64 f32) per 8×8 cell of a block,
        // even for one channel and a one-line block: bound that too (the long
        // fuzz run found a 16-million-texel-wide, one-channel image asking 1.5 GiB).
        if matches!(header.compression, exr::compression::Compression::DWAA(_) | exr::compression::Compression::DWAB(_))
        {
            let (bw, bh) = match &header.blocks {
                exr::meta::BlockDescription::Tiles(t) => {
                    (t.tile_size.width().min(width), t.tile_size.height().min(height))
                }
                exr::meta::BlockDescription::ScanLines => {
                    (width, header.compression.scan_lines_per_block().min(height))
                }
            };
            let dct_bytes = bw.div_ceil(8).saturating_mul(bh.div_ceil(8)).saturating_mul(768);
            if dct_bytes > MAX_BLOCK_BYTES * 4 {
                return Err(ProbeError::Size {
                    file: name.into(),
                    reason: format!(
                        "one DWA block of {bw}×{bh} texels needs {} MiB to decode, over the limit of {} MiB",
                        dct_bytes >> 20,
                        (MAX_BLOCK_BYTES * 4) >> 20
                    ),
                });
            }
        }
        if block_bytes > MAX_BLOCK_BYTES {
            return Err(ProbeError::Size {
                file: name.into(),
                reason: format!(
                    "one block of {block_texels} texels holds {} MiB, over the limit of {} MiB a block",
                    block_bytes >> 20,
                    MAX_BLOCK_BYTES >> 20
                ),
            });
        }
        chunks = chunks.saturating_add(header.chunk_count);
    }
    if chunks.saturating_mul(8) > file_len {
        return Err(ProbeError::Decode {
            file: name.into(),
            reason: format!("the headers claim {chunks} chunks but the file has only {file_len} bytes (truncated?)"),
        });
    }
    Ok(())
}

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
    /// files, `{face}` standing for px, nx, py, ny, pz, nz in turn.
    #[cfg(not(target_arch = "wasm32"))]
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

fn check_dimensions(name: &str, width: usize, height: usize) -> Result<(), ProbeError> {
    if width == 0 || height == 0 {
        return Err(ProbeError::Size { file: name.into(), reason: format!("{width}×{height} has no pixels") });
    }
    let texels = width.saturating_mul(height);
    if texels > MAX_TEXELS {
        return Err(ProbeError::Size {
            file: name.into(),
            reason: format!(
                "{width}×{height} = {texels} texels is over the limit of {MAX_TEXELS} (8192×4096); downsample it first"
            ),
        });
    }
    Ok(())
}

/// Replaces NaN/±Inf pixels by 0 and clamps negative channels to 0.
fn sanitize(pixels: &mut [[f32; 3]]) -> LoadReport {
    let mut report = LoadReport::default();
    for p in pixels.iter_mut() {
        if p.iter().any(|v| !v.is_finite()) {
            *p = [0.0; 3];
            report.non_finite += 1;
        } else if p.iter().any(|&v| v < 0.0) {
            *p = p.map(|v| v.max(0.0));
            report.negative += 1;
        }
    }
    report
}

#[cfg(not(target_arch = "wasm32"))]
fn read_file(path: &str) -> Result<Vec<u8>, ProbeError> {
    std::fs::read(path).map_err(|e| ProbeError::Io { file: path.into(), reason: e.to_string() })
}

const EXR_MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

/// Decodes any supported file into linear RGB.
pub fn decode_image(name: &str, bytes: &[u8]) -> Result<Image, ProbeError> {
    if bytes.is_empty() {
        return Err(ProbeError::Empty { file: name.into() });
    }
    if bytes.starts_with(&EXR_MAGIC) { decode_exr(name, bytes) } else { decode_with_image_crate(name, bytes) }
}

fn decode_err(name: &str, reason: impl fmt::Display) -> ProbeError {
    ProbeError::Decode { file: name.into(), reason: reason.to_string() }
}

/// DWAA/DWAB blocks open with eleven 64-bit counters (section sizes and
/// coefficient counts) from which the exr crate preallocates its buffers.
/// Each is bounded here by a generous multiple of its block's size (8×8
/// DCT padding, 4 bytes a sample) before anything is decompressed: the
/// fuzz test found a ZIP file turned DWA by one flipped byte whose RLE
/// section claimed 256 GiB (tests/data/bad/fuzz-exr-5479-*).
fn check_dwa_chunks(name: &str, reader: exr::block::reader::Reader<Cursor<&[u8]>>) -> Result<(), ProbeError> {
    use exr::block::chunk::CompressedBlock;
    use exr::compression::Compression;
    let is_dwa = |c: Compression| matches!(c, Compression::DWAA(_) | Compression::DWAB(_));
    if !reader.headers().iter().any(|h| is_dwa(h.compression)) {
        return Ok(());
    }
    let headers = reader.headers().to_vec();
    for chunk in reader.all_chunks(false).map_err(|e| decode_err(name, e))? {
        let chunk = chunk.map_err(|e| decode_err(name, e))?;
        let Some(header) = headers.get(chunk.layer_index).filter(|h| is_dwa(h.compression)) else { continue };
        let data = match &chunk.compressed_block {
            CompressedBlock::ScanLine(block) => &block.compressed_pixels_le,
            CompressedBlock::Tile(block) => &block.compressed_pixels_le,
            _ => continue,
        };
        let indices = header.get_block_data_indices(&chunk.compressed_block).map_err(|e| decode_err(name, e))?;
        let block = header.get_absolute_block_pixel_coordinates(indices).map_err(|e| decode_err(name, e))?;
        let (w, h) = (block.size.width(), block.size.height());
        // Stored raw when compression does not help; a short header is the crate's to report.
        if data.len() == w.saturating_mul(h).saturating_mul(header.channels.bytes_per_pixel) || data.len() < 88 {
            continue;
        }
        let channels = header.channels.list.len();
        let bound = 4usize.saturating_mul(w + 8).saturating_mul(h + 8).saturating_mul(channels).saturating_add(4096);
        // Counters 1..=9: the section sizes and the AC/DC counts.
        for field in data[8..80].chunks_exact(8) {
            let value = u64::from_le_bytes(field.try_into().expect("chunks_exact gives 8 bytes"));
            if value > bound as u64 {
                return Err(decode_err(
                    name,
                    format!("a DWA block of {w}×{h} texels claims a section of {value} bytes (at most {bound} fit)"),
                ));
            }
        }
    }
    Ok(())
}

fn decode_exr(name: &str, bytes: &[u8]) -> Result<Image, ProbeError> {
    use exr::prelude::{ReadChannels, ReadLayers};
    // Headers first (validated, not pedantic): refuse what would not fit
    // the budget before a single pixel is allocated.
    let reader = exr::block::read(Cursor::new(bytes), false).map_err(|e| decode_err(name, e))?;
    check_exr_headers(name, reader.headers(), bytes.len())?;
    check_dwa_chunks(name, reader)?;

    let reader = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes();
    #[cfg(target_arch = "wasm32")]
    let reader = reader.non_parallel();
    let image = reader.from_buffered(Cursor::new(bytes)).map_err(|e| decode_err(name, e))?;
    let layer = &image.layer_data;
    let (width, height) = (layer.size.width(), layer.size.height());
    check_dimensions(name, width, height)?;
    let channels = &layer.channel_data.list;
    // Subsampled channels hold fewer samples than texels: refuse, never index past them.
    if let Some(c) = channels.iter().find(|c| c.sample_data.len() != width * height) {
        return Err(decode_err(
            name,
            format!(
                "channel {} holds {} samples for {width}×{height} texels (subsampled channels are not supported)",
                c.name,
                c.sample_data.len()
            ),
        ));
    }
    let find = |want: &str| {
        channels.iter().position(|c| {
            let full = c.name.to_string();
            let short = full.rsplit('.').next().unwrap_or(&full).to_string();
            short.eq_ignore_ascii_case(want)
        })
    };
    let values = |i: usize| channels[i].sample_data.values_as_f32();
    // Streamed channel by channel into the pixels: no full-size copy per channel.
    let pixels: Vec<[f32; 3]> = match (find("R"), find("G"), find("B"), find("Y")) {
        (Some(r), Some(g), Some(b), _) => {
            values(r).zip(values(g)).zip(values(b)).map(|((r, g), b)| [r, g, b]).collect()
        }
        (_, _, _, Some(y)) => values(y).map(|v| [v; 3]).collect(),
        _ if channels.len() == 1 => values(0).map(|v| [v; 3]).collect(),
        _ => {
            let names: Vec<String> = channels.iter().map(|c| c.name.to_string()).collect();
            return Err(decode_err(name, format!("no R,G,B or Y channels (found {})", names.join(", "))));
        }
    };
    if pixels.len() != width * height {
        return Err(decode_err(name, "channel data does not match the image size"));
    }
    Ok(Image { width, height, pixels })
}

fn decode_with_image_crate(name: &str, bytes: &[u8]) -> Result<Image, ProbeError> {
    let open = || -> Result<image::ImageReader<Cursor<&[u8]>>, ProbeError> {
        let mut reader =
            image::ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| decode_err(name, e))?;
        let mut limits = image::Limits::default();
        let side = u32::try_from(MAX_TEXELS).unwrap_or(u32::MAX);
        limits.max_image_width = Some(side);
        limits.max_image_height = Some(side);
        limits.max_alloc = Some(MAX_DECODE_BYTES as u64);
        reader.limits(limits);
        Ok(reader)
    };
    let reader = open()?;
    if reader.format().is_none() {
        return Err(decode_err(name, "unknown format (expected OpenEXR, Radiance .hdr, PNG or JPEG)"));
    }
    // The header's size, checked before any pixel is decoded (image's
    // Radiance decoder does not apply `max_alloc` itself).
    let (width, height) = reader.into_dimensions().map_err(|e| decode_err(name, e))?;
    check_dimensions(name, width as usize, height as usize)?;
    let decoded = open()?.decode().map_err(|e| decode_err(name, e))?;
    let (width, height) = (decoded.width() as usize, decoded.height() as usize);
    check_dimensions(name, width, height)?;
    use image::DynamicImage as D;
    let pixels: Vec<[f32; 3]> = match decoded {
        // Radiance .hdr decodes to linear RGB f32: reinterpreted in place,
        // not copied (a copy only if the buffer's capacity is not whole pixels).
        D::ImageRgb32F(buffer) => match bytemuck::allocation::try_cast_vec::<f32, [f32; 3]>(buffer.into_raw()) {
            Ok(pixels) => pixels,
            Err((_, raw)) => raw.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect(),
        },
        D::ImageRgba32F(buffer) => buffer.pixels().map(|p| [p.0[0], p.0[1], p.0[2]]).collect(),
        // 16-bit PNG: sRGB-encoded like 8-bit.
        D::ImageRgb16(_) | D::ImageRgba16(_) | D::ImageLuma16(_) | D::ImageLumaA16(_) => {
            decoded.into_rgb16().pixels().map(|p| p.0.map(|v| srgb_to_linear(v as f32 / 65535.0))).collect()
        }
        _ => {
            let lut: Vec<f32> = (0..256).map(|v| srgb_to_linear(v as f32 / 255.0)).collect();
            decoded.into_rgb8().pixels().map(|p| p.0.map(|v| lut[v as usize])).collect()
        }
    };
    if pixels.len() != width * height {
        return Err(decode_err(name, "decoded pixels do not match the image size"));
    }
    Ok(Image { width, height, pixels })
}

/// The sRGB transfer function, decoded (IEC 61966-2-1).
pub fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
}

/// The sRGB transfer function, encoded.
pub fn linear_to_srgb(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.003_130_8 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 }
}

/// Writes linear RGB pixels to `.exr` (float), `.hdr` (RGBE) or `.png`
/// (multiplied by `png_scale`, clamped, sRGB-encoded), chosen by extension.
#[cfg(not(target_arch = "wasm32"))]
pub fn write_image(
    path: &str,
    width: usize,
    height: usize,
    pixels: &[[f32; 3]],
    png_scale: f32,
) -> Result<(), ProbeError> {
    let werr = |e: &dyn fmt::Display| ProbeError::Write { file: path.into(), reason: e.to_string() };
    let ext = std::path::Path::new(path).extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    match ext.as_str() {
        "exr" => exr::prelude::write_rgb_file(path, width, height, |x, y| {
            let p = pixels[y * width + x];
            (p[0], p[1], p[2])
        })
        .map_err(|e| werr(&e)),
        "hdr" => {
            let file = std::fs::File::create(path).map_err(|e| werr(&e))?;
            let rgb: Vec<image::Rgb<f32>> = pixels.iter().map(|p| image::Rgb(*p)).collect();
            image::codecs::hdr::HdrEncoder::new(std::io::BufWriter::new(file))
                .encode(&rgb, width, height)
                .map_err(|e| werr(&e))
        }
        "png" => {
            let bytes: Vec<u8> =
                pixels.iter().flat_map(|p| p.map(|v| (linear_to_srgb(v * png_scale) * 255.0 + 0.5) as u8)).collect();
            image::save_buffer(path, &bytes, width as u32, height as u32, image::ExtendedColorType::Rgb8)
                .map_err(|e| werr(&e))
        }
        _ => Err(werr(&format!("unknown extension '.{ext}' (use .exr, .hdr or .png)"))),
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
}
