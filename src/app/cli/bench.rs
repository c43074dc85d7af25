//! `shlab bench`: what accuracy costs in time on this machine, as one
//! Markdown table per topic (or `--json`): projection per path, order, size
//! and thread count; the exact irradiance by brute force and by the tile
//! hierarchy; frame time of the minimal and the full effects key on the
//! current adapter; decode time per format. Every figure comes with a ratio
//! against a baseline measured in the same run, so the tables compare
//! machines fairly. `--quick` runs the same code on small inputs in seconds;
//! `--web` on the browser's `?bench` page's sizes (run it with
//! `RAYON_NUM_THREADS=1` to compare with wasm, which has one thread).
//!
//! The timing and the tables are the library's ([`shlab_core::bench`], shared
//! with the browser); this file parses the flags and adds what needs the
//! native machine: the GPU rows, the frame times and the files decoded.

use shlab_core::bench::{self, Plan};
use shlab_core::model::ProbeState;
use shlab_core::platform::Timer;
use shlab_core::probe::{Probe, write_image};
use shlab_core::project;
use shlab_core::scene::{Effects, Scene};
use shlab_render::upload::prepare;
use std::fmt::Write as _;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Small inputs and one repetition: the same code paths in seconds.
    #[arg(long)]
    quick: bool,
    /// The browser's `?bench` sizes (projection at 512×256 and 2048×1024,
    /// orders 2, 8, 16; exact map of a 1024×512 probe; decode of the
    /// bundled probe), to compare with the wasm figures.
    #[arg(long, conflicts_with = "quick")]
    web: bool,
    /// Print JSON instead of Markdown.
    #[arg(long)]
    json: bool,
    /// Only these tables, comma-separated: projection, transforms, exact, represent,
    /// frames, decode (default: all).
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
}

/// The tables `--only` may name, in the order they print.
const TOPICS: [&str; 6] = ["projection", "transforms", "exact", "represent", "frames", "decode"];

pub fn run(args: Args) -> Result<(), String> {
    let plan = if args.web { Plan::web() } else { Plan::new(args.quick) };
    let all_threads = rayon::current_num_threads();
    let mut md = String::new();
    let mut json = serde_json::Map::new();
    let machine = machine_description(all_threads);
    let flag = if args.quick {
        " --quick"
    } else if args.web {
        " --web"
    } else {
        ""
    };
    let _ = writeln!(md, "# shlab bench{flag}\n\n{machine}\n");
    json.insert("machine".into(), machine.into());
    json.insert("quick".into(), args.quick.into());

    if let Some(bad) = args.only.iter().find(|t| !TOPICS.contains(&t.as_str())) {
        return Err(format!("--only: unknown table {bad:?} (one of {})", TOPICS.join(", ")));
    }
    let topics: &[&str] = if args.web { &bench::WEB_TOPICS } else { &TOPICS };
    let wanted =
        |topic: &str| topics.contains(&topic) && (args.only.is_empty() || args.only.iter().any(|t| t == topic));
    if wanted("projection") {
        bench::projection(&plan, all_threads, &mut md, &mut json)?;
        gpu_projection(&plan, &mut md, &mut json);
    }
    if wanted("transforms") {
        bench::row_transforms(&plan, &mut md, &mut json)?;
    }
    if wanted("exact") {
        bench::exact(&plan, &mut md, &mut json)?;
    }
    if wanted("represent") {
        bench::representations(&plan, &mut md, &mut json)?;
    }
    if wanted("frames") {
        frames(&plan, &mut md, &mut json);
    }
    if wanted("decode") {
        if args.web {
            let inputs =
                [(shlab_core::assets::DEFAULT_PROBE_NAME.to_string(), shlab_core::assets::DEFAULT_PROBE.to_vec())];
            bench::decode(&plan, "the bundled probe", &inputs, &mut md, &mut json)?;
        } else {
            let (w, h) = plan.decode_size;
            bench::decode(&plan, &format!("{w}×{h} probe"), &decode_inputs(w, h)?, &mut md, &mut json)?;
        }
    }

    if args.json {
        println!("{}", serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?);
    } else {
        print!("{md}");
    }
    Ok(())
}

