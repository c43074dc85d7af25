//! Shader hot reload: which pipelines a changed file rebuilds (no GPU),
//! the folder watch (a copy of shaders/ in a temporary folder), and on
//! lavapipe that a modified source really rebuilds the pipelines reading
//! it while a broken one keeps the previous pipelines and names its file
//! and line.

use shlab_core::scene::{Effects, Scene};
use shlab_core::sh::Window;
use shlab_render::reload::{ShaderWatch, affected};
use shlab_render::upload::prepare;
use shlab_render::{Bindings, Rebuild, Renderer, ShaderFile, ShaderSources, headless_device};

/// The line of `sh.wgsl` that ends `sh_irradiance`: doubling it doubles E.
const SH_RETURN: &str = "    return result;\n}\n";
/// GPU f32 against a factor of 2, relative: ×2 is exact, but the driver
/// compiles the edited module afresh and may contract the sum differently.
const DOUBLED_RELATIVE: f32 = 4.0 * f32::EPSILON;
/// Image side of the lavapipe renders.
const SIZE: u32 = 32;

#[test]
fn a_changed_file_rebuilds_exactly_the_pipelines_that_read_it() {
    let diffuse = Effects::DIFFUSE;
    let sh = Effects::SH_IRRADIANCE;
    let sh_bump = Effects::SH_IRRADIANCE | Effects::BUMP;
    let built = [diffuse, sh, sh_bump];
    assert!(!Bindings::of(diffuse).sh && Bindings::of(sh).sh, "the cases cover keys with and without SH");
    let case = |changed: &[ShaderFile], map: bool| affected(changed, built, map);
    assert_eq!(case(&[], true), Rebuild::default(), "nothing changed");
    assert_eq!(
        case(&[ShaderFile::Sh], true),
        Rebuild { scene: vec![sh, sh_bump], irradiance_map: true, compute: false }
    );
    assert_eq!(
        case(&[ShaderFile::Sh], false),
        Rebuild { scene: vec![sh, sh_bump], irradiance_map: false, compute: false }
    );
    assert_eq!(
        case(&[ShaderFile::Scene], true),
        Rebuild { scene: vec![diffuse, sh, sh_bump], irradiance_map: false, compute: false }
    );
    assert_eq!(
        case(&[ShaderFile::IrradianceMap], true),
        Rebuild { scene: vec![], irradiance_map: true, compute: false }
    );
    assert_eq!(
        case(&[ShaderFile::Common], true),
        Rebuild { scene: vec![diffuse, sh, sh_bump], irradiance_map: true, compute: true }
    );
    // The compute modules read their own files, and common (the normal pass).
    let compute = Rebuild { compute: true, ..Rebuild::default() };
    assert_eq!(case(&[ShaderFile::Project], true), compute);
    assert_eq!(case(&[ShaderFile::Exact], true), compute);
    assert_eq!(case(&[ShaderFile::ExactNormals], false), compute);
    assert!(case(&[ShaderFile::Common], true).compute, "the normal pass reads common.wgsl");
    // Each key's files are the ones its module is composed from.
    for key in built {
        let module = shlab_render::shader::scene_module(key).expect("composes");
        let files: Vec<&str> =
            (1..=module.source.lines().count()).filter_map(|l| module.origin(l)).map(|o| o.0).collect();
        for file in ShaderFile::ALL {
            let read = files.contains(&file.path());
            assert_eq!(read, shlab_render::shader::scene_files(key).contains(&file), "{key}: {}", file.path());
        }
    }
}

/// A copy of the repository's shaders/ in a fresh temporary folder.
fn shader_copy(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("shader-reload").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("tmp");
    for file in ShaderFile::ALL {
        let path = dir.join(file.path().trim_start_matches("shaders/"));
        std::fs::write(path, file.embedded()).expect("write");
    }
    dir
}

