//! Mutation fuzzing of every input path, shared by `tests/app/input/fuzz.rs` (a
//! bounded, seeded run in CI), `tests/app/input/alloc_cap.rs` and `examples/fuzz.rs`
//! (millions of cases).
//!
//! A *seed* is a valid file of one kind, generated here with the crates'
//! own writers: OpenEXR in every compression the exr crate writes, half and
//! float, RGB, RGBA and Y, scan lines and tiles (one with mip levels);
//! Radiance `.hdr` run-length encoded and flat; PNG 8 and 16 bit; JPEG; two
//! lesson files; a deep link. A *case* is a seed with 1 to 4 mutations
//! (bit flips, random bytes, truncation, insertion, deletion, a block
//! copied elsewhere, a 32- or 64-bit field set to a huge value, a decimal
//! number in a text header made huge), drawn from a generator seeded by the
//! case number alone, so `case(n)` is the same everywhere and a crash is
//! reproduced by its number.
//!
//! A case passes when its decoder, called as the app calls it, returns
//! without panicking and any error names the file.

#![allow(dead_code)]

use std::panic::{AssertUnwindSafe, catch_unwind};

/// The decoders: each seed belongs to one, and the long run counts cases per decoder.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Decoder {
    Exr,
    Hdr,
    Png,
    Jpeg,
    Lesson,
    Link,
}

pub const DECODERS: [Decoder; 6] =
    [Decoder::Exr, Decoder::Hdr, Decoder::Png, Decoder::Jpeg, Decoder::Lesson, Decoder::Link];

impl Decoder {
    pub fn name(self) -> &'static str {
        match self {
            Decoder::Exr => "exr",
            Decoder::Hdr => "hdr",
            Decoder::Png => "png",
            Decoder::Jpeg => "jpeg",
            Decoder::Lesson => "lesson",
            Decoder::Link => "link",
        }
    }

    pub fn from_name(name: &str) -> Option<Decoder> {
        DECODERS.into_iter().find(|d| d.name() == name)
    }

    /// Probe decoders take bytes; lessons and links are text.
    fn is_text(self) -> bool {
        matches!(self, Decoder::Lesson | Decoder::Link)
    }
}

/// One valid input: its file name (what errors must name), decoder and bytes.
#[derive(Clone, Debug)]
pub struct Seed {
    pub name: String,
    pub decoder: Decoder,
    pub bytes: Vec<u8>,
}

/// Probe size of the image seeds: small, so a case takes milliseconds,
/// 2:1 so that it decodes as an equirect map.
const SEED_WIDTH: usize = 32;
const SEED_HEIGHT: usize = 16;

/// Radiance of the seed images: smooth, HDR (peaks above 1), never negative.
fn radiance(x: usize, y: usize) -> [f32; 3] {
    let u = x as f32 / SEED_WIDTH as f32;
    let v = y as f32 / SEED_HEIGHT as f32;
    [0.2 + 3.0 * u * v, 0.5 + (6.0 * u).sin().abs(), 1.0 - 0.5 * v]
}

/// Every seed, in a fixed order.
pub fn seeds() -> Vec<Seed> {
    let mut seeds = exr_seeds();
    seeds.extend(hdr_seeds());
    seeds.extend(ldr_seeds());
    for (name, text) in [
        ("14-nine-parameters.md", include_str!("../../../lessons/14-nine-parameters.md")),
        ("01-real-time-lighting.md", include_str!("../../../lessons/01-real-time-lighting.md")),
    ] {
        seeds.push(Seed { name: name.into(), decoder: Decoder::Lesson, bytes: text.as_bytes().to_vec() });
    }
    seeds.push(Seed {
        name: "deep-link".into(),
        decoder: Decoder::Link,
        bytes: b"#order=4&window=lanczos&effects=sh,background,specular&mesh=teapot&camera=30,-10.5,3.2&lesson=nine-parameters&probe=forest.exr".to_vec(),
    });
    seeds
}

