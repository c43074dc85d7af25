//! The app's own projection on the GPU (`render::compute::app_projection`
//! injected into the model), on lavapipe: forced onto the GPU, the model's
//! coefficients for the default probe (through the Load job, on the loader
//! thread) and for the generated sun match the CPU path and the status
//! line says GPU; on Auto a software rasteriser keeps the CPU and says
//! why; a GPU projection that fails falls back to the CPU with a warning.
//! Skipped, with the reason printed, where no adapter exists.

use shlab_core::model::{Model, Needs, ProbeState, Projection, ProjectionPath, SUN_PROBE_NAME, Setting};
use shlab_core::scene::Scene;
use shlab_core::sh::{Coefficients, WindowKind};
use shlab_render::Bindings;
use shlab_render::compute::app_projection;

/// The GPU's f32 sums (a per-texel product, 64-way trees, a compensated
/// pass over the workgroups) against the CPU's f64 path, relative to the
/// largest coefficient: f32 rounding of sums over ~10⁵–10⁶ texels.
const APP_RELATIVE: f64 = 1e-4;
/// A generous bound for lavapipe (a CPU) projecting a 1024×512 probe at
/// order 16 on a loaded 2-core machine.
const JOB_TIMEOUT_SECONDS: f64 = 300.0;

/// The app's adapter and a device with the limits eframe asks for natively
/// (`wgpu::Limits::default()`), or with `limits`; None (printed) without one.
fn app_device(limits: Option<wgpu::Limits>) -> Option<(wgpu::Adapter, wgpu::Device, wgpu::Queue)> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = match pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        ..Default::default()
    })) {
        Ok(adapter) => adapter,
        Err(e) => {
            eprintln!("skipped: no GPU adapter ({e})");
            return None;
        }
    };
    let info = adapter.get_info();
    eprintln!("adapter: {} ({:?}, {:?})", info.name, info.backend, info.device_type);
    let limits = limits.unwrap_or(wgpu::Limits { max_texture_dimension_2d: 8192, ..wgpu::Limits::default() });
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("app-like device"),
        required_limits: limits,
        ..Default::default()
    }))
    .unwrap_or_else(|e| panic!("{}: {e}", info.name));
    Some((adapter, device, queue))
}

fn model_on(state: ProbeState, path: ProjectionPath) -> Model {
    let mut model =
        Model::new(state, Scene::default(), WindowKind::None, std::sync::Arc::new(|| {}), Bindings::exact_effects());
    model.set_projection_path(path);
    model
}

/// max |a − b| over every coefficient and channel, relative to the largest |b|.
fn relative_to_largest(a: &Coefficients, b: &Coefficients) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).flat_map(|(x, y)| (0..3).map(move |c| (x[c] - y[c]).abs())).fold(0.0, f64::max) / scale
}

#[test]
#[ignore = "heavy: the GPU projection on a software rasteriser, about 17 s"]
fn forced_gpu_projects_the_default_probe_and_the_sun_like_the_cpu() {
    let Some((adapter, device, queue)) = app_device(None) else { return };
    let path = app_projection(Projection::Gpu, &adapter, &device, &queue);
    assert!(path.has_gpu(), "forced GPU on an adapter with compute: {path:?}");
    let mut model = model_on(ProbeState::from_coefficients("start", &[[1.0; 3]]), path);

    // The default probe through the Load job, on the loader thread.
    let name = shlab_core::assets::DEFAULT_PROBE_NAME;
    model.load_file(name.to_string(), shlab_core::assets::DEFAULT_PROBE.to_vec());
    model.settle(Needs::default(), JOB_TIMEOUT_SECONDS).unwrap_or_else(|e| panic!("the Load job: {e}"));
    assert_eq!(model.probe().probe.name, name, "the loaded probe is shown");
    let cpu = ProbeState::new(shlab_core::assets::default_probe());
    let state = model.probe();
    let status = state.projection.status();
    eprintln!("{name}: {status} (CPU path {:.1} ms)", cpu.projection.seconds * 1e3);
    assert!(status.starts_with("projection: GPU ("), "{status}");
    assert!(state.projection.warning.is_none(), "{:?}", state.projection.warning);
    let difference = relative_to_largest(&state.radiance, &cpu.radiance);
    eprintln!("{name}: GPU vs CPU, largest difference {difference:.2e} of the largest coefficient");
    assert!(difference <= APP_RELATIVE, "{difference:e}");

    // The generated sun (3°, 10⁴ over the sky), projected where the model sets it.
    model.apply(&Setting::Probe(SUN_PROBE_NAME.to_string()));
    let state = model.probe();
    assert_eq!(state.probe.name, SUN_PROBE_NAME);
    let status = state.projection.status();
    assert!(state.projection.on_gpu() && status.starts_with("projection: GPU ("), "{status}");
    let cpu = ProbeState::new(shlab_core::model::sun_probe());
    let difference = relative_to_largest(&state.radiance, &cpu.radiance);
    eprintln!("{SUN_PROBE_NAME}: {status}; GPU vs CPU {difference:.2e} of the largest coefficient");
    assert!(difference <= APP_RELATIVE, "{difference:e}");
    assert!(model.messages.iter().all(|m| !m.contains("projected on the CPU instead")), "{:?}", model.messages);
}

