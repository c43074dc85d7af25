//! On a real (software) GPU: lavapipe in CI (`mesa-vulkan-drivers`).
//! The GPU's SH irradiance against `sh` on the CPU, reference images of
//! every effect, and which way the probe faces.
//!
//! Reference images live in tests/reference/. A missing or different image
//! fails and writes `<name>-actual.png` and `<name>-difference.png` to
//! target/tmp/gpu/. After checking the actual image by eye, run with
//! `SHLAB_BLESS=1` to accept it.

use crate::picture;
use picture::{brightest, project};

use shlab_core::model::{self, ProbeState};
use shlab_core::probe::{Geometry, Layout, LayoutChoice, Probe, world_to_probe};
use shlab_core::scene::{Effects, MeshKind, Scene};
use shlab_core::sh::{self, ShBasis, Window};
use shlab_render::upload::prepare;
use shlab_render::{Bindings, Renderer, headless_device};

/// GPU f32 recurrence vs CPU f64, relative to the largest |E| of the map:
/// ~16 f32 steps of rounding.
const GPU_VS_CPU_RELATIVE: f64 = 1e-4;
/// Per channel, in 8-bit steps: drivers may round or rasterise a little
/// differently from lavapipe.
const PIXEL_TOLERANCE: u8 = 6;
/// Share of pixels allowed past PIXEL_TOLERANCE: silhouette edges.
const PIXEL_OUTLIER_SHARE: f64 = 0.01;
const SIZE: u32 = 96;

fn renderer() -> Renderer {
    let (device, queue, info) = headless_device().unwrap_or_else(|e| panic!("{e}"));
    let adapter = format!("{} ({:?})", info.name, info.backend);
    eprintln!("adapter: {adapter}");
    // The test command's summary says which adapter the GPU tests ran on.
    let _ = std::fs::write(std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("gpu-adapter.txt"), &adapter);
    Renderer::new(device, queue)
}

fn shipped(name: &str) -> Probe {
    let bytes = std::fs::read(format!("{}/assets/probes/{name}", repo!())).expect("probe");
    Probe::decode(name, &bytes, LayoutChoice::Auto).expect("decodes")
}

