//! Bad and unusual input: every failure is a typed error naming the file;
//! bad pixels follow the stated policy; nothing panics.

use shlab_core::probe::{Layout, LayoutChoice, MAX_TEXELS, Probe, ProbeError, srgb_to_linear};

fn tmp(name: &str) -> String {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("probe_input");
    std::fs::create_dir_all(&dir).expect("tmp dir");
    dir.join(name).to_string_lossy().into_owned()
}

fn write_exr(path: &str, w: usize, h: usize, f: impl Fn(usize, usize) -> (f32, f32, f32) + Sync) {
    exr::prelude::write_rgb_file(path, w, h, f).expect("write exr");
}

fn shipped(name: &str) -> Vec<u8> {
    std::fs::read(format!("{}/assets/probes/{name}", repo!())).expect("shipped probe")
}

fn message(r: Result<Probe, ProbeError>) -> String {
    match r {
        Ok(p) => panic!("expected an error, got a {}×{} probe", p.width(), p.height()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn every_shipped_probe_decodes_as_equirect() {
    for name in ["city.exr", "forest.exr", "interior.exr", "night.exr", "studio.exr", "sunrise.exr"] {
        let p = Probe::decode(name, &shipped(name), LayoutChoice::Auto).expect(name);
        assert_eq!((p.width(), p.height(), p.layout()), (1024, 512, Layout::Equirect), "{name}");
        assert!(p.pixels.iter().all(|px| px.iter().all(|v| v.is_finite() && *v >= 0.0)));
        assert!(p.pixels.iter().any(|px| px[0] > 1.0), "{name} is HDR");
    }
}

#[test]
fn empty_file_is_named() {
    let m = message(Probe::decode("empty.exr", &[], LayoutChoice::Auto));
    assert!(m.contains("empty.exr") && m.contains("empty"), "{m}");
}

#[test]
fn truncated_files_give_clear_errors() {
    let exr = shipped("night.exr");
    for cut in [3, 20, 300, exr.len() / 2, exr.len() - 10] {
        let m = message(Probe::decode("night-cut.exr", &exr[..cut], LayoutChoice::Auto));
        assert!(m.starts_with("night-cut.exr:"), "{m}");
    }
    // A PNG cut inside its pixel data.
    let path = tmp("ramp.png");
    let img = image::RgbImage::from_fn(64, 32, |x, y| image::Rgb([(x * 4) as u8, (y * 8) as u8, 7]));
    img.save(&path).expect("png");
    let png = std::fs::read(&path).expect("read");
    let m = message(Probe::decode("ramp-cut.png", &png[..png.len() / 2], LayoutChoice::Auto));
    assert!(m.starts_with("ramp-cut.png:"), "{m}");
    let m = message(Probe::decode("noise.hdr", b"this is not an image at all", LayoutChoice::Auto));
    assert!(m.contains("noise.hdr") && m.contains("unknown format"), "{m}");
}

#[test]
fn absurd_sizes_are_refused_from_the_header() {
    // A Radiance header claiming 16384×8192 and no pixels: refused before
    // allocating 1.6 GB.
    let hdr = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\n".to_vec();
    let m = message(Probe::decode("huge.hdr", &hdr, LayoutChoice::Auto));
    assert!(m.contains("huge.hdr") && m.contains("16384×8192") && m.contains(&MAX_TEXELS.to_string()), "{m}");
    // The same claim in a PNG header (IHDR only).
    let mut png = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13, b'I', b'H', b'D', b'R'];
    png.extend_from_slice(&16384u32.to_be_bytes());
    png.extend_from_slice(&8192u32.to_be_bytes());
    png.extend_from_slice(&[8, 2, 0, 0, 0]);
    let crc = crc32(&png[12..]);
    png.extend_from_slice(&crc.to_be_bytes());
    // The start of an IDAT chunk, as a real file would have, but no more.
    let mut idat = b"IDAT".to_vec();
    idat.extend_from_slice(&[0x78, 0x9c, 0, 0]);
    png.extend_from_slice(&4u32.to_be_bytes());
    png.extend_from_slice(&idat);
    png.extend_from_slice(&crc32(&idat).to_be_bytes());
    let m = message(Probe::decode("huge.png", &png, LayoutChoice::Auto));
    assert!(m.contains("huge.png") && m.contains("16384×8192"), "{m}");
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

#[test]
fn zero_sizes_and_wrong_aspects_are_named() {
    let m = message(Probe::from_pixels("zero", Layout::Equirect, 0, 0, vec![]));
    assert!(m.contains("zero") && m.contains("no pixels"), "{m}");
    let m = message(Probe::from_pixels("square.exr", Layout::Equirect, 4, 4, vec![[1.0; 3]; 16]));
    assert!(m.contains("square.exr") && m.contains("equirect") && m.contains("2:1"), "{m}");
    let m = message(Probe::from_pixels("odd.exr", Layout::VCross, 4, 4, vec![[1.0; 3]; 16]));
    assert!(m.contains("vcross"), "{m}");
    // Auto cannot guess 5:3.
    let path = tmp("five-three.exr");
    write_exr(&path, 5, 3, |_, _| (1.0, 1.0, 1.0));
    let m = message(Probe::load(&path, LayoutChoice::Auto));
    assert!(m.contains("five-three.exr") && m.contains("--layout"), "{m}");
}

#[test]
fn bad_pixels_are_replaced_and_counted() {
    let path = tmp("bad-pixels.exr");
    write_exr(&path, 8, 4, |x, y| match (x, y) {
        (0, 0) => (f32::NAN, 1.0, 1.0),
        (1, 0) => (f32::INFINITY, 1.0, 1.0),
        (2, 0) => (1.0, f32::NEG_INFINITY, 1.0),
        (3, 0) => (-2.0, 1.0, 1.0),
        _ => (1.0, 1.0, 1.0),
    });
    let p = Probe::load(&path, LayoutChoice::Auto).expect("bad pixels are not fatal");
    assert_eq!(p.report.non_finite, 3);
    assert_eq!(p.report.negative, 1);
    assert_eq!(p.texel(0, 0), [0.0; 3]);
    assert_eq!(p.texel(0, 1), [0.0; 3]);
    assert_eq!(p.texel(0, 3), [0.0, 1.0, 1.0]);
    let warnings = p.report.warnings("bad-pixels.exr");
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings.iter().all(|w| w.starts_with("bad-pixels.exr:")));
    // The SH of the repaired probe is finite.
    let c = shlab_core::project::project(&p, 4);
    assert!(c.iter().all(|v| v.iter().all(|x| x.is_finite())));
}

#[test]
fn tiny_probes_have_stated_behaviour() {
    // 2×1 equirect: two hemisphere-sized texels, Σ dω = 4π; 1×1 angular:
    // one texel covering the whole disc. Both project to L00 = sqrt(4π)·L.
    for (w, h) in [(2, 1), (1, 1)] {
        let path = tmp(&format!("tiny-{w}x{h}.exr"));
        write_exr(&path, w, h, |_, _| (2.0, 2.0, 2.0));
        let p = Probe::load(&path, LayoutChoice::Auto).expect("tiny probes load");
        let c = shlab_core::project::project(&p, 2);
        let want = 2.0 * (4.0 * std::f64::consts::PI).sqrt();
        assert!((c[0][0] - want).abs() < 1e-12, "{w}×{h}: L00 = {}", c[0][0]);
    }
}

#[test]
fn ldr_images_are_srgb_decoded() {
    let path = tmp("grey.png");
    image::RgbImage::from_pixel(8, 4, image::Rgb([128, 255, 0])).save(&path).expect("png");
    let p = Probe::load(&path, LayoutChoice::Auto).expect("png");
    let want = srgb_to_linear(128.0 / 255.0);
    assert!((p.texel(1, 1)[0] - want).abs() < 1e-6 && (want - 0.2158605).abs() < 1e-6);
    assert_eq!(p.texel(1, 1)[1], 1.0);
    let path = tmp("grey.jpg");
    image::RgbImage::from_pixel(16, 8, image::Rgb([128, 128, 128])).save(&path).expect("jpeg");
    let p = Probe::load(&path, LayoutChoice::Auto).expect("jpeg");
    assert!((p.texel(3, 3)[0] - want).abs() < 0.01, "jpeg grey {}", p.texel(3, 3)[0]);
}

#[test]
fn radiance_hdr_and_single_channel_exr_load() {
    let path = tmp("sky.hdr");
    let pixels: Vec<image::Rgb<f32>> = (0..32).map(|i| image::Rgb([i as f32 * 10.0, 0.5, 0.25])).collect();
    let f = std::fs::File::create(&path).expect("create");
    image::codecs::hdr::HdrEncoder::new(f).encode(&pixels, 8, 4).expect("encode");
    let p = Probe::load(&path, LayoutChoice::Auto).expect("hdr");
    assert!((p.texel(3, 7)[0] - 310.0).abs() < 2.0, "RGBE keeps HDR values: {}", p.texel(3, 7)[0]);

    use exr::prelude::*;
    let path = tmp("luma.exr");
    let channel = AnyChannel::new("Y", FlatSamples::F16((0..32).map(|i| f16::from_f32(i as f32)).collect()));
    let layer = Layer::new(
        Vec2(8, 4),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(SmallVec::from_vec(vec![channel])),
    );
    Image::from_layer(layer).write().to_file(&path).expect("write luma");
    let p = Probe::load(&path, LayoutChoice::Auto).expect("luma exr");
    assert_eq!(p.texel(1, 2), [10.0; 3]);
}

#[test]
fn six_face_files_assemble_into_a_cross() {
    // Face k has value k+1: its texels must land on that face's directions.
    let base = tmp("cube_{face}.exr");
    for (k, name) in shlab_core::probe::FACE_NAMES.iter().enumerate() {
        let v = (k + 1) as f32;
        write_exr(&base.replace("{face}", name), 4, 4, move |_, _| (v, v, v));
    }
    let p = Probe::load(&base, LayoutChoice::Auto).expect("six faces");
    assert_eq!((p.layout(), p.width(), p.height()), (Layout::HCross, 16, 12));
    // World axes: +X, −X, +Y, −Y, +Z, −Z → faces 1..6.
    let axes =
        [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
    for (k, a) in axes.iter().enumerate() {
        let v = p.sample(shlab_core::probe::world_to_probe(*a));
        assert_eq!(v[0], (k + 1) as f32, "face {}", shlab_core::probe::FACE_NAMES[k]);
    }
    // A missing face names its file.
    std::fs::remove_file(base.replace("{face}", "nz")).expect("rm");
    let m = message(Probe::load(&base, LayoutChoice::Auto));
    assert!(m.contains("cube_nz.exr"), "{m}");
}

/// What the budget refusals say (checked from the header, before any pixel).
/// (fuzz-exr-5479-*, found by tests/app/input/fuzz.rs, made the exr crate ask for 256
/// GiB; it is now refused by the scan of its DWA blocks, tests/app/input/alloc_cap.rs.)
const BUDGET_MESSAGES: [(&str, &str); 4] = [
    ("exr-over-budget-channels.exr", "over the budget of 512 MiB"),
    ("exr-tiny-tiles-huge-window.exr", "33554432 chunks"),
    ("hdr-huge-header.hdr", "over the limit of 33554432"),
    ("png-huge-ihdr.png", "over the limit of 33554432"),
];

/// Every hostile probe file in tests/data/bad/ (tests/data/bad/gen_bad.py
/// wrote the hand-made ones; the fuzzer's finds go beside them) is refused
/// with a message that names it, and the budget files say which limit.
#[test]
fn every_bad_probe_file_is_refused_naming_it() {
    let dir = std::path::Path::new(repo!()).join("tests/data/bad");
    let mut seen = 0;
    let mut names: Vec<_> = std::fs::read_dir(&dir).expect("tests/data/bad").flatten().map(|e| e.path()).collect();
    names.sort();
    for path in names {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !["exr", "hdr", "png", "jpg"].contains(&ext) {
            continue;
        }
        let name = path.file_name().and_then(|n| n.to_str()).expect("utf-8 name").to_string();
        let bytes = std::fs::read(&path).expect("read");
        if name == "png-inflate-bomb.png" {
            // 64 MiB of deflated zeros after a 4×2 image: the decoder
            // inflates what the image needs and stops.
            let p = Probe::decode(&name, &bytes, LayoutChoice::Auto).expect("the image part is valid");
            assert_eq!((p.width(), p.height()), (4, 2));
            continue;
        }
        let m = message(Probe::decode(&name, &bytes, LayoutChoice::Auto));
        for (file, says) in BUDGET_MESSAGES {
            if name == file {
                assert!(m.contains(says), "{m}");
            }
        }
        println!("{m}");
        assert!(m.starts_with(&format!("{name}: ")), "{m}");
        seen += 1;
    }
    assert!(seen >= 15, "only {seen} bad probe files");
}
