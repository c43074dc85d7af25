//! Subcommands: `sh`, `error`, `irradiance`, `convert`.

use clap::{Parser, Subcommand, ValueEnum};
use shlab::probe::{Layout, LayoutChoice, Probe, write_image};
use shlab::reference::{self, ErrorMetrics};
use shlab::{project, sh};
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser, Debug)]
#[command(name = "shlab", version, about = "SH Lab: spherical-harmonic lighting, measured")]
struct Cli {
    /// Without a subcommand: open the app window, with this probe (default:
    /// the embedded sunrise.exr)…
    #[arg(long)]
    probe: Option<String>,
    /// …these effects on (comma-separated, as for `render`)…
    #[arg(long)]
    effects: Option<String>,
    /// …this mesh (sphere, torus, plane, teapot)…
    #[arg(long)]
    mesh: Option<String>,
    /// …this SH order…
    #[arg(long)]
    order: Option<usize>,
    /// …lessons from this folder, reloaded when a file changes (default: the built-in ones)…
    #[arg(long)]
    lessons: Option<String>,
    /// …opening this lesson (an id from `shlab lessons`).
    #[arg(long)]
    lesson: Option<String>,
    #[command(subcommand)]
    command: Option<Command>,
}

/// `--layout`: auto, or a layout by its name (probe::Layout owns the names).
fn parse_layout_choice(name: &str) -> Result<LayoutChoice, String> {
    if name == "auto" { Ok(LayoutChoice::Auto) } else { parse_layout(name).map(LayoutChoice::Forced) }
}

fn parse_layout(name: &str) -> Result<Layout, String> {
    Layout::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Layout::ALL.iter().map(|l| l.name()).collect();
        format!("unknown layout '{name}' ({})", names.join(", "))
    })
}

#[derive(Clone, Copy, Debug, PartialEq, ValueEnum)]
enum Format {
    Text,
    Json,
    Wgsl,
    Glsl,
}

#[derive(clap::Args, Debug)]
struct ProbeArgs {
    /// Probe file (.exr, .hdr, .png, .jpg); a path with `{face}` reads six
    /// face files (px nx py ny pz nz).
    probe: String,
    /// Image layout: auto (guessed from the aspect ratio), equirect, angular,
    /// mirrorball, hcross or vcross.
    #[arg(long, default_value = "auto", value_parser = parse_layout_choice)]
    layout: LayoutChoice,
}