fn exr_seeds() -> Vec<Seed> {
    use exr::prelude::*;
    let compressions = [
        ("none", Compression::Uncompressed),
        ("rle", Compression::RLE),
        ("zips", Compression::ZIP1),
        ("zip", Compression::ZIP16),
        ("piz", Compression::PIZ),
        ("pxr24", Compression::PXR24),
        ("b44", Compression::B44),
        ("b44a", Compression::B44A),
        ("dwaa", Compression::DWAA(None)),
        ("dwab", Compression::DWAB(None)),
    ];
    let mut seeds = Vec::new();
    for (cname, compression) in compressions {
        for half in [true, false] {
            for channels in ["rgb", "rgba", "y"] {
                for tiled in [false, true] {
                    let name = format!(
                        "seed-{cname}-{}-{channels}-{}.exr",
                        if half { "half" } else { "float" },
                        if tiled { "tiles" } else { "lines" }
                    );
                    let blocks = if tiled { Blocks::Tiles(Vec2(16, 8)) } else { Blocks::ScanLines };
                    let encoding = Encoding { compression, blocks, line_order: LineOrder::Increasing };
                    let bytes = write_exr(encoding, half, channels, false);
                    seeds.push(Seed { name, decoder: Decoder::Exr, bytes });
                }
            }
        }
    }
    // Tiles with mip levels: the decoder reads only the largest level.
    let encoding = Encoding {
        compression: Compression::ZIP16,
        blocks: Blocks::Tiles(Vec2(8, 8)),
        line_order: LineOrder::Increasing,
    };
    seeds.push(Seed {
        name: "seed-zip-half-rgb-mip.exr".into(),
        decoder: Decoder::Exr,
        bytes: write_exr(encoding, true, "rgb", true),
    });
    seeds
}

/// One EXR layer written to memory with the exr crate's writer.
fn write_exr(encoding: exr::prelude::Encoding, half: bool, channels: &str, mip: bool) -> Vec<u8> {
    use exr::prelude::*;
    let (w, h) = (SEED_WIDTH, SEED_HEIGHT);
    let plane = |ch: usize, w: usize, h: usize| -> FlatSamples {
        let values = (0..w * h).map(|i| {
            let (x, y) = ((i % w) * SEED_WIDTH / w, (i / w) * SEED_HEIGHT / h);
            if ch == 3 {
                1.0
            } else if ch == 4 {
                radiance(x, y).iter().sum::<f32>() / 3.0
            } else {
                radiance(x, y)[ch]
            }
        });
        if half { FlatSamples::F16(values.map(f16::from_f32).collect()) } else { FlatSamples::F32(values.collect()) }
    };
    let names: &[(&str, usize)] = match channels {
        "rgb" => &[("R", 0), ("G", 1), ("B", 2)],
        "rgba" => &[("R", 0), ("G", 1), ("B", 2), ("A", 3)],
        _ => &[("Y", 4)],
    };
    let list: Vec<AnyChannel<Levels<FlatSamples>>> = names
        .iter()
        .map(|&(name, ch)| {
            let levels = if mip {
                let mut data = Vec::new();
                let (mut lw, mut lh) = (w, h);
                loop {
                    data.push(plane(ch, lw, lh));
                    if lw == 1 && lh == 1 {
                        break;
                    }
                    (lw, lh) = ((lw / 2).max(1), (lh / 2).max(1));
                }
                Levels::Mip { rounding_mode: exr::math::RoundingMode::Down, level_data: data }
            } else {
                Levels::Singular(plane(ch, w, h))
            };
            AnyChannel::new(name, levels)
        })
        .collect();
    let layer =
        Layer::new(Vec2(w, h), LayerAttributes::named("probe"), encoding, AnyChannels::sort(SmallVec::from_vec(list)));
    let mut bytes = std::io::Cursor::new(Vec::new());
    Image::from_layer(layer)
        .write()
        .non_parallel()
        .to_buffered(&mut bytes)
        .expect("the exr crate writes what it reads");
    bytes.into_inner()
}