#[test]
fn auto_keeps_the_cpu_on_a_software_rasteriser_and_says_why() {
    let Some((adapter, device, queue)) = app_device(None) else { return };
    let info = adapter.get_info();
    let path = app_projection(Projection::Auto, &adapter, &device, &queue);
    let mut model = model_on(ProbeState::from_coefficients("start", &[[1.0; 3]]), path.clone());
    model.apply(&Setting::Probe(SUN_PROBE_NAME.to_string()));
    let status = model.probe().projection.status();
    eprintln!("Auto on {}: {status}", info.name);
    if info.device_type == wgpu::DeviceType::Cpu {
        assert!(!path.has_gpu(), "{path:?}");
        assert!(status.starts_with("projection: CPU ("), "{status}");
        let why = format!("GPU not used: {} is a software rasteriser", info.name);
        assert!(status.contains(&why), "{status}");
    } else {
        assert!(status.starts_with("projection: GPU ("), "a real GPU projects on Auto: {status}");
    }
    // Cpu is the CPU on any adapter, and says it was chosen.
    let cpu = app_projection(Projection::Cpu, &adapter, &device, &queue);
    let (radiance, run) = cpu.project(&shlab_core::model::sun_probe(), 4);
    assert_eq!(radiance, shlab_core::project::project(&shlab_core::model::sun_probe(), 4));
    assert!(run.status().starts_with("projection: CPU (") && run.status().contains("the CPU was chosen"));
}

/// Storage buffers of this many bytes: below one workgroup's texel records
/// (64 invocations × 4 texels × 32 bytes), so every GPU projection fails.
const TINY_STORAGE_BUFFER: u64 = 4096;

#[test]
fn a_gpu_projection_over_the_device_limits_falls_back_to_the_cpu_with_a_warning() {
    let limits = wgpu::Limits {
        max_storage_buffer_binding_size: TINY_STORAGE_BUFFER,
        max_texture_dimension_2d: 8192,
        ..wgpu::Limits::default()
    };
    let Some((adapter, device, queue)) = app_device(Some(limits)) else { return };
    assert_eq!(device.limits().max_storage_buffer_binding_size, TINY_STORAGE_BUFFER, "the device took the limit");
    let path = app_projection(Projection::Gpu, &adapter, &device, &queue);
    assert!(path.has_gpu(), "the projector is built; the probe is what does not fit: {path:?}");
    let mut model = model_on(ProbeState::from_coefficients("start", &[[1.0; 3]]), path);
    model.apply(&Setting::Probe(SUN_PROBE_NAME.to_string()));
    let state = model.probe();
    assert_eq!(state.probe.name, SUN_PROBE_NAME, "the probe is not lost");
    let status = state.projection.status();
    eprintln!("{status}");
    assert!(status.starts_with("projection: CPU (") && status.contains("failed, CPU used"), "{status}");
    // The CPU path's coefficients exactly: the fallback is the CPU's sum.
    assert_eq!(state.radiance, ProbeState::new(shlab_core::model::sun_probe()).radiance);
    let warning = model
        .messages
        .iter()
        .find(|m| m.contains("projected on the CPU instead"))
        .unwrap_or_else(|| panic!("the student sees a warning: {:?}", model.messages));
    assert!(warning.contains(SUN_PROBE_NAME) && warning.contains("storage buffer"), "{warning}");
}

#[test]
fn a_lost_device_falls_back_to_the_cpu_with_a_warning() {
    let Some((adapter, device, queue)) = app_device(None) else { return };
    let path = app_projection(Projection::Gpu, &adapter, &device, &queue);
    assert!(path.has_gpu(), "{path:?}");
    // As the app's device watch does: errors on the lost device are reported, not panics.
    device.on_uncaptured_error(std::sync::Arc::new(|e: wgpu::Error| eprintln!("uncaptured: {e}")));
    device.destroy();
    // Panics on this thread, counted (the projector catches them; none should happen).
    let this = std::thread::current().id();
    let panics = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let previous = std::panic::take_hook();
    let counted = panics.clone();
    std::panic::set_hook(Box::new(move |info| {
        if std::thread::current().id() == this {
            counted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        previous(info);
    }));
    let (radiance, run) = path.project(&shlab_core::model::sun_probe(), 4);
    let _ = std::panic::take_hook();
    assert_eq!(panics.load(std::sync::atomic::Ordering::Relaxed), 0, "the lost device made wgpu panic");
    eprintln!("{}", run.status());
    assert!(!run.on_gpu(), "{run:?}");
    assert!(run.warning.as_deref().is_some_and(|w| w.contains("projected on the CPU instead")), "{run:?}");
    assert_eq!(radiance, shlab_core::project::project(&shlab_core::model::sun_probe(), 4));
}