/// Writes `text` to `file` in `dir` with a modification time later than any before.
fn edit(dir: &std::path::Path, file: ShaderFile, text: &str, seconds_later: u64) {
    let path = dir.join(file.path().trim_start_matches("shaders/"));
    std::fs::write(&path, text).expect("write");
    let later = std::time::SystemTime::now() + std::time::Duration::from_secs(seconds_later);
    std::fs::File::options().write(true).open(&path).and_then(|f| f.set_modified(later)).expect("set mtime");
}

#[test]
fn the_watch_rereads_the_folder_only_when_a_file_changed() {
    let dir = shader_copy("watch");
    let mut watch = ShaderWatch::new(dir.clone());
    let first = watch.poll_now().expect("reads").expect("the first poll reads the folder");
    assert_eq!(first, ShaderSources::embedded(), "a copy reads back as the embedded texts");
    assert!(watch.poll_now().expect("reads").is_none(), "unchanged: nothing reread");
    let doubled = ShaderFile::Sh.embedded().replace(SH_RETURN, "    return 2.0 * result;\n}\n");
    edit(&dir, ShaderFile::Sh, &doubled, 10);
    let second = watch.poll_now().expect("reads").expect("a changed file is reread");
    assert_eq!(second.changed_from(&first), vec![ShaderFile::Sh]);
    assert_eq!(second.get(ShaderFile::Sh), doubled);
    // A file that vanished is an error naming it.
    std::fs::remove_file(dir.join("scene.wgsl")).expect("remove");
    edit(&dir, ShaderFile::Common, ShaderFile::Common.embedded(), 20);
    let error = watch.poll_now().expect_err("scene.wgsl is gone");
    assert_eq!(error.file.as_deref(), Some("shaders/scene.wgsl"), "{error}");
}

fn renderer() -> Renderer {
    let (device, queue, info) = headless_device().unwrap_or_else(|e| panic!("{e}"));
    eprintln!("adapter: {} ({:?})", info.name, info.backend);
    Renderer::new(device, queue)
}

/// The mean of the red channel of an RGBA8 image.
fn mean_red(rgba: &[u8]) -> f64 {
    rgba.chunks(4).map(|p| p[0] as f64).sum::<f64>() / (rgba.len() / 4) as f64
}

#[test]
fn on_lavapipe_a_modified_shader_rebuilds_and_a_broken_one_keeps_the_old_pipelines() {
    assert!(ShaderFile::Sh.embedded().contains(SH_RETURN), "sh.wgsl still ends sh_irradiance with {SH_RETURN:?}");
    let mut r = renderer();
    let mut state = shlab_core::model::ProbeState::new(shlab_core::model::sun_probe());
    // A quarter of the usual exposure, so the doubled image does not saturate.
    let exposure = shlab_core::model::auto_exposure(&state.radiance) * 0.25;
    let scene = Scene { effects: Effects::SH_IRRADIANCE, order: 2, exposure, ..Default::default() };
    let plain = Scene { effects: Effects::DIFFUSE, ..Default::default() };
    prepare(&mut r, &scene, &mut state, &|_| {});
    let before = r.render_to_rgba8(&scene, SIZE, SIZE).expect("render");
    let plain_before = r.render_to_rgba8(&plain, SIZE, SIZE).expect("render");
    let map_before = r.sh_irradiance_map(2, Window::None, 16, 8).expect("irradiance map");

    // Doubling E in sh.wgsl rebuilds the SH variant and the irradiance map, not the diffuse one.
    let mut doubled = ShaderSources::embedded();
    doubled.set(ShaderFile::Sh, ShaderFile::Sh.embedded().replace(SH_RETURN, "    return 2.0 * result;\n}\n"));
    let rebuilt = r.reload_shaders(doubled.clone()).expect("the edit validates");
    assert_eq!(rebuilt, Rebuild { scene: vec![Effects::SH_IRRADIANCE], irradiance_map: true, compute: false });
    let after = r.render_to_rgba8(&scene, SIZE, SIZE).expect("render");
    assert!(mean_red(&after) > mean_red(&before) + 1.0, "{} → {}", mean_red(&before), mean_red(&after));
    assert_eq!(r.render_to_rgba8(&plain, SIZE, SIZE).expect("render"), plain_before, "diffuse is untouched");
    let map_after = r.sh_irradiance_map(2, Window::None, 16, 8).expect("irradiance map");
    for (a, b) in map_before.iter().zip(&map_after) {
        for ch in 0..3 {
            assert!((2.0 * a[ch] - b[ch]).abs() <= DOUBLED_RELATIVE * a[ch].abs(), "{a:?} → {b:?}");
        }
    }

    // A broken edit: an error at the file and line, the doubled pipelines stay.
    let mut broken = doubled.clone();
    let text = doubled.get(ShaderFile::Sh).replace("    return 2.0 * result;\n", "    return 2.0 * undefined_name;\n");
    let line = text.lines().position(|l| l.contains("undefined_name")).expect("edited") + 1;
    broken.set(ShaderFile::Sh, text);
    let error = r.reload_shaders(broken).expect_err("an unknown name does not validate");
    assert_eq!((error.file.as_deref(), error.line), (Some("shaders/sh.wgsl"), Some(line)), "{error}");
    assert_eq!(r.shader_sources(), &doubled, "the previous texts stay");
    assert_eq!(r.render_to_rgba8(&scene, SIZE, SIZE).expect("render"), after, "the previous pipelines stay");
}

