//! `shlab sh`: the SH coefficients of a probe (or of a paper preset, or of
//! another engine's file), optionally rotated, and its matrices M, in SH
//! Lab's format or any engine's.

use super::{CliError, ProbeArgs, WindowArgs, check_order, load, parse_layout_choice, window_for};
use clap::ValueEnum;
use shlab_core::export::Engine;
use shlab_core::probe::{LayoutChoice, Probe};
use shlab_core::sh::rotation::{self, Matrix3};
use shlab_core::{assets, project, sh};
use std::time::Instant;

#[derive(Clone, Copy, Debug, PartialEq, ValueEnum)]
enum Format {
    Text,
    Json,
    Wgsl,
    Glsl,
    /// three.js SphericalHarmonics3.fromArray: 27 numbers, in the frame three
    /// puts a panorama in (centre +X, 3/4 column +Z).
    Three,
    /// Filament cmgen sh.txt, pre-scaled shader form (--sh-shader), in cmgen's
    /// frame (centre +Z, 3/4 column -X).
    Filament,
    /// Babylon.js SphericalHarmonics l00…l22 (preScaled false), left-handed
    /// (centre +Z, 3/4 column +X).
    Babylon,
    /// Unity SphericalHarmonicsL2 [3][9] and unity_SHAr…unity_SHC, left-handed,
    /// in Skybox/Panoramic's frame (centre +X, 3/4 column -Z).
    Unity,
    /// Condon–Shortley phase, real and complex, l-major, probe frame.
    Physics,
}

impl Format {
    fn engine(self) -> Option<Engine> {
        match self {
            Format::Three => Some(Engine::Three),
            Format::Filament => Some(Engine::Filament),
            Format::Babylon => Some(Engine::Babylon),
            Format::Unity => Some(Engine::Unity),
            Format::Physics => Some(Engine::Physics),
            _ => None,
        }
    }
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Probe file (.exr, .hdr, .png, .jpg); a path with `{face}` reads six
    /// face files (px nx py ny pz nz). Not with --preset or --from.
    probe: Option<String>,
    /// Image layout: auto (guessed from the aspect ratio), equirect, angular,
    /// mirrorball, hcross or vcross.
    #[arg(long, default_value = "auto", value_parser = parse_layout_choice)]
    layout: LayoutChoice,
    /// A paper preset instead of a probe (see --list-presets), in the probe frame.
    #[arg(long, conflicts_with_all = ["probe", "from"])]
    preset: Option<String>,
    /// Print the preset names and exit.
    #[arg(long)]
    list_presets: bool,
    /// Read coefficients from another engine's file: --from FORMAT FILE
    /// (three, filament, babylon, unity, physics).
    #[arg(long, num_args = 2, value_names = ["FORMAT", "FILE"], conflicts_with = "probe")]
    from: Option<Vec<String>>,
    /// Highest band L (prints (L+1)² coefficients). Required for a probe;
    /// a preset or --from file defaults to its own order.
    #[arg(long)]
    order: Option<usize>,
    /// Rotate the environment first: AXIS:DEG[,AXIS:DEG…], right-handed
    /// about the world axes X, Y, Z (Y up), applied left to right. A light
    /// at direction d ends at R·d.
    #[arg(long)]
    rotate: Option<String>,
    #[command(flatten)]
    window: WindowArgs,
    /// Print irradiance coefficients E_lm = Â_l w_l L_lm instead of radiance L_lm
    /// (text, json, wgsl, glsl; engine formats carry their own scaling).
    #[arg(long)]
    irradiance: bool,
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// How a probe is projected: fast (the fastest exact path: f32 SIMD rows
    /// with f64 sums for equirect maps, within 1e-6 of f64) or f64 (the f64
    /// separable or per-texel sum). JSON `seconds` times the projection alone.
    #[arg(long, default_value = "fast", value_parser = ["fast", "f64"])]
    sum: String,
    /// Project on the GPU (compute shaders on Vulkan, Metal or DX12): f32
    /// sums as a deterministic two-stage reduction, within 1e-4 of f64
    /// (tests/render/gpu_compute.rs). `seconds` then includes the texel records,
    /// upload and readback, not building the pipelines.
    #[arg(long)]
    gpu: bool,
}