fn hdr_seeds() -> Vec<Seed> {
    let pixels: Vec<image::Rgb<f32>> =
        (0..SEED_WIDTH * SEED_HEIGHT).map(|i| image::Rgb(radiance(i % SEED_WIDTH, i / SEED_WIDTH))).collect();
    // image's encoder run-length encodes scan lines 8 to 32767 wide.
    let mut rle = Vec::new();
    image::codecs::hdr::HdrEncoder::new(&mut rle).encode(&pixels, SEED_WIDTH, SEED_HEIGHT).expect("hdr");
    // Flat (uncompressed) RGBE, written by hand: the header, then 4 bytes a pixel.
    let mut flat = format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {SEED_HEIGHT} +X {SEED_WIDTH}\n").into_bytes();
    for p in &pixels {
        flat.extend_from_slice(&rgbe(p.0));
    }
    vec![
        Seed { name: "seed-rle.hdr".into(), decoder: Decoder::Hdr, bytes: rle },
        Seed { name: "seed-flat.hdr".into(), decoder: Decoder::Hdr, bytes: flat },
    ]
}

/// Radiance's shared-exponent encoding of one pixel (Ward's RGBE).
fn rgbe(c: [f32; 3]) -> [u8; 4] {
    let max = c[0].max(c[1]).max(c[2]);
    if max < 1e-32 {
        return [0; 4];
    }
    let e = max.log2().floor() as i32 + 1;
    let scale = 256.0 / 2f32.powi(e);
    [(c[0] * scale) as u8, (c[1] * scale) as u8, (c[2] * scale) as u8, (e + 128) as u8]
}

fn ldr_seeds() -> Vec<Seed> {
    use image::ImageEncoder;
    let (w, h) = (SEED_WIDTH as u32, SEED_HEIGHT as u32);
    let srgb =
        |x: u32, y: u32, ch: usize| shlab_core::probe::linear_to_srgb(radiance(x as usize, y as usize)[ch] / 4.0);
    let rgb8: Vec<u8> =
        (0..h).flat_map(|y| (0..w).flat_map(move |x| (0..3).map(move |c| (srgb(x, y, c) * 255.0) as u8))).collect();
    let rgb16: Vec<u8> = (0..h)
        .flat_map(|y| {
            (0..w).flat_map(move |x| (0..3).flat_map(move |c| ((srgb(x, y, c) * 65535.0) as u16).to_be_bytes()))
        })
        .collect();
    let mut png8 = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png8)
        .write_image(&rgb8, w, h, image::ExtendedColorType::Rgb8)
        .expect("png");
    // PngEncoder takes 16-bit samples in native order.
    let rgb16_native: Vec<u8> =
        rgb16.chunks_exact(2).flat_map(|b| u16::from_be_bytes([b[0], b[1]]).to_ne_bytes()).collect();
    let mut png16 = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png16)
        .write_image(&rgb16_native, w, h, image::ExtendedColorType::Rgb16)
        .expect("png16");
    let mut jpeg = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut jpeg, 90)
        .write_image(&rgb8, w, h, image::ExtendedColorType::Rgb8)
        .expect("jpeg");
    vec![
        Seed { name: "seed-8bit.png".into(), decoder: Decoder::Png, bytes: png8 },
        Seed { name: "seed-16bit.png".into(), decoder: Decoder::Png, bytes: png16 },
        Seed { name: "seed.jpg".into(), decoder: Decoder::Jpeg, bytes: jpeg },
    ]
}

/// SplitMix64: a tiny, well-mixed generator, seeded per case.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed ^ 0x5348_4c61_6221_2026)
    }

    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Values that length, size and offset fields are set to.
const HUGE_32: [u32; 8] =
    [0xffff_ffff, 0x7fff_ffff, 0x8000_0000, 0x4000_0000, 0x1000_0000, 0x00ff_ffff, 0x0001_0000, 0];
const HUGE_64: [u64; 5] = [u64::MAX, i64::MAX as u64, 1 << 40, 1 << 32, 0x8000_0000_0000_0000];
const HUGE_DECIMAL: [&str; 6] = ["4294967295", "99999999999999999999", "16384", "0", "-1", "2147483648"];

/// An offset, half the time inside the first 512 bytes (where headers and
/// their length fields are).
fn position(rng: &mut Rng, len: usize) -> usize {
    if rng.next() & 1 == 0 { rng.below(len.min(512)) } else { rng.below(len) }
}