#[derive(clap::Args, Debug)]
struct WindowArgs {
    /// Window applied to band l: none, hann, lanczos, sinc4, or auto (the
    /// largest sinc4 cutoff that keeps irradiance non-negative).
    #[arg(long, default_value = "none", value_parser = parse_window)]
    window: sh::WindowKind,
    /// Window cutoff in bands (weights reach 0 at l = cutoff); default order+1.
    #[arg(long)]
    cutoff: Option<f64>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print the SH coefficients of a probe (and the 4×4 matrices M for order ≥ 2).
    Sh {
        #[command(flatten)]
        probe: ProbeArgs,
        /// Highest band L (prints (L+1)² coefficients).
        #[arg(long)]
        order: usize,
        #[command(flatten)]
        window: WindowArgs,
        /// Print irradiance coefficients E_lm = Â_l w_l L_lm instead of radiance L_lm.
        #[arg(long)]
        irradiance: bool,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
    /// Error and cost of SH irradiance for each order 0..=N against brute force.
    Error {
        #[command(flatten)]
        probe: ProbeArgs,
        #[arg(long)]
        max_order: usize,
        #[command(flatten)]
        window: WindowArgs,
        /// Grid of normals for the comparison, WxH (equirect).
        #[arg(long, default_value = "64x32")]
        grid: String,
        /// Brute force on a probe area-downsampled to at most this many texels.
        #[arg(long)]
        exact_max_texels: Option<usize>,
        #[arg(long)]
        json: bool,
    },
    /// Write the irradiance environment map of a probe (SH of an order, or exact).
    Irradiance {
        #[command(flatten)]
        probe: ProbeArgs,
        #[arg(long, conflicts_with = "exact", required_unless_present = "exact")]
        order: Option<usize>,
        /// Brute force instead of SH.
        #[arg(long)]
        exact: bool,
        #[command(flatten)]
        window: WindowArgs,
        /// Output size WxH (equirect).
        #[arg(long, default_value = "128x64")]
        size: String,
        /// .exr or .hdr (irradiance in W/m²) or .png (E/π, the colour of a white Lambertian surface).
        #[arg(long)]
        out: String,
    },
    /// Render the scene offscreen to a PNG (works headless, e.g. on lavapipe).
    Render {
        /// Probe file; the embedded default probe when left out.
        #[arg(long)]
        probe: Option<String>,
        #[arg(long, default_value = "auto", value_parser = parse_layout_choice)]
        layout: LayoutChoice,
        #[arg(long, default_value = "sphere")]
        mesh: String,
        /// Comma-separated: ambient,diffuse,specular,blinn,sh,exact,error,reflection,bump,background.
        #[arg(long, default_value = "ambient,diffuse,specular")]
        effects: String,
        #[arg(long, default_value_t = 2)]
        order: usize,
        #[command(flatten)]
        window: WindowArgs,
        #[arg(long, default_value = "256x256")]
        size: String,
        /// Camera yaw and pitch in degrees (yaw 0 looks along −Z).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        yaw: f32,
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        pitch: f32,
        /// Linear exposure; by default 0.6 / mean radiance of the probe for
        /// image-based effects (sh, exact, reflection, background), else 1.
        #[arg(long)]
        exposure: Option<f32>,
        #[arg(long)]
        out: String,
    },
    /// List the lessons (id and title), or validate a folder of lesson files.
    Lessons {
        /// Validate the lesson files in this folder instead of listing the built-in ones.
        #[arg(long)]
        check: Option<String>,
    },
    /// Resample a probe into another layout.
    Convert {
        #[command(flatten)]
        probe: ProbeArgs,
        /// equirect, angular, mirrorball, hcross or vcross.
        #[arg(long, value_parser = parse_layout)]
        to: Layout,
        /// Resolution: equirect 2N×N, angular/mirrorball N×N, crosses with N×N faces.
        #[arg(long)]
        size: usize,
        #[arg(long)]
        out: String,
    },
}

/// Largest order the CLI accepts: the basis is stable well beyond, but the
/// printouts and brute-force comparisons stop being useful.
const MAX_ORDER: usize = 256;

pub fn run() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(command) => execute(command),
        None => open_app(cli.probe, cli.effects, cli.mesh, cli.order, cli.lessons, cli.lesson),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("shlab: {message}");
            ExitCode::FAILURE
        }
    }
}

fn open_app(
    probe: Option<String>,
    effects: Option<String>,
    mesh: Option<String>,
    order: Option<usize>,
    lessons: Option<String>,
    lesson: Option<String>,
) -> Result<(), String> {
    if let Some(dir) = &lessons {
        // Say what is wrong before opening a window on broken lessons.
        shlab::lesson::load_dir(std::path::Path::new(dir))
            .map_err(|errors| errors.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("\n"))?;
    }
    let probe = match probe {
        Some(path) => Some(shlab::lab::ProbeState::new(load(&ProbeArgs { probe: path, layout: LayoutChoice::Auto })?)),
        None => None,
    };
    let effects = effects.map(|e| shlab::scene::Effects::parse(&e)).transpose()?;
    let mesh = mesh
        .map(|m| {
            shlab::scene::MeshKind::from_name(&m)
                .ok_or_else(|| format!("unknown mesh '{m}' (sphere, torus, plane, teapot)"))
        })
        .transpose()?;
    shlab::app::run_native(shlab::app::AppStart {
        probe,
        effects,
        mesh,
        order,
        lesson,
        lessons_dir: lessons.map(std::path::PathBuf::from),
        ..Default::default()
    })
}