/// Where the coefficients came from, for the printout.
struct Source {
    name: String,
    /// layout, width, height of a probe image (None for presets and files).
    image: Option<(String, usize, usize)>,
}

pub fn run(args: Args) -> Result<(), CliError> {
    if args.list_presets {
        for p in assets::presets() {
            println!("{:<18} {}", p.id, p.name);
        }
        return Ok(());
    }
    if args.irradiance && args.format.engine().is_some() {
        return Err(CliError::IrradianceWithEngine { engine: args.format.engine().map_or("", Engine::name) });
    }
    // The projection alone (0 for a preset or a file of coefficients).
    let mut seconds = 0.0;
    let (source, radiance, order) = if let Some(id) = &args.preset {
        let preset = assets::preset(id).ok_or_else(|| CliError::UnknownPreset { id: id.clone() })?;
        let order = args.order.unwrap_or(2);
        check_order(order)?;
        (Source { name: preset.name.to_string(), image: None }, preset.coefficients.to_vec(), order)
    } else if let Some(from) = &args.from {
        let (format, file) = (&from[0], &from[1]);
        let engine = Engine::from_name(format).ok_or_else(|| CliError::UnknownEngine { name: format.clone() })?;
        let text = std::fs::read_to_string(file).map_err(|source| CliError::Read { path: file.clone(), source })?;
        let radiance = engine.read(&text).map_err(|reason| CliError::EngineFile { path: file.clone(), reason })?;
        // Which frame the numbers were taken to be in: the one that engine
        // puts a panorama in (shlab_core::export's table).
        eprintln!("{file}: read in the {}", engine.frame_note());
        let order = args.order.unwrap_or(sh::order_of(&radiance).unwrap_or(0));
        check_order(order)?;
        (Source { name: file.clone(), image: None }, radiance, order)
    } else {
        let path = args
            .probe
            .clone()
            .ok_or(CliError::Missing("give a probe file, --preset NAME, --from FORMAT FILE or --list-presets"))?;
        let order = args.order.ok_or(CliError::Missing("--order L is required for a probe"))?;
        check_order(order)?;
        let p: Probe = load(&ProbeArgs { probe: path.clone(), layout: args.layout })?;
        let mut gpu = args.gpu.then(gpu_projector).transpose()?;
        if let Some(gpu) = gpu.as_mut() {
            gpu.prepare(order).map_err(CliError::Gpu)?;
        }
        let start = Instant::now();
        let radiance = match gpu.as_mut() {
            Some(gpu) => gpu.project(&p, order).map_err(CliError::Gpu)?,
            None if args.sum == "f64" => project::project(&p, order),
            None => project::project_fast(&p, order),
        };
        seconds = start.elapsed().as_secs_f64();
        let image = Some((p.layout().name().to_string(), p.width(), p.height()));
        (Source { name: path, image }, radiance, order)
    };
    let radiance = sh::windowed(&radiance, order, &sh::Window::None);
    let radiance = match &args.rotate {
        Some(spec) => {
            let world = parse_rotation(spec)?;
            rotation::rotate(&radiance, &world_rotation_in_probe_frame(&world))?
        }
        None => radiance,
    };
    let w = window_for(&args.window, &radiance, order)?;
    let windowed = sh::windowed(&radiance, order, &w);
    if let Some(engine) = args.format.engine() {
        print!("{}", engine.write(&windowed));
        return Ok(());
    }
    let coefficients =
        if args.irradiance { sh::irradiance_coefficients(&radiance, order, &w) } else { windowed.clone() };
    let matrices = sh::irradiance_matrices(&windowed);
    let image = source.image.as_ref();
    let report = ShReport {
        probe: &source.name,
        order,
        window: w.name(),
        kind: if args.irradiance { "irradiance" } else { "radiance" },
        frame: "probe (z up); world (x, y, z) = (-y, z, x)",
        coefficients: &coefficients,
        seconds,
        layout: image.map(|(layout, _, _)| layout.as_str()),
        width: image.map(|&(_, w, _)| w),
        height: image.map(|&(_, _, h)| h),
        weights: image.map(|_| "exact texel solid angle"),
        rotate: args.rotate.as_deref(),
        matrices: matrices.as_ref(),
    };
    print_sh(&report, args.format);
    Ok(())
}