/// Applies one to four mutations.
pub fn mutate(rng: &mut Rng, seed: &[u8], text: bool) -> Vec<u8> {
    let mut b = seed.to_vec();
    let count = 1 + rng.below(4);
    for _ in 0..count {
        if b.is_empty() {
            b.push(rng.next() as u8);
            continue;
        }
        let len = b.len();
        match rng.below(if text { 9 } else { 8 }) {
            0 => {
                let i = position(rng, len);
                b[i] ^= 1 << rng.below(8);
            }
            1 => {
                let i = position(rng, len);
                b[i] = [0u8, 0xff, 0x7f, 0x80, rng.next() as u8][rng.below(5)];
            }
            2 => b.truncate(rng.below(len)),
            3 => {
                let i = position(rng, len + 1);
                let n = 1 + rng.below(16);
                let insert: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
                b.splice(i..i, insert);
            }
            4 => {
                let i = position(rng, len);
                let n = (1 + rng.below(64)).min(len - i);
                b.drain(i..i + n);
            }
            5 => {
                // A block copied over another place (repeats chunks, headers).
                let from = rng.below(len);
                let n = (1 + rng.below(256)).min(len - from);
                let to = position(rng, len);
                let block = b[from..from + n].to_vec();
                let end = (to + n).min(len);
                b[to..end].copy_from_slice(&block[..end - to]);
            }
            6 => {
                let v = HUGE_32[rng.below(HUGE_32.len())];
                let bytes = if rng.next() & 1 == 0 { v.to_le_bytes() } else { v.to_be_bytes() };
                let i = position(rng, len.saturating_sub(3).max(1));
                for (k, x) in bytes.iter().enumerate() {
                    if i + k < b.len() {
                        b[i + k] = *x;
                    }
                }
            }
            7 => {
                let v = HUGE_64[rng.below(HUGE_64.len())].to_le_bytes();
                let i = position(rng, len.saturating_sub(7).max(1));
                for (k, x) in v.iter().enumerate() {
                    if i + k < b.len() {
                        b[i + k] = *x;
                    }
                }
            }
            _ => replace_number(rng, &mut b),
        }
    }
    // Text headers (Radiance) carry sizes as decimals too.
    if !text && rng.below(8) == 0 {
        replace_number(rng, &mut b);
    }
    b
}

/// Replaces one run of ASCII digits by a huge or degenerate number.
fn replace_number(rng: &mut Rng, b: &mut Vec<u8>) {
    let head = &b[..b.len().min(4096)];
    let runs: Vec<(usize, usize)> = {
        let mut runs = Vec::new();
        let mut i = 0;
        while i < head.len() {
            if head[i].is_ascii_digit() {
                let start = i;
                while i < head.len() && head[i].is_ascii_digit() {
                    i += 1;
                }
                runs.push((start, i));
            } else {
                i += 1;
            }
        }
        runs
    };
    if runs.is_empty() {
        return;
    }
    let (start, end) = runs[rng.below(runs.len())];
    let value = HUGE_DECIMAL[rng.below(HUGE_DECIMAL.len())];
    b.splice(start..end, value.bytes());
}

/// The `n`th case: its seed (by index into `seeds`) and mutated bytes.
/// With `None`, cases take the decoders in turn (so each gets the same
/// share however many seeds it has), then cycle through its seeds.
pub fn case(seeds: &[Seed], decoder: Option<Decoder>, n: u64) -> (usize, Vec<u8>) {
    let (decoder, k) = match decoder {
        Some(d) => (d, n),
        None => (DECODERS[(n % DECODERS.len() as u64) as usize], n / DECODERS.len() as u64),
    };
    let pool: Vec<usize> = (0..seeds.len()).filter(|&i| seeds[i].decoder == decoder).collect();
    let index = pool[(k % pool.len() as u64) as usize];
    let mut rng = Rng::new(k.wrapping_mul(0x2545_f491_4f6c_dd1d) ^ index as u64);
    let seed = &seeds[index];
    let mut bytes = mutate(&mut rng, &seed.bytes, seed.decoder.is_text());
    // Half the PNG cases get their chunk checksums repaired, so the
    // mutation reaches the decoder instead of stopping at a CRC mismatch.
    if decoder == Decoder::Png && rng.next() & 1 == 0 {
        repair_png_crcs(&mut bytes);
    }
    (index, bytes)
}