fn load(args: &ProbeArgs) -> Result<Probe, String> {
    let probe = Probe::load(&args.probe, args.layout).map_err(|e| e.to_string())?;
    for w in probe.report.warnings(&args.probe) {
        eprintln!("warning: {w}");
    }
    Ok(probe)
}

fn check_order(order: usize) -> Result<(), String> {
    if order > MAX_ORDER { Err(format!("order {order} is above the supported maximum of {MAX_ORDER}")) } else { Ok(()) }
}

fn window_for(args: &WindowArgs, radiance: &sh::Coefficients, order: usize) -> Result<sh::Window, String> {
    if let Some(cutoff) = args.cutoff
        && !(cutoff.is_finite() && cutoff > 0.0)
    {
        return Err(format!("--cutoff must be a positive number, got {cutoff}"));
    }
    Ok(args.window.resolve(radiance, order, args.cutoff))
}

fn parse_window(name: &str) -> Result<sh::WindowKind, String> {
    sh::WindowKind::from_name(name).ok_or_else(|| format!("unknown window '{name}' ({})", sh::WindowKind::names()))
}

fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("size '{s}' is not WxH with positive integers (e.g. 64x32)");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h) = (w.trim().parse::<usize>().map_err(|_| bad())?, h.trim().parse::<usize>().map_err(|_| bad())?);
    if w == 0 || h == 0 || w > 16384 || h > 16384 {
        return Err(bad());
    }
    Ok((w, h))
}