/// Longer than the watch's poll interval (about a second).
const WATCH_WAIT: std::time::Duration = std::time::Duration::from_millis(1200);

/// The path the app takes: `render` polls the watched folder, picks up an
/// edit, and reports a broken one once while the previous pipelines stay.
#[test]
fn on_lavapipe_render_picks_up_an_edit_in_the_watched_folder() {
    let dir = shader_copy("render-watch");
    let mut r = renderer();
    r.watch_shaders(dir.clone());
    assert!(r.watching_shaders());
    let mut state = shlab_core::model::ProbeState::new(shlab_core::model::sun_probe());
    let exposure = shlab_core::model::auto_exposure(&state.radiance) * 0.25;
    let scene = Scene { effects: Effects::SH_IRRADIANCE, order: 2, exposure, ..Default::default() };
    prepare(&mut r, &scene, &mut state, &|_| {});
    let before = r.render_to_rgba8(&scene, SIZE, SIZE).expect("the copy reads back as the embedded texts");
    assert_eq!(r.shader_sources(), &ShaderSources::embedded());

    let doubled = ShaderFile::Sh.embedded().replace(SH_RETURN, "    return 2.0 * result;\n}\n");
    edit(&dir, ShaderFile::Sh, &doubled, 10);
    std::thread::sleep(WATCH_WAIT);
    let after = r.render_to_rgba8(&scene, SIZE, SIZE).expect("the edit validates");
    assert_eq!(r.shader_sources().get(ShaderFile::Sh), doubled);
    assert!(mean_red(&after) > mean_red(&before) + 1.0, "{} → {}", mean_red(&before), mean_red(&after));

    edit(&dir, ShaderFile::Sh, &doubled.replace("2.0 * result", "2.0 * undefined_name"), 20);
    std::thread::sleep(WATCH_WAIT);
    match r.render_to_rgba8(&scene, SIZE, SIZE) {
        Err(shlab_render::RenderError::Shader(e)) => assert_eq!(e.file.as_deref(), Some("shaders/sh.wgsl"), "{e}"),
        other => panic!("a broken edit is reported as a shader error, got {:?}", other.map(|v| v.len())),
    }
    std::thread::sleep(WATCH_WAIT);
    let next = r.render_to_rgba8(&scene, SIZE, SIZE).expect("reported once; the previous pipelines draw");
    assert_eq!(next, after, "the doubled pipelines stay");
}
