//! A GPU device lost under a running app (a driver reset, a laptop switching
//! GPUs; forced here with `Device::destroy`): the loss is reported, nothing
//! panics, and a renderer rebuilt on a new device from the same model draws
//! the same picture. The second test does it to the real app in a window
//! (under Xvfb, on lavapipe): it destroys the app's device, and the app must
//! come back on a new one with its probe and settings.
//!
//! The browser's device loss (a lost WebGL context, a destroyed `GPUDevice`)
//! is tested in web/test/browser-test.mjs.

use shlab_core::model::{self, ProbeState};
use shlab_core::scene::{Effects, Scene};
use shlab_render::upload::prepare;
use shlab_render::watch::GpuWatch;
use shlab_render::{Renderer, headless_device};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

const SIZE: u32 = 64;
/// Per channel, in 8-bit steps: the same driver draws the same inputs the
/// same way (lavapipe bit for bit); one step for a driver that rounds
/// differently on a new device.
const SAME_PICTURE_TOLERANCE: u8 = 1;
/// How long the windowed app may take for its two runs (start, 20 frames,
/// loss, restart, 20 frames) on lavapipe on a loaded 2-core machine.
const APP_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(240);

fn scene() -> Scene {
    let effects = Effects::DIFFUSE | Effects::SPECULAR | Effects::SH_IRRADIANCE | Effects::BACKGROUND;
    Scene { effects, order: 2, ..Default::default() }
}

fn draw(renderer: &mut Renderer, state: &mut ProbeState, scene: &Scene) -> Vec<u8> {
    prepare(renderer, scene, state, &|_| {});
    renderer.render_to_rgba8(scene, SIZE, SIZE).expect("render")
}

#[test]
fn a_destroyed_device_is_reported_and_a_new_renderer_draws_the_same_picture() {
    let (device, queue, info) = headless_device().unwrap_or_else(|e| panic!("{e}"));
    eprintln!("adapter: {} ({:?})", info.name, info.backend);
    let wakes = Arc::new(AtomicUsize::new(0));
    let counter = wakes.clone();
    let watch = GpuWatch::install(&device, move || {
        counter.fetch_add(1, Ordering::SeqCst);
    });
    let mut state = ProbeState::new(model::sun_probe());
    let mut scene = scene();
    scene.exposure = model::auto_exposure(&state.radiance);
    let mut renderer = Renderer::new(device.clone(), queue);
    let before = draw(&mut renderer, &mut state, &scene);
    assert!(watch.lost().is_none(), "a healthy device reports no loss");
    assert!(before.chunks_exact(4).any(|p| p[..3] != before[..3]), "the picture before the loss is uniform");

    device.destroy();
    let _ = device.poll(wgpu::PollType::Poll);
    let lost = watch.lost().expect("destroying the device is reported as a loss");
    assert!(lost.contains("destroyed"), "the reason says the device was destroyed: {lost}");
    assert!(wakes.load(Ordering::SeqCst) >= 1, "the loss asks the UI for a frame");

    // Drawing on the lost device fails quietly (an error or a blank
    // picture), never a panic: the app keeps running until it has a new one.
    let on_lost =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| renderer.render_to_rgba8(&scene, SIZE, SIZE)));
    assert!(on_lost.is_ok(), "drawing on a lost device panicked");
    eprintln!(
        "drawing on the lost device: {:?}; uncaptured errors: {:?}",
        on_lost.map(|r| r.err()),
        watch.take_errors()
    );

    // The recovery: a new device and renderer, and the same model uploaded again.
    let (device, queue, _) = headless_device().unwrap_or_else(|e| panic!("{e}"));
    let fresh = GpuWatch::install(&device, || {});
    let mut renderer = Renderer::new(device, queue);
    let after = draw(&mut renderer, &mut state, &scene);
    assert!(fresh.lost().is_none(), "the new device is not lost");
    let worst = before.iter().zip(&after).map(|(a, b)| a.abs_diff(*b)).max().unwrap_or(0);
    assert!(worst <= SAME_PICTURE_TOLERANCE, "the recovered picture differs by up to {worst} steps");
}

/// The app in a window loses its device and comes back: the line the app
/// prints in its loss test (`SHLAB_DEVICE_LOSS_TEST=1`, see `ui::recovery`)
/// says what the new device drew and which probe and order it kept.
#[test]
fn the_app_in_a_window_recovers_from_a_destroyed_device() {
    let xvfb = std::process::Command::new("xvfb-run").arg("--help").output();
    assert!(xvfb.is_ok(), "xvfb-run is missing: install xvfb and xauth (bash .ci/setup does)");
    let runtime = std::env::temp_dir().join("shlab-device-loss-xdg");
    std::fs::create_dir_all(&runtime).expect("runtime dir");
    let mut child = std::process::Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x700x24", env!("CARGO_BIN_EXE_shlab"), "--order", "3"])
        .env("SHLAB_DEVICE_LOSS_TEST", "1")
        .env("XDG_RUNTIME_DIR", &runtime)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("starts xvfb-run");
    let stderr = child.stderr.take().expect("stderr");
    let reader = std::thread::spawn(move || std::io::read_to_string(stderr).unwrap_or_default());
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("waits") {
            break Some(status);
        }
        if start.elapsed() > APP_TIMEOUT {
            let _ = child.kill();
            break None;
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
    };
    let log = reader.join().unwrap_or_default();
    eprintln!("{log}");
    assert!(status.is_some(), "the app did not finish its loss test within {APP_TIMEOUT:?}");
    assert!(log.contains("device-loss test: destroying the device"), "the app never destroyed its device");
    let line = log.lines().find(|l| l.contains("device-loss test: recovered")).expect("the app recovered");
    assert!(line.contains("order 3"), "the recovered app kept the order: {line}");
    let drawn: u64 = line
        .split(", ")
        .find_map(|part| part.strip_suffix(" frame(s) drawn on the new device"))
        .and_then(|n| n.trim().parse().ok())
        .expect("the line says how many frames the new device drew");
    assert!(drawn > 0, "the new device drew nothing: {line}");
    assert!(status.is_some_and(|s| s.success()), "the app exited with {status:?}");
}