fn execute(command: Command) -> Result<(), String> {
    match command {
        Command::Sh { probe, order, window, irradiance, format } => {
            check_order(order)?;
            let p = load(&probe)?;
            let start = Instant::now();
            let radiance = project::project(&p, order);
            let seconds = start.elapsed().as_secs_f64();
            let w = window_for(&window, &radiance, order)?;
            let windowed = sh::windowed(&radiance, order, &w);
            let coefficients =
                if irradiance { sh::irradiance_coefficients(&radiance, order, &w) } else { windowed.clone() };
            let matrices = sh::irradiance_matrices(&windowed);
            print_sh(&probe.probe, &p, order, &w, irradiance, &coefficients, matrices.as_ref(), seconds, format);
            Ok(())
        }
        Command::Error { probe, max_order, window, grid, exact_max_texels, json } => {
            check_order(max_order)?;
            let (gw, gh) = parse_size(&grid)?;
            let p = load(&probe)?;
            let exact_probe = match exact_max_texels {
                Some(max) => {
                    let f = p.downsample_factor_for(max);
                    let d = p.downsample(f);
                    if f > 1 {
                        eprintln!(
                            "brute force on the probe downsampled {f}× to {}×{} (area averaging)",
                            d.width(),
                            d.height()
                        );
                    }
                    d
                }
                None => p.clone(),
            };
            let start = Instant::now();
            let exact = reference::exact_irradiance(&exact_probe, gw, gh, &progress_printer("exact irradiance"));
            let exact_seconds = start.elapsed().as_secs_f64();
            let mut rows = Vec::new();
            for order in 0..=max_order {
                let t = Instant::now();
                let radiance = project::project(&p, order);
                let project_seconds = t.elapsed().as_secs_f64();
                let w = window_for(&window, &radiance, order)?;
                let t = Instant::now();
                let (_, metrics) = reference::sh_error(&radiance, order, &w, &exact);
                let eval_seconds = t.elapsed().as_secs_f64();
                rows.push(ErrorRow { order, window: w.name(), metrics, project_seconds, eval_seconds });
            }
            print_error(
                &probe.probe,
                &p,
                (gw, gh),
                exact_seconds,
                exact_probe.width() * exact_probe.height(),
                &rows,
                json,
            );
            Ok(())
        }
        Command::Irradiance { probe, order, exact, window, size, out } => {
            let (w, h) = parse_size(&size)?;
            let p = load(&probe)?;
            let start = Instant::now();
            let map = if exact {
                reference::exact_irradiance(&p, w, h, &progress_printer("exact irradiance"))
            } else {
                let order = order.unwrap_or(2);
                check_order(order)?;
                let radiance = project::project(&p, order);
                let win = window_for(&window, &radiance, order)?;
                reference::sh_irradiance(&sh::irradiance_coefficients(&radiance, order, &win), w, h)
            };
            write_image(&out, w, h, &map.to_f32(), 1.0 / std::f32::consts::PI).map_err(|e| e.to_string())?;
            eprintln!("wrote {out} ({w}×{h}, {:.3} s)", start.elapsed().as_secs_f64());
            Ok(())
        }
        Command::Render { probe, layout, mesh, effects, order, window, size, yaw, pitch, exposure, out } => {
            let (w, h) = parse_size(&size)?;
            if w > 4096 || h > 4096 {
                return Err(format!("--size {size}: at most 4096×4096"));
            }
            let mut scene = shlab::scene::Scene {
                effects: shlab::scene::Effects::parse(&effects)?,
                mesh: shlab::scene::MeshKind::from_name(&mesh)
                    .ok_or_else(|| format!("unknown mesh '{mesh}' (sphere, torus, plane, teapot)"))?,
                order: order.min(shlab::scene::MAX_ORDER),
                ..Default::default()
            };
            scene.camera.yaw = yaw.to_radians();
            scene.camera.pitch = pitch.to_radians();
            let p = match &probe {
                Some(path) => load(&ProbeArgs { probe: path.clone(), layout })?,
                None => shlab::assets::default_probe(),
            };
            let start = Instant::now();
            let radiance = project::project(&p, scene.order);
            scene.window = window_for(&window, &radiance, scene.order)?;
            let image_based = shlab::scene::Effects::SH_IRRADIANCE
                | shlab::scene::Effects::EXACT_IRRADIANCE
                | shlab::scene::Effects::ENVIRONMENT;
            scene.exposure = exposure.unwrap_or(if scene.effects.intersects(image_based) {
                shlab::lab::auto_exposure(&radiance)
            } else {
                1.0
            });
            let image = shlab::lab::render_offscreen(&scene, p, w as u32, h as u32)?;
            image::save_buffer(&out, &image, w as u32, h as u32, image::ExtendedColorType::Rgba8)
                .map_err(|e| format!("{out}: cannot write: {e}"))?;
            eprintln!("wrote {out} ({w}×{h}, effects {}, {:.2} s)", scene.effects, start.elapsed().as_secs_f64());
            Ok(())
        }
        Command::Lessons { check } => {
            let lessons = match &check {
                Some(dir) => shlab::lesson::load_dir(std::path::Path::new(dir)),
                None => shlab::lesson::embedded(),
            };
            match lessons {
                Ok(lessons) => {
                    for (i, l) in lessons.iter().enumerate() {
                        println!("{:>2}  {:<24} {}", i + 1, l.id, l.title);
                    }
                    if let Some(dir) = check {
                        eprintln!("{dir}: {} lesson(s), all valid", lessons.len());
                    }
                    Ok(())
                }
                Err(errors) => Err(errors.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("\n")),
            }
        }
        Command::Convert { probe, to, size, out } => {
            if size == 0 || size > 8192 {
                return Err(format!("--size {size} must be between 1 and 8192"));
            }
            let p = load(&probe)?;
            let layout = to;
            let r = p.resample(layout, size);
            write_image(&out, r.width(), r.height(), &r.pixels, 1.0).map_err(|e| e.to_string())?;
            eprintln!("wrote {out} ({} {}×{})", layout.name(), r.width(), r.height());
            Ok(())
        }
    }
}

/// Prints progress to stderr in 10% steps.
fn progress_printer(what: &'static str) -> impl Fn(f64) + Sync {
    use std::io::IsTerminal;
    let tty = std::io::stderr().is_terminal();
    let last = std::sync::atomic::AtomicUsize::new(0);
    move |f: f64| {
        let step = (f * 10.0).floor() as usize;
        if tty && last.fetch_max(step, std::sync::atomic::Ordering::Relaxed) < step {
            eprint!("\r{what}: {:3}%", step * 10);
            if step == 10 {
                eprintln!();
            }
        }
    }
}