/// `AXIS:DEG[,AXIS:DEG…]` → the world-frame rotation, the first one applied first.
/// The GPU projector of `--gpu` on a compute device.
fn gpu_projector() -> Result<shlab_render::compute::GpuProjector, CliError> {
    let (device, queue, info) = shlab_render::compute::compute_device().map_err(CliError::Gpu)?;
    eprintln!("projecting on {}", shlab_render::compute::backend_label(&info));
    shlab_render::compute::GpuProjector::new(device, queue).map_err(CliError::Gpu)
}

pub fn parse_rotation(spec: &str) -> Result<Matrix3, CliError> {
    let mut total = rotation::IDENTITY;
    for part in spec.split(',') {
        let bad = || CliError::BadRotation { part: part.to_string() };
        let (axis, degrees) = part.trim().split_once(':').ok_or_else(bad)?;
        let axis = match axis.trim() {
            "X" | "x" => [1.0, 0.0, 0.0],
            "Y" | "y" => [0.0, 1.0, 0.0],
            "Z" | "z" => [0.0, 0.0, 1.0],
            _ => return Err(bad()),
        };
        let degrees: f64 = degrees.trim().parse().map_err(|_| bad())?;
        if !degrees.is_finite() {
            return Err(bad());
        }
        // Applied left to right: the new one acts after those before it.
        total = rotation::multiply(&rotation::axis_angle(axis, degrees.to_radians()), &total);
    }
    Ok(total)
}

/// A world-frame rotation as it acts on probe-frame directions:
/// W·R·Wᵀ with W = world → probe (a reflection; the product is a rotation).
pub fn world_rotation_in_probe_frame(world: &Matrix3) -> Matrix3 {
    let w = shlab_core::export::WORLD_TO_PROBE;
    rotation::multiply(&rotation::multiply(&w, world), &rotation::transpose(&w))
}

/// `shlab sh --format json`; the image fields only for a probe image,
/// `rotate` only when rotated, `matrices` only for order ≥ 2.
#[derive(serde::Serialize)]
struct ShReport<'a> {
    probe: &'a str,
    order: usize,
    window: String,
    kind: &'a str,
    frame: &'a str,
    coefficients: &'a [[f64; 3]],
    seconds: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    layout: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    width: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    height: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    weights: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rotate: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    matrices: Option<&'a [[[f64; 4]; 4]; 3]>,
}

/// Prints what `shlab sh` computed: the report as JSON, as text, or as
/// shader constants.
fn print_sh(report: &ShReport, format: Format) {
    let ShReport { probe: path, order, kind, coefficients, seconds, rotate, matrices, .. } = *report;
    let window = &report.window;
    match format {
        Format::Json => println!("{}", serde_json::to_string_pretty(report).unwrap_or_default()),
        Format::Text => {
            match (report.layout, report.width, report.height) {
                (Some(layout), Some(w), Some(h)) => {
                    println!("probe {path}: {layout} {w}×{h}, order {order}, window {window}")
                }
                _ => println!("{path}: order {order}, window {window}"),
            }
            if let Some(r) = rotate {
                println!("rotated by {r} (world axes, applied left to right)");
            }
            println!("{kind} coefficients ({} of them, k = l(l+1)+m, probe frame, z up):", coefficients.len());
            for (k, c) in coefficients.iter().enumerate() {
                let (l, m) = sh::band_and_m(k);
                println!("  L[{l:>3},{m:>4}]  {:>14.7e} {:>14.7e} {:>14.7e}", c[0], c[1], c[2]);
            }
            if let Some(m) = matrices {
                println!("irradiance matrices M (E(n) = n^T M n, n = (x, y, z, 1)):");
                for (name, mat) in ["R", "G", "B"].iter().zip(m) {
                    println!("  M_{name}:");
                    for row in mat {
                        println!("    {:>12.6} {:>12.6} {:>12.6} {:>12.6}", row[0], row[1], row[2], row[3]);
                    }
                }
            }
            if report.layout.is_some() {
                println!("projection: {:.3} ms", seconds * 1e3);
            }
        }
        _ => {
            let language = if format == Format::Wgsl {
                shlab_core::export::Language::Wgsl
            } else {
                shlab_core::export::Language::Glsl
            };
            let header = format!("SH Lab: {kind} coefficients of {path}, order {order}, window {window}");
            print!("{}", shlab_core::export::shader_constants(language, &header, kind, coefficients, matrices));
        }
    }
}
