//! `shlab bench`: what accuracy costs in time on this machine, as one
//! Markdown table per topic (or `--json`): projection per path, order, size
//! and thread count; the exact irradiance by brute force and by the tile
//! hierarchy; frame time of the minimal and the full effects key on the
//! current adapter; decode time per format. Every figure comes with a ratio
//! against a baseline measured in the same run, so the tables compare
//! machines fairly. `--quick` runs the same code on small inputs in seconds.

use shlab::model::{ProbeState, Timer};
use shlab::probe::{LayoutChoice, Probe, write_image};
use shlab::project::{self, RowTransform};
use shlab::reference::{self, IrradianceHierarchy};
use shlab::render::upload::prepare;
use shlab::scene::{Effects, Scene};
use std::fmt::Write as _;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Small inputs and one repetition: the same code paths in seconds.
    #[arg(long)]
    quick: bool,
    /// Print JSON instead of Markdown.
    #[arg(long)]
    json: bool,
    /// Only these tables, comma-separated: projection, transforms, exact,
    /// frames, decode (default: all).
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
}

/// The tables `--only` may name, in the order they print.
const TOPICS: [&str; 5] = ["projection", "transforms", "exact", "frames", "decode"];

/// What one run measures: sizes, orders, repetitions.
struct Plan {
    sizes: Vec<(usize, usize)>,
    orders: Vec<usize>,
    /// Keep repeating a measurement until it has run this long (best run kept).
    min_seconds: f64,
    /// The generic path is skipped above this many S·(L+1)² (seconds per call).
    generic_work_limit: usize,
    /// Probe and grid of normals of the exact-irradiance comparison.
    exact_probe: (usize, usize),
    exact_grid: (usize, usize),
    /// Normals the brute force is timed on (then scaled to the grid).
    brute_normals: usize,
    frames: usize,
    decode_size: (usize, usize),
}

impl Plan {
    fn new(quick: bool) -> Plan {
        if quick {
            Plan {
                sizes: vec![(128, 64), (256, 128)],
                orders: vec![0, 2, 8],
                min_seconds: 0.0,
                generic_work_limit: 5_000_000,
                exact_probe: (256, 128),
                exact_grid: (32, 16),
                brute_normals: 16,
                frames: 2,
                decode_size: (128, 64),
            }
        } else {
            Plan {
                sizes: vec![(512, 256), (1024, 512), (2048, 1024), (4096, 2048)],
                orders: vec![0, 1, 2, 4, 8, 16, 32],
                min_seconds: 0.2,
                generic_work_limit: 250_000_000,
                exact_probe: (2048, 1024),
                exact_grid: (256, 128),
                brute_normals: 96,
                frames: 60,
                decode_size: (2048, 1024),
            }
        }
    }
}

/// Best time of repeated calls (at least one, until `min_seconds` passed).
fn best_seconds(min_seconds: f64, mut f: impl FnMut()) -> f64 {
    let total = Timer::start();
    let mut best = f64::INFINITY;
    loop {
        let t = Timer::start();
        f();
        best = best.min(t.seconds());
        if total.seconds() >= min_seconds {
            return best;
        }
    }
}

/// Runs `f` on a pool of `threads` threads (rayon), or on the global pool
/// (all threads, `RAYON_NUM_THREADS` honoured) when `threads` is None.
fn on_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T, String> {
    match threads {
        None => Ok(f()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().map_err(|e| e.to_string())?;
            Ok(pool.install(f))
        }
    }
}

/// Largest |a − b| over all coefficients, relative to the largest |b|.
fn coefficient_difference(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    let scale = b.iter().flat_map(|v| v.iter()).fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    a.iter().zip(b).flat_map(|(x, y)| (0..3).map(move |ch| (x[ch] - y[ch]).abs())).fold(0.0f64, f64::max) / scale
}

fn ms(seconds: f64) -> String {
    if seconds.is_finite() { format!("{:.3}", seconds * 1e3) } else { "—".into() }
}

fn mpix(texels: usize, seconds: f64) -> f64 {
    texels as f64 / seconds / 1e6
}