struct ErrorRow {
    order: usize,
    window: String,
    metrics: ErrorMetrics,
    project_seconds: f64,
    eval_seconds: f64,
}

fn print_sh(
    path: &str,
    p: &Probe,
    order: usize,
    window: &sh::Window,
    irradiance: bool,
    coefficients: &[[f64; 3]],
    matrices: Option<&[[[f64; 4]; 4]; 3]>,
    seconds: f64,
    format: Format,
) {
    let kind = if irradiance { "irradiance" } else { "radiance" };
    match format {
        Format::Json => {
            let mut value = serde_json::json!({
                "probe": path,
                "layout": p.layout().name(),
                "width": p.width(),
                "height": p.height(),
                "order": order,
                "window": window.name(),
                "kind": kind,
                "coefficients": coefficients,
                "seconds": seconds,
                "weights": "exact texel solid angle",
            });
            if let Some(m) = matrices {
                value["matrices"] = serde_json::json!(m);
            }
            println!("{}", serde_json::to_string_pretty(&value).unwrap_or_default());
        }
        Format::Text => {
            println!(
                "probe {path}: {} {}×{}, order {order}, window {}",
                p.layout().name(),
                p.width(),
                p.height(),
                window.name()
            );
            println!("{kind} coefficients ({} of them, k = l(l+1)+m):", coefficients.len());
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
            println!("projection: {:.3} ms", seconds * 1e3);
        }
        Format::Wgsl | Format::Glsl => {
            let language =
                if format == Format::Wgsl { shlab::export::Language::Wgsl } else { shlab::export::Language::Glsl };
            let header = format!("SH Lab: {kind} coefficients of {path}, order {order}, window {}", window.name());
            print!("{}", shlab::export::shader_constants(language, &header, kind, coefficients, matrices));
        }
    }
}

fn print_error(
    path: &str,
    p: &Probe,
    grid: (usize, usize),
    exact_seconds: f64,
    exact_texels: usize,
    rows: &[ErrorRow],
    json: bool,
) {
    if json {
        let orders: Vec<serde_json::Value> = rows
            .iter()
            .map(|r| {
                serde_json::json!({
                    "order": r.order,
                    "window": r.window,
                    "nrms": r.metrics.nrms,
                    "max_rel": r.metrics.max_rel,
                    "min_irradiance": r.metrics.min_irradiance,
                    "project_seconds": r.project_seconds,
                    "eval_seconds": r.eval_seconds,
                })
            })
            .collect();
        let value = serde_json::json!({
            "probe": path,
            "layout": p.layout().name(),
            "width": p.width(),
            "height": p.height(),
            "grid": [grid.0, grid.1],
            "exact_texels": exact_texels,
            "exact_seconds": exact_seconds,
            "orders": orders,
        });
        println!("{}", serde_json::to_string_pretty(&value).unwrap_or_default());
        return;
    }
    println!("probe {path}: {} {}×{}; normals {}×{}", p.layout().name(), p.width(), p.height(), grid.0, grid.1);
    println!(
        "exact irradiance (brute force, {exact_texels} texels × {} normals): {:.3} s",
        grid.0 * grid.1,
        exact_seconds
    );
    println!(
        "{:>5} {:>6} {:>14} {:>9} {:>9} {:>13} {:>11} {:>10}",
        "order", "coeffs", "window", "nrms %", "max rel %", "min E (mean)", "project ms", "eval ms"
    );
    for r in rows {
        println!(
            "{:>5} {:>6} {:>14} {:>9.3} {:>9.3} {:>13.4e} {:>11.3} {:>10.3}",
            r.order,
            sh::coefficient_count(r.order),
            r.window,
            r.metrics.nrms[3] * 100.0,
            r.metrics.max_rel[3] * 100.0,
            r.metrics.min_irradiance[3],
            r.project_seconds * 1e3,
            r.eval_seconds * 1e3
        );
    }
    println!("nrms and max rel are for the mean of R, G, B; --json gives each channel.");
}