/// Recomputes the CRC of every PNG chunk whose length field fits the file.
fn repair_png_crcs(b: &mut [u8]) {
    let mut pos = 8;
    while pos + 12 <= b.len() {
        let len = u32::from_be_bytes([b[pos], b[pos + 1], b[pos + 2], b[pos + 3]]) as usize;
        let Some(end) = (pos + 8).checked_add(len).filter(|&e| e + 4 <= b.len()) else { return };
        let crc = crc32(&b[pos + 4..end]);
        b[end..end + 4].copy_from_slice(&crc.to_be_bytes());
        pos = end + 4;
    }
}

/// CRC-32 (ISO 3309, as PNG uses it), bit by bit: seeds are small.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &byte in bytes {
        crc ^= byte as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// What one case did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Decoded (and, for a probe, projected as the app does).
    Accepted,
    /// Refused with a message naming the file.
    Refused,
}

/// Runs one input through the entry the app uses; `Err` says what broke
/// the rules (a panic, or an error that does not name the file).
pub fn run(name: &str, decoder: Decoder, bytes: &[u8]) -> Result<Outcome, String> {
    let result = catch_unwind(AssertUnwindSafe(|| decode(name, decoder, bytes)));
    match result {
        Ok(r) => r,
        Err(panic) => {
            let message = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(format!("{name}: panicked: {message}"))
        }
    }
}

fn decode(name: &str, decoder: Decoder, bytes: &[u8]) -> Result<Outcome, String> {
    match decoder {
        Decoder::Exr | Decoder::Hdr | Decoder::Png | Decoder::Jpeg => {
            match shlab_core::model::state::decode(name, bytes).map_err(|e| e.to_string()) {
                // What the app's load job does next: project at the maximum order.
                Ok(probe) => {
                    let state = shlab_core::model::ProbeState::new(probe);
                    if state.radiance.iter().any(|c| c.iter().any(|v| !v.is_finite())) {
                        return Err(format!("{name}: accepted, but its coefficients are not finite"));
                    }
                    Ok(Outcome::Accepted)
                }
                Err(message) if message.starts_with(&format!("{name}:")) => Ok(Outcome::Refused),
                Err(message) => Err(format!("{name}: the error does not start with the file name: {message}")),
            }
        }
        Decoder::Lesson => {
            // The app reads lesson files as UTF-8 (std::fs::read_to_string):
            // invalid UTF-8 is an I/O error naming the file before parsing.
            let Ok(text) = std::str::from_utf8(bytes) else { return Ok(Outcome::Refused) };
            match shlab_core::lesson::parse(name, text, &shlab::ui::figures::vocabulary()) {
                Ok(lesson) => {
                    let mut scene = shlab_core::scene::Scene::default();
                    lesson.apply(&mut scene);
                    Ok(Outcome::Accepted)
                }
                Err(e) if e.to_string().starts_with(&format!("{name}:")) => Ok(Outcome::Refused),
                Err(e) => Err(format!("{name}: the error does not start with the file name: {e}")),
            }
        }
        Decoder::Link => {
            // A link is read leniently: bad keys are skipped, never fatal.
            let text = String::from_utf8_lossy(bytes);
            let start = shlab::ui::AppStart::from_hash(&text);
            if start.order.is_some_and(|o| o > shlab_core::scene::MAX_ORDER) {
                return Err(format!("{name}: order {:?} over the maximum", start.order));
            }
            Ok(Outcome::Accepted)
        }
    }
}

/// Every file in `tests/data/bad/`, with the decoder its extension names.
pub fn bad_files() -> Vec<Seed> {
    let dir = std::path::Path::new(repo!()).join("tests/data/bad");
    let mut files: Vec<Seed> = std::fs::read_dir(&dir)
        .map(|entries| {
            entries
                .flatten()
                .filter_map(|e| {
                    let path = e.path();
                    let name = path.file_name()?.to_str()?.to_string();
                    let decoder = match path.extension()?.to_str()? {
                        "exr" => Decoder::Exr,
                        "hdr" => Decoder::Hdr,
                        "png" => Decoder::Png,
                        "jpg" | "jpeg" => Decoder::Jpeg,
                        "md" => Decoder::Lesson,
                        "link" => Decoder::Link,
                        _ => return None,
                    };
                    Some(Seed { name, decoder, bytes: std::fs::read(&path).ok()? })
                })
                .collect()
        })
        .unwrap_or_default();
    files.sort_by(|a, b| a.name.cmp(&b.name));
    files
}