fn machine_description(threads: usize) -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    format!("CPU: {cpu}; {threads} threads (rayon); SIMD: {}", project::simd_level())
}

/// The GPU rows of the projection table, where an adapter with compute
/// exists (render::compute).
fn gpu_projection(plan: &Plan, md: &mut String, json: &mut serde_json::Map<String, serde_json::Value>) {
    match shlab_render::compute::bench_rows(&plan.sizes, &plan.orders, plan.min_seconds, plan.generic_work_limit) {
        Ok((text, gpu)) => {
            md.push_str(&text);
            json.insert("gpu_projection".into(), gpu.into());
        }
        Err(e) => md.push_str(&format!("GPU projection: {e}\n\n")),
    }
}

/// Frame time of the minimal (diffuse) and the full effects key, offscreen
/// on the current adapter, against the minimal key.
fn frames(plan: &Plan, md: &mut String, json: &mut serde_json::Map<String, serde_json::Value>) {
    match frame_times(plan) {
        Ok((adapter, rows)) => {
            let _ = writeln!(
                md,
                "## Frame time ({adapter}, 512×512 offscreen, {} frames)\n\n| effects key | ms per frame | ÷ minimal |\n|---|---|---|",
                plan.frames
            );
            let base = rows.first().map(|r| r.1).unwrap_or(f64::NAN);
            for (key, seconds) in &rows {
                let _ = writeln!(md, "| {key} | {} | {:.2}× |", bench::ms(*seconds), seconds / base);
            }
            md.push('\n');
            let list: Vec<_> =
                rows.iter().map(|(k, s)| serde_json::json!({"effects": k, "seconds_per_frame": s})).collect();
            json.insert("frames".into(), serde_json::json!({"adapter": adapter, "keys": list}));
        }
        Err(e) => {
            let _ = writeln!(md, "## Frame time\n\nno adapter: {e}\n");
            json.insert("frames".into(), serde_json::json!({"error": e}));
        }
    }
}

fn frame_times(plan: &Plan) -> Result<(String, Vec<(String, f64)>), String> {
    let (device, queue, info) = shlab_render::headless_device().map_err(|e| e.to_string())?;
    let adapter = format!("{} ({:?})", info.name, info.backend);
    let mut renderer = shlab_render::Renderer::new(device, queue);
    let mut state = ProbeState::new(shlab_core::assets::default_probe());
    let minimal = Effects::parse("diffuse")?;
    let full = Effects::parse("ambient,diffuse,specular,sh,exact,error,reflection,bump,background")?;
    let (w, h) = (512u32, 512u32);
    let mut rows = Vec::new();
    for effects in [minimal, full] {
        let scene = Scene { effects, order: 8, ..Default::default() };
        prepare(&mut renderer, &scene, &mut state, &|_| {});
        // The first frame builds the pipeline; time the ones after it.
        renderer.render_to_rgba8(&scene, w, h).map_err(|e| e.to_string())?;
        let timer = Timer::start();
        for _ in 0..plan.frames {
            renderer.render_to_rgba8(&scene, w, h).map_err(|e| e.to_string())?;
        }
        rows.push((effects.to_string(), timer.seconds() / plan.frames as f64));
    }
    Ok((adapter, rows))
}

/// One probe written as `.hdr`, `.exr` and `.png` (the decode table's
/// inputs, the Radiance `.hdr` first as its baseline), read back as bytes.
fn decode_inputs(w: usize, h: usize) -> Result<Vec<(String, Vec<u8>)>, String> {
    let probe = Probe::seeded_sky(w, h);
    let dir = std::env::temp_dir().join(format!("shlab-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut inputs = Vec::new();
    for ext in ["hdr", "exr", "png"] {
        let path = dir.join(format!("probe.{ext}"));
        let path_str = path.to_string_lossy().to_string();
        write_image(&path_str, w, h, &probe.pixels, 1.0 / 4.0).map_err(|e| e.to_string())?;
        let bytes = std::fs::read(&path).map_err(|e| format!("{path_str}: {e}"))?;
        inputs.push((format!(".{ext}"), bytes));
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(inputs)
}