#[test]
fn gpu_sh_irradiance_matches_the_cpu_for_orders_0_to_8() {
    let mut r = renderer();
    let probe = shipped("forest.exr");
    let radiance = shlab_core::project::project(&probe, 16);
    r.set_radiance(&radiance);
    let (w, h) = (32u32, 16u32);
    for order in 0..=8 {
        for window in [Window::None, Window::Hann(order as f64 + 1.0)] {
            let gpu = r.sh_irradiance_map(order, window, w, h).expect("GPU irradiance map");
            let e = sh::irradiance_coefficients(&radiance, order, &window);
            let basis = ShBasis::<f64>::new(order);
            let mut scratch = vec![0.0; basis.len()];
            let cpu: Vec<[f64; 3]> = (0..h as usize)
                .flat_map(|i| (0..w as usize).map(move |j| (i, j)))
                .map(|(i, j)| {
                    let theta = std::f64::consts::PI * (i as f64 + 0.5) / h as f64;
                    let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / w as f64;
                    sh::evaluate_with(&basis, &e, sh::direction(theta, phi), &mut scratch)
                })
                .collect();
            let scale = cpu.iter().flat_map(|v| v.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
            for (k, (g, c)) in gpu.iter().zip(&cpu).enumerate() {
                for ch in 0..3 {
                    let err = (g[ch] as f64 - c[ch]).abs() / scale;
                    assert!(
                        err < GPU_VS_CPU_RELATIVE,
                        "order {order} {window:?} texel {k} ch {ch}: GPU {} CPU {} ({err:e})",
                        g[ch],
                        c[ch]
                    );
                }
            }
        }
    }
}

fn scene(mesh: MeshKind, effects: &str, order: usize) -> Scene {
    Scene { mesh, effects: Effects::parse(effects).expect("effects"), order, ..Default::default() }
}

/// Renders through the same path as `shlab render` and the app.
fn render(r: &mut Renderer, state: &mut ProbeState, mut scene: Scene) -> Vec<u8> {
    if Bindings::of(scene.effects).reads_probe() {
        scene.exposure = model::auto_exposure(&state.radiance);
    }
    prepare(r, &scene, state, &|_| {});
    r.render_to_rgba8(&scene, SIZE, SIZE).expect("render")
}

fn compare_with_reference(name: &str, rgba: &[u8]) -> Result<(), String> {
    let dir = std::path::Path::new(repo!()).join("tests/reference");
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("gpu");
    std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
    let path = dir.join(format!("{name}.png"));
    let actual = image::RgbaImage::from_raw(SIZE, SIZE, rgba.to_vec()).ok_or("bad buffer")?;
    let bless = std::env::var_os("SHLAB_BLESS").is_some();
    let expected = match image::open(&path) {
        Ok(img) => img.to_rgba8(),
        Err(_) if bless => {
            actual.save(&path).map_err(|e| e.to_string())?;
            return Ok(());
        }
        Err(e) => {
            let a = out.join(format!("{name}-actual.png"));
            actual.save(&a).map_err(|e| e.to_string())?;
            return Err(format!("missing reference {} ({e}); actual written to {}", path.display(), a.display()));
        }
    };
    let mut outliers = 0usize;
    let mut diff = image::RgbaImage::new(SIZE, SIZE);
    for (x, y, p) in actual.enumerate_pixels() {
        let q = expected.get_pixel(x, y);
        let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        if d > PIXEL_TOLERANCE {
            outliers += 1;
        }
        diff.put_pixel(x, y, image::Rgba([d.saturating_mul(8), d.saturating_mul(8), d.saturating_mul(8), 255]));
    }
    let share = outliers as f64 / (SIZE * SIZE) as f64;
    if share > PIXEL_OUTLIER_SHARE {
        if bless {
            actual.save(&path).map_err(|e| e.to_string())?;
            return Ok(());
        }
        let a = out.join(format!("{name}-actual.png"));
        let d = out.join(format!("{name}-difference.png"));
        actual.save(&a).map_err(|e| e.to_string())?;
        diff.save(&d).map_err(|e| e.to_string())?;
        return Err(format!(
            "{name}: {:.2}% of pixels differ by more than {PIXEL_TOLERANCE}; see {} and {}",
            share * 100.0,
            a.display(),
            d.display()
        ));
    }
    Ok(())
}

#[test]
fn reference_images_of_every_effect() {
    let mut r = renderer();
    let mut state = ProbeState::new(shipped("sunrise.exr"));
    let cases = [
        ("phong-sphere", scene(MeshKind::Sphere, "ambient,diffuse,specular", 2)),
        ("blinn-sphere", scene(MeshKind::Sphere, "ambient,diffuse,specular,blinn", 2)),
        ("sh-order0", scene(MeshKind::Sphere, "sh", 0)),
        ("sh-order1", scene(MeshKind::Sphere, "sh", 1)),
        ("sh-order2", scene(MeshKind::Sphere, "sh", 2)),
        ("exact", scene(MeshKind::Sphere, "exact", 2)),
        ("error-order2", Scene { error_range: 1.0, ..scene(MeshKind::Sphere, "error", 2) }),
        ("reflection", scene(MeshKind::Sphere, "reflection,background", 2)),
        ("bump-plane", scene(MeshKind::Plane, "ambient,diffuse,specular,bump", 2)),
        ("teapot-everything", scene(MeshKind::Teapot, "ambient,diffuse,specular,sh,reflection,bump,background", 2)),
    ];
    let mut failures = Vec::new();
    for (name, s) in cases {
        let rgba = render(&mut r, &mut state, s);
        // Never blank: a picture that is one flat colour is a failure.
        let first = &rgba[..4];
        assert!(rgba.chunks_exact(4).any(|p| p != first), "{name} is a uniform image");
        if let Err(e) = compare_with_reference(name, &rgba) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Only the keys asked for were compiled: the three SH orders share one
    // key (the order is a uniform, not a shader variant).
    assert_eq!(r.compiled_keys().len(), 8);
}

/// A black probe with one bright spot of angular radius 4° around the
/// world direction `d`.
fn spot_probe(d: [f64; 3]) -> Probe {
    cap_probe(d, 4.0, 1000.0, 0.0)
}

/// A probe of `sky` with a cap of `radiance` and angular radius
/// `radius_degrees` around the world direction `d`; `smooth` fades the cap
/// to the sky at its edge ((cos − cos R)/(1 − cos R))², hard otherwise.
fn cap_probe(d: [f64; 3], radius_degrees: f64, radiance: f32, sky: f32) -> Probe {
    lit_probe(d, radius_degrees, radiance, sky, false)
}

fn lit_probe(d: [f64; 3], radius_degrees: f64, radiance: f32, sky: f32, smooth: bool) -> Probe {
    let p = world_to_probe(d);
    let (w, h) = (256, 128);
    let g = Geometry::new(Layout::Equirect, w, h);
    let cos_radius = radius_degrees.to_radians().cos();
    let pixels = (0..h)
        .flat_map(|r| (0..w).map(move |c| (r, c)))
        .map(|(r, c)| {
            let t = g.texel_direction(r, c).expect("direction");
            let cos = t[0] * p[0] + t[1] * p[1] + t[2] * p[2];
            let inside = ((cos - cos_radius) / (1.0 - cos_radius)).max(0.0);
            let weight = if smooth {
                inside * inside
            } else if inside > 0.0 {
                1.0
            } else {
                0.0
            };
            [sky + radiance * weight as f32; 3]
        })
        .collect();
    Probe::from_pixels("cap", Layout::Equirect, w, h, pixels).expect("valid")
}

/// A rim pixel is a sparkle when it is brighter (mean of R, G, B in 8-bit
/// steps) than SPARKLE_FACTOR times every object pixel within two pixels,
/// plus SPARKLE_STEPS: a lit rim or a mirror's thin rim reflection varies
/// along the rim by less than that (neighbours on the rim share the
/// light); one wrong face or extrapolated normal lights a pixel alone.
const SPARKLE_FACTOR: f64 = 2.0;
const SPARKLE_STEPS: f64 = 10.0;

/// Rim pixels (object pixels next to the background) brighter than every
/// other object pixel within two pixels, in a `size`² RGBA image whose
/// background is the clear colour.
fn sparkles(rgba: &[u8], size: u32, background: [u8; 3]) -> Vec<(u32, u32, f64, f64)> {
    let n = size as i64;
    let at = |x: i64, y: i64| 4 * (y * n + x) as usize;
    let object = |x: i64, y: i64| {
        (0..n).contains(&x) && (0..n).contains(&y) && {
            let k = at(x, y);
            (0..3).any(|c| rgba[k + c].abs_diff(background[c]) > 2)
        }
    };
    let lum = |x: i64, y: i64| {
        let k = at(x, y);
        (rgba[k] as f64 + rgba[k + 1] as f64 + rgba[k + 2] as f64) / 3.0
    };
    let rim = |x: i64, y: i64| {
        object(x, y) && [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().any(|(dx, dy)| !object(x + dx, y + dy))
    };
    let mut out = Vec::new();
    for y in 0..n {
        for x in 0..n {
            if !rim(x, y) {
                continue;
            }
            let mut around = f64::NEG_INFINITY;
            for dy in -2..=2i64 {
                for dx in -2..=2i64 {
                    if (dx, dy) != (0, 0) && object(x + dx, y + dy) {
                        around = around.max(lum(x + dx, y + dy));
                    }
                }
            }
            if around.is_finite() && lum(x, y) > SPARKLE_FACTOR * around + SPARKLE_STEPS {
                out.push((x as u32, y as u32, lum(x, y), around));
            }
        }
    }
    out
}

/// With a bright light just behind the object, no single pixel along its
/// silhouette lights up: a back face winning a rim sample, or a normal
/// extrapolated past the rim, would. Lights straight behind and 30° and 60°
/// off to each side; the sphere in the SH, exact and mirror views, the torus
/// mirrored. (The teapot's many one-pixel silhouettes reflect real thin
/// features, aliased even at 4× multisampling, so it is not judged here.)
#[test]
fn a_sphere_lit_from_behind_has_a_clean_rim() {
    const RIM_SIZE: u32 = 256;
    let mut r = renderer();
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("gpu");
    std::fs::create_dir_all(&out).expect("tmp dir");
    // The clear colour (0.02, 0.02, 0.025) as the sRGB target stores it.
    let background = [0.02f32, 0.02, 0.025].map(|v| (shlab_core::probe::linear_to_srgb(v) * 255.0).round() as u8);
    let mut failures = Vec::new();
    for degrees in [0.0f64, 30.0, -60.0] {
        // A 30° cap, 1000× the faint sky, behind the object as the camera sees it.
        let behind = [degrees.to_radians().sin(), 0.0, -degrees.to_radians().cos()];
        let mut state = ProbeState::new(lit_probe(behind, 30.0, 1000.0, 1.0, true));
        for (mesh, effects) in [
            (MeshKind::Sphere, "sh"),
            (MeshKind::Sphere, "exact"),
            (MeshKind::Sphere, "reflection"),
            (MeshKind::Torus, "reflection"),
        ] {
            let mut s = scene(mesh, effects, 8);
            s.exposure = model::auto_exposure(&state.radiance);
            prepare(&mut r, &s, &mut state, &|_| {});
            let rgba = r.render_to_rgba8(&s, RIM_SIZE, RIM_SIZE).expect("render");
            let file = out.join(format!("rim-{}-{effects}-{degrees}.png", mesh.name()));
            image::save_buffer(&file, &rgba, RIM_SIZE, RIM_SIZE, image::ExtendedColorType::Rgba8).expect("write");
            let found = sparkles(&rgba, RIM_SIZE, background);
            if !found.is_empty() {
                failures.push(format!(
                    "light {degrees}° off behind, {} {effects}: {} sparkle(s) (x, y, lum, brightest around): {:?}; see {}",
                    mesh.name(),
                    found.len(),
                    &found[..found.len().min(4)],
                    file.display()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn normalize(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / n)
}

#[test]
fn a_bright_spot_lights_the_sphere_at_its_normal_and_shows_where_the_camera_looks() {
    let mut r = renderer();
    // Up, right and towards the camera: visible on the sphere.
    let d = normalize([0.5, 0.4, 1.0]);
    let mut state = ProbeState::new(spot_probe(d));
    let mut s = scene(MeshKind::Sphere, "sh", 8);
    s.exposure = 0.15; // the peak stays below white
    let rgba = render_exposed(&mut r, &mut state, &s);
    let (x, y) = brightest(&rgba, SIZE);
    let (px, py) = project(SIZE, &s.camera, d); // the unit sphere's point with normal d
    assert!((x - px).abs() < 4.0 && (y - py).abs() < 4.0, "brightest at ({x}, {y}), normal d projects to ({px}, {py})");

    // The camera looking along d sees the spot in the middle of the
    // background; a spot to the camera's right shows on the right.
    let mut s = scene(MeshKind::Sphere, "background", 2);
    s.camera.distance = 40.0; // the sphere shrinks to a dot
    s.camera.yaw = (-d[0]).atan2(-d[2]) as f32;
    s.camera.pitch = (-d[1]).asin() as f32;
    s.exposure = 0.01;
    let rgba = render_exposed(&mut r, &mut state, &s);
    let (x, y) = brightest(&rgba, SIZE);
    let c = SIZE as f64 / 2.0;
    assert!((x - c).abs() < 3.0 && (y - c).abs() < 3.0, "spot at ({x}, {y}), expected the centre");

    let mut state = ProbeState::new(spot_probe(normalize([0.3, 0.0, -1.0])));
    let mut s = scene(MeshKind::Sphere, "background", 2);
    s.camera.distance = 40.0;
    s.exposure = 0.01;
    let rgba = render_exposed(&mut r, &mut state, &s);
    let (x, y) = brightest(&rgba, SIZE);
    let (px, py) =
        project(SIZE, &s.camera, [s.camera.eye()[0] as f64 + 0.3 * 100.0, 0.0, s.camera.eye()[2] as f64 - 100.0]);
    assert!(px > c + 5.0, "the spot's direction projects right of centre");
    assert!(
        (x - px).abs() < 3.0 && (y - py).abs() < 3.0,
        "a spot right of forward shows at ({x}, {y}), expected ({px}, {py})"
    );
}

fn render_exposed(r: &mut Renderer, state: &mut ProbeState, s: &Scene) -> Vec<u8> {
    prepare(r, s, state, &|_| {});
    r.render_to_rgba8(s, SIZE, SIZE).expect("render")
}

/// The probe a lesson names, as the app opens it (the default when none).
fn lesson_probe(name: Option<&str>) -> ProbeState {
    match name {
        None => ProbeState::new(shipped(shlab_core::assets::DEFAULT_PROBE_NAME)),
        Some(n) if n == model::SUN_PROBE_NAME => ProbeState::new(model::sun_probe()),
        Some(n) => match shlab_core::assets::PAPER_PRESETS.iter().find(|(p, _)| *p == n) {
            Some((p, c)) => ProbeState::from_coefficients(p, c),
            None => ProbeState::new(shipped(n)),
        },
    }
}

/// One test over the lesson registry (like egui's demo snapshot test):
/// every lesson's scene renders headless to its committed reference, and
/// the renderer builds pipelines for exactly the keys the lessons name.
#[test]
fn every_lesson_renders_its_scene() {
    let lessons = shlab_core::lesson::embedded(&shlab::ui::figures::vocabulary()).expect("lessons parse");
    let mut r = renderer();
    let mut states: std::collections::HashMap<Option<String>, ProbeState> = Default::default();
    let mut failures = Vec::new();
    for l in &lessons {
        let mut s =
            Scene { material: shlab_core::scene::Material { ka: 0.0, ..Default::default() }, ..Default::default() };
        let window = l.apply(&mut s);
        assert_eq!(s.effects, l.scene.effects, "{}: the scene's key is the lesson's", l.file);
        let state = states.entry(l.scene.probe.clone()).or_insert_with(|| lesson_probe(l.scene.probe.as_deref()));
        s.window = window.resolve(&state.radiance, s.order, None);
        let rgba = render(&mut r, state, s);
        let first = &rgba[..4];
        assert!(rgba.chunks_exact(4).any(|p| p != first), "{}: a uniform image", l.file);
        if let Err(e) = compare_with_reference(&format!("lesson-{}", l.id), &rgba) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    let mut named: Vec<Effects> = lessons.iter().map(|l| l.scene.effects).collect();
    named.sort_by_key(|e| e.bits());
    named.dedup();
    let mut compiled = r.compiled_keys();
    compiled.sort_by_key(|e| e.bits());
    assert_eq!(compiled, named, "pipelines exist only for the effects lessons turn on");
}

/// 8-bit steps between the GPU's pixel and the CPU's terms at that pixel:
/// f32 rounding in both, the final sRGB quantisation, and multisampling (a
/// pixel on an edge between two triangles averages both, each shaded at
/// its centroid, while the CPU evaluates the pixel centre).
const TERMS_VS_PIXEL_STEPS: i32 = 6;

/// The equation's values under the cursor (scene::terms_at) are what the
/// shader drew there: summed and sRGB-encoded, they give the pixel.
#[test]
fn the_terms_under_the_cursor_add_up_to_the_pixel() {
    let mut r = renderer();
    let mut state = ProbeState::new(shipped("sunrise.exr"));
    let mut lights = vec![shlab_core::scene::Light::point([2.0, 2.0, 3.0], 0.7)];
    lights.push(shlab_core::scene::Light {
        kind: shlab_core::scene::LightKind::Directional,
        ..shlab_core::scene::Light::point([-1.0, 0.5, 1.0], 0.4)
    });
    lights[0].attenuation = [1.0, 0.1, 0.02];
    for (mesh, effects) in
        [(MeshKind::Sphere, "ambient,diffuse,specular"), (MeshKind::Teapot, "diffuse,specular,blinn")]
    {
        let s = Scene { lights: lights.clone(), ..scene(mesh, effects, 2) };
        let rgba = render(&mut r, &mut state, s.clone());
        let geometry = shlab_core::scene::Mesh::build(mesh);
        let mut checked = 0;
        for (px, py) in [(48u32, 48u32), (40, 30), (60, 55), (30, 60)] {
            let ndc = [2.0 * (px as f32 + 0.5) / SIZE as f32 - 1.0, 1.0 - 2.0 * (py as f32 + 0.5) / SIZE as f32];
            let Some(hit) = shlab_core::scene::pick(&s, &geometry, 1.0, ndc) else { continue };
            let total = shlab_core::scene::terms_at(&s, &hit).total();
            let k = 4 * (py * SIZE + px) as usize;
            for ch in 0..3 {
                // Direct lighting only: the exposure scales the probe's terms, not these.
                let expected = (shlab_core::probe::linear_to_srgb(total[ch]) * 255.0).round() as i32;
                let got = rgba[k + ch] as i32;
                assert!(
                    (expected - got).abs() <= TERMS_VS_PIXEL_STEPS,
                    "{mesh:?} pixel ({px}, {py}) channel {ch}: shader {got}, terms {expected} ({total:?})"
                );
            }
            checked += 1;
        }
        assert!(checked >= 3, "{mesh:?}: the cursor found the surface at only {checked} pixels");
    }
}

/// Mean relative luminance (linear, Rec. 709 weights) of an RGBA8 sRGB image.
fn mean_luminance(rgba: &[u8]) -> f64 {
    let lin = |v: u8| shlab_core::probe::srgb_to_linear(v as f32 / 255.0) as f64;
    let n = rgba.len() / 4;
    rgba.chunks_exact(4).map(|p| 0.2126 * lin(p[0]) + 0.7152 * lin(p[1]) + 0.0722 * lin(p[2])).sum::<f64>() / n as f64
}

/// Below this mean linear luminance a projected picture reads as black
/// (sRGB value about 50 of 255 everywhere).
const LESSON_MIN_LUMINANCE: f64 = 0.03;
/// Above this the picture is mostly blown-out white (sRGB about 225 of 255 everywhere).
const LESSON_MAX_LUMINANCE: f64 = 0.75;
/// The error view is a false-colour map whose low end (viridis, dark
/// violet) is dark by design: there, a picture is "not black" when at least
/// ERROR_VIEW_MIN_SHOWN of its pixels have a channel at or above this level.
const ERROR_VIEW_VISIBLE_LEVEL: u8 = 40;
/// The object fills more than this share of a lesson's 160×90 viewport.
const ERROR_VIEW_MIN_SHOWN: f64 = 0.1;
/// At most this share of pixels may be clipped white (all channels at 255):
/// a bright window or sun in the background may be, the lit object may not.
const LESSON_MAX_CLIPPED_SHARE: f64 = 0.25;

/// `shlab render --lesson` for every lesson, as a student sees it (the
/// app's model and lecture open it and every computation finishes), as it
/// opens and after each of its steps: no picture is nearly black or blown out.
#[test]
#[ignore = "heavy: every step of every lesson rendered on lavapipe, about 40 s"]
fn every_lesson_renders_neither_black_nor_blown_out() {
    let lessons = shlab_core::lesson::embedded(&shlab::ui::figures::vocabulary()).expect("lessons parse");
    let mut failures = Vec::new();
    let mut pictures = 0;
    for l in &lessons {
        let (w, h) = (160, 90);
        let frames = shlab::ui::headless::render_lesson_steps(&l.id, w, h).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(frames.len(), l.steps.len() + 1, "{}: one picture as it opens and one per step", l.id);
        for (step, (effects, rgba)) in frames.iter().enumerate() {
            let mean = mean_luminance(rgba);
            let clipped = rgba.chunks_exact(4).filter(|p| p[..3] == [255, 255, 255]).count() as f64 / (w * h) as f64;
            let shown = rgba.chunks_exact(4).filter(|p| p[..3].iter().any(|&c| c >= ERROR_VIEW_VISIBLE_LEVEL)).count()
                as f64
                / (w * h) as f64;
            eprintln!(
                "{} after {step} step(s): mean luminance {mean:.3}, clipped {:.1}%, shown {:.0}%",
                l.id,
                100.0 * clipped,
                100.0 * shown
            );
            let dark = if effects.contains(shlab_core::scene::Effects::ERROR_VIEW) {
                shown < ERROR_VIEW_MIN_SHOWN
            } else {
                mean < LESSON_MIN_LUMINANCE
            };
            if dark || mean > LESSON_MAX_LUMINANCE || clipped > LESSON_MAX_CLIPPED_SHARE {
                failures.push(format!(
                    "{} after {step} step(s) ({effects}): mean luminance {mean:.3}, clipped {:.1}%, shown {:.0}%",
                    l.id,
                    100.0 * clipped,
                    100.0 * shown
                ));
            }
            pictures += 1;
        }
    }
    eprintln!("{pictures} pictures of {} lessons", lessons.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