pub fn run(args: Args) -> Result<(), String> {
    let plan = Plan::new(args.quick);
    let all_threads = rayon::current_num_threads();
    let mut md = String::new();
    let mut json = serde_json::Map::new();
    let machine = machine_description(all_threads);
    let _ = writeln!(md, "# shlab bench{}\n\n{machine}\n", if args.quick { " --quick" } else { "" });
    json.insert("machine".into(), machine.into());
    json.insert("quick".into(), args.quick.into());

    if let Some(bad) = args.only.iter().find(|t| !TOPICS.contains(&t.as_str())) {
        return Err(format!("--only: unknown table {bad:?} (one of {})", TOPICS.join(", ")));
    }
    let wanted = |topic: &str| args.only.is_empty() || args.only.iter().any(|t| t == topic);
    if wanted("projection") {
        projection(&plan, all_threads, &mut md, &mut json)?;
    }
    if wanted("transforms") {
        row_transforms(&plan, &mut md, &mut json)?;
    }
    if wanted("exact") {
        exact(&plan, &mut md, &mut json)?;
    }
    if wanted("frames") {
        frames(&plan, &mut md, &mut json);
    }
    if wanted("decode") {
        decode(&plan, &mut md, &mut json)?;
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

/// Projection: generic f64, separable f64 and separable f32 SIMD per size,
/// order and thread count; ratios against separable f64 in the same run.
fn projection(
    plan: &Plan,
    all_threads: usize,
    md: &mut String,
    json: &mut serde_json::Map<String, serde_json::Value>,
) -> Result<(), String> {
    let _ = writeln!(
        md,
        "## Projection (ms, best of repeated runs; speed-up = separable f64 time ÷ this path's)\n\n\
         | size | L | threads | generic f64 | separable f64 | f32 SIMD | f32 Mpix/s | f32 speed-up | generic speed-up | f32 vs f64 (max rel.) |\n\
         |---|---|---|---|---|---|---|---|---|---|"
    );
    let mut rows = Vec::new();
    let thread_counts: Vec<Option<usize>> = if all_threads > 1 { vec![Some(1), None] } else { vec![Some(1)] };
    for &(w, h) in &plan.sizes {
        let probe = Probe::seeded_sky(w, h);
        for &order in &plan.orders {
            let reference = project::project_separable(&probe, order);
            let f32_result = project::project_separable_f32(&probe, order);
            let agreement = coefficient_difference(&f32_result, &reference);
            for &threads in &thread_counts {
                let (generic, separable, fast) = on_threads(threads, || {
                    let generic = if w * h * (order + 1) * (order + 1) <= plan.generic_work_limit {
                        best_seconds(plan.min_seconds, || {
                            std::hint::black_box(project::project_generic(&probe, order));
                        })
                    } else {
                        f64::NAN
                    };
                    let separable = best_seconds(plan.min_seconds, || {
                        std::hint::black_box(project::project_separable(&probe, order));
                    });
                    let fast = best_seconds(plan.min_seconds, || {
                        std::hint::black_box(project::project_separable_f32(&probe, order));
                    });
                    (generic, separable, fast)
                })?;
                let n = threads.unwrap_or(all_threads);
                let _ = writeln!(
                    md,
                    "| {w}×{h} | {order} | {n} | {} | {} | {} | {:.0} | {:.2}× | {} | {agreement:.1e} |",
                    ms(generic),
                    ms(separable),
                    ms(fast),
                    mpix(w * h, fast),
                    separable / fast,
                    if generic.is_finite() { format!("{:.3}×", separable / generic) } else { "—".into() },
                );
                rows.push(serde_json::json!({
                    "width": w, "height": h, "order": order, "threads": n,
                    "generic_f64_seconds": generic.is_finite().then_some(generic),
                    "separable_f64_seconds": separable,
                    "separable_f32_seconds": fast,
                    "separable_f32_mpix_per_second": mpix(w * h, fast),
                    "f32_speedup_over_separable_f64": separable / fast,
                    "f32_max_relative_difference": agreement,
                }));
            }
        }
    }
    md.push('\n');
    json.insert("projection".into(), rows.into());
    // The GPU rows, where an adapter with compute exists (render::compute).
    match shlab::render::compute::bench_rows(&plan.sizes, &plan.orders, plan.min_seconds, plan.generic_work_limit) {
        Ok((text, gpu)) => {
            md.push_str(&text);
            json.insert("gpu_projection".into(), gpu.into());
        }
        Err(e) => md.push_str(&format!("GPU projection: {e}\n\n")),
    }
    Ok(())
}

/// The per-row transform of the f32 path: folded DFT against real FFT, one
/// thread, on the largest size: where the FFT starts to pay.
fn row_transforms(
    plan: &Plan,
    md: &mut String,
    json: &mut serde_json::Map<String, serde_json::Value>,
) -> Result<(), String> {
    let &(w, _) = plan.sizes.iter().max_by_key(|(w, _)| *w).ok_or("no sizes")?;
    let w = w.min(2048);
    let h = w / 2;
    let probe = Probe::seeded_sky(w, h);
    let orders: Vec<usize> = if plan.orders.len() > 3 { vec![8, 16, 32, 48, 64, 96, 128] } else { vec![8, 32] };
    let _ = writeln!(
        md,
        "## Row transform of the f32 path ({w}×{h}, 1 thread; ratio = DFT ÷ FFT, above 1 the FFT is faster; \
         the f32 path switches at L = {})\n\n| L | folded DFT | real FFT | DFT ÷ FFT |\n|---|---|---|---|",
        project::FFT_FROM_ORDER
    );
    let mut rows = Vec::new();
    for order in orders {
        let (dft, fft) = on_threads(Some(1), || {
            let dft = best_seconds(plan.min_seconds, || {
                std::hint::black_box(project::project_separable_f32_with(&probe, order, RowTransform::Dft));
            });
            let fft = best_seconds(plan.min_seconds, || {
                std::hint::black_box(project::project_separable_f32_with(&probe, order, RowTransform::Fft));
            });
            (dft, fft)
        })?;
        let _ = writeln!(md, "| {order} | {} | {} | {:.2} |", ms(dft), ms(fft), dft / fft);
        rows.push(serde_json::json!({"order": order, "dft_seconds": dft, "fft_seconds": fft}));
    }
    md.push('\n');
    json.insert("row_transform".into(), rows.into());
    Ok(())
}

/// Exact irradiance: the plain brute force (timed on a subset of normals,
/// scaled to the grid) against the tile hierarchy, and their difference.
fn exact(plan: &Plan, md: &mut String, json: &mut serde_json::Map<String, serde_json::Value>) -> Result<(), String> {
    let (pw, ph) = plan.exact_probe;
    let (gw, gh) = plan.exact_grid;
    let probe = Probe::seeded_sky(pw, ph);
    let build = Timer::start();
    let hierarchy = IrradianceHierarchy::new(&probe);
    let build_seconds = build.seconds();
    let map_timer = Timer::start();
    let map = reference::hierarchy_irradiance(&hierarchy, gw, gh, &|_| {});
    let map_seconds = map_timer.seconds();
    // The same sum ring by ring (what an arbitrary grid, the browser's
    // stepped job and single normals use): the whole-grid path's baseline.
    let rings_timer = Timer::start();
    let rings = parallel_rings(&hierarchy, gw, gh);
    let rings_seconds = rings_timer.seconds();
    let mut rings_vs_grid = 0.0f64;
    for (a, b) in rings.iter().zip(&map.values) {
        for ch in 0..3 {
            rings_vs_grid = rings_vs_grid.max((a[ch] - b[ch]).abs() / b[ch].abs().max(1e-300));
        }
    }
    // The brute force on normals spread over the grid.
    let step = (gw * gh / plan.brute_normals).max(1);
    let cells: Vec<usize> = (0..gw * gh).step_by(step).collect();
    let normals: Vec<[f64; 3]> = cells.iter().map(|&k| reference::grid_normal(gw, gh, k / gw, k % gw)).collect();
    let brute_timer = Timer::start();
    let brute = reference::brute_force_at(&probe, &normals);
    let brute_seconds_subset = brute_timer.seconds();
    let brute_seconds = brute_seconds_subset * (gw * gh) as f64 / cells.len() as f64;
    let mut worst = 0.0f64;
    for (&k, b) in cells.iter().zip(&brute) {
        for ch in 0..3 {
            worst = worst.max((map.values[k][ch] - b[ch]).abs() / b[ch].max(1e-300));
        }
    }
    let pairs = (hierarchy.texel_count() * gw * gh) as f64;
    let (method, rings_method) = match hierarchy {
        IrradianceHierarchy::Rows(_) => {
            ("row arcs, whole grid (texel rows outside, a ring's normals vectorised)", "row arcs, ring by ring")
        }
        IrradianceHierarchy::Tiles(_) => ("tile hierarchy", "tile hierarchy, ring by ring"),
    };
    let hierarchy_seconds = build_seconds + map_seconds;
    let rings_total = build_seconds + rings_seconds;
    let _ = writeln!(
        md,
        "## Exact irradiance ({pw}×{ph} probe, {gw}×{gh} normals, all threads)\n\n\
         | method | seconds | texel·normal pairs/s | speed-up | max relative difference |\n|---|---|---|---|---|\n\
         | brute force O(S·T) (timed on {} normals, scaled) | {:.3} | {:.3e} | 1× | — |\n\
         | {rings_method} (build {:.3} s + map {:.3} s) | {:.3} | {:.3e} (equivalent) | {:.0}× | {rings_vs_grid:.1e} (vs the whole grid) |\n\
         | {method} (build {:.3} s + map {:.3} s) | {:.3} | {:.3e} (equivalent) | {:.0}× | {worst:.1e} |\n",
        cells.len(),
        brute_seconds,
        pairs / brute_seconds,
        build_seconds,
        rings_seconds,
        rings_total,
        pairs / rings_total,
        brute_seconds / rings_total,
        build_seconds,
        map_seconds,
        hierarchy_seconds,
        pairs / hierarchy_seconds,
        brute_seconds / hierarchy_seconds,
    );
    json.insert(
        "exact".into(),
        serde_json::json!({
            "probe": [pw, ph], "grid": [gw, gh], "texels": hierarchy.texel_count(),
            "brute_force_seconds": brute_seconds, "brute_force_normals_timed": cells.len(),
            "hierarchy_build_seconds": build_seconds, "hierarchy_map_seconds": map_seconds,
            "speedup": brute_seconds / hierarchy_seconds, "max_relative_difference": worst,
            "ring_by_ring_map_seconds": rings_seconds, "ring_by_ring_vs_grid": rings_vs_grid,
        }),
    );
    Ok(())
}

/// The exact map ring by ring (rings in parallel), without the whole-grid path.
fn parallel_rings(hierarchy: &IrradianceHierarchy, width: usize, height: usize) -> Vec<[f64; 3]> {
    shlab::parallel::map(height, |row| hierarchy.irradiance_grid_row(width, height, row)).concat()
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
                let _ = writeln!(md, "| {key} | {} | {:.2}× |", ms(*seconds), seconds / base);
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
    let (device, queue, info) = shlab::render::headless_device().map_err(|e| e.to_string())?;
    let adapter = format!("{} ({:?})", info.name, info.backend);
    let mut renderer = shlab::render::Renderer::new(device, queue);
    let mut state = ProbeState::new(shlab::assets::default_probe());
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

/// Decode time per format of one probe written in each, against the
/// Radiance `.hdr` decode.
fn decode(plan: &Plan, md: &mut String, json: &mut serde_json::Map<String, serde_json::Value>) -> Result<(), String> {
    let (w, h) = plan.decode_size;
    let probe = Probe::seeded_sky(w, h);
    let dir = std::env::temp_dir().join(format!("shlab-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut rows = Vec::new();
    for ext in ["hdr", "exr", "png"] {
        let path = dir.join(format!("probe.{ext}"));
        let path_str = path.to_string_lossy().to_string();
        write_image(&path_str, w, h, &probe.pixels, 1.0 / 4.0).map_err(|e| e.to_string())?;
        let bytes = std::fs::read(&path).map_err(|e| format!("{path_str}: {e}"))?;
        let seconds = best_seconds(plan.min_seconds, || {
            std::hint::black_box(Probe::decode(&path_str, &bytes, LayoutChoice::Auto).ok());
        });
        rows.push((ext, bytes.len(), seconds));
    }
    let _ = std::fs::remove_dir_all(&dir);
    let base = rows[0].2;
    let _ = writeln!(
        md,
        "## Decode ({w}×{h} probe from memory, all threads)\n\n| format | bytes | ms | Mpix/s | ÷ .hdr |\n|---|---|---|---|---|"
    );
    for (ext, bytes, seconds) in &rows {
        let _ = writeln!(
            md,
            "| .{ext} | {bytes} | {} | {:.0} | {:.2}× |",
            ms(*seconds),
            mpix(w * h, *seconds),
            seconds / base
        );
    }
    md.push('\n');
    let list: Vec<_> =
        rows.iter().map(|(e, b, s)| serde_json::json!({"format": e, "bytes": b, "seconds": s})).collect();
    json.insert("decode".into(), list.into());
    Ok(())
}
