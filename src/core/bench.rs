//! What accuracy costs in time, as Markdown tables (and JSON): the timing
//! and table code of `shlab bench` and of the browser's `?bench` page, so
//! both print the same rows. Projection per path, order, size and thread
//! count; the exact irradiance by brute force and by the tile hierarchy;
//! decode time per input. Every figure comes with a ratio against a
//! baseline measured in the same run, so the tables compare machines
//! fairly. Time is `web_time` ([`Timer`]: `performance.now()` in the
//! browser, rounded by it to 0.1 ms or coarser, so each row repeats until
//! [`Plan::min_seconds`] have passed). No IO and no GPU here: the CLI adds
//! the frame-time and GPU tables and writes the files it decodes.
//!
//! In wasm everything runs on the one thread there is: [`on_threads`]
//! only runs its closure.

use crate::platform::Timer;
use crate::probe::{LayoutChoice, Probe};
use crate::project::{self, RowTransform};
use crate::reference::{self, IrradianceHierarchy};
use std::fmt::Write as _;

/// What one run measures: sizes, orders, repetitions.
#[derive(Clone, Debug)]
pub struct Plan {
    pub sizes: Vec<(usize, usize)>,
    pub orders: Vec<usize>,
    /// Keep repeating a measurement until it has run this long (best run kept).
    pub min_seconds: f64,
    /// The generic path is skipped above this many S·(L+1)² (seconds per call).
    pub generic_work_limit: usize,
    /// Probe and grid of normals of the exact-irradiance comparison.
    pub exact_probe: (usize, usize),
    pub exact_grid: (usize, usize),
    /// Normals the brute force is timed on (then scaled to the grid).
    pub brute_normals: usize,
    pub frames: usize,
    pub decode_size: (usize, usize),
}

impl Plan {
    /// The full plan, or `--quick`'s small one.
    pub fn new(quick: bool) -> Plan {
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

    /// The browser's `?bench` page (one thread, smaller sizes), and
    /// `shlab bench --web` for the same rows natively: projection at
    /// 512×256 and 2048×1024 × orders 2, 8, 16; the app's exact map
    /// ([`crate::reference::EXACT_GRID`] normals) of a 1024×512 probe;
    /// decode of the bundled probe.
    pub fn web() -> Plan {
        Plan {
            sizes: vec![(512, 256), (2048, 1024)],
            orders: vec![2, 8, 16],
            min_seconds: 0.2,
            generic_work_limit: 250_000_000,
            exact_probe: (1024, 512),
            exact_grid: crate::reference::EXACT_GRID,
            brute_normals: 64,
            frames: 0,
            decode_size: (0, 0),
        }
    }
}

/// The tables the browser's `?bench` page prints, in order (no row
/// transforms: wasm has only the direct DFT; no frames or GPU rows: those
/// need the native device).
pub const WEB_TOPICS: [&str; 3] = ["projection", "exact", "decode"];

/// One `?bench` table as Markdown ([`Plan::web`]: the rows `shlab bench
/// --web` prints natively), by its name in [`WEB_TOPICS`]: the page's
/// worker runs it as a job (`model::jobs::Work::Bench`).
pub fn web_table(topic: &str) -> Result<String, String> {
    let plan = Plan::web();
    let mut md = String::new();
    let mut json = serde_json::Map::new();
    match topic {
        "projection" => projection(&plan, 1, &mut md, &mut json)?,
        "exact" => exact(&plan, &mut md, &mut json)?,
        "decode" => {
            let inputs = [(crate::assets::DEFAULT_PROBE_NAME.to_string(), crate::assets::DEFAULT_PROBE.to_vec())];
            decode(&plan, "the bundled probe", &inputs, &mut md, &mut json)?
        }
        other => return Err(format!("?bench: no table {other:?} (one of {})", WEB_TOPICS.join(", "))),
    }
    Ok(md)
}

/// Best time of repeated calls (at least one, until `min_seconds` passed).
pub fn best_seconds(min_seconds: f64, mut f: impl FnMut()) -> f64 {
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

/// Runs `f` on a pool of `threads` threads, or on all of them when None
/// ([`crate::platform::on_threads`]).
pub fn on_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T, String> {
    crate::platform::on_threads(threads, f)
}

/// Largest |a − b| over all coefficients, relative to the largest |b|.
pub fn coefficient_difference(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    let scale = b.iter().flat_map(|v| v.iter()).fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    a.iter().zip(b).flat_map(|(x, y)| (0..3).map(move |ch| (x[ch] - y[ch]).abs())).fold(0.0f64, f64::max) / scale
}

pub fn ms(seconds: f64) -> String {
    if seconds.is_finite() { format!("{:.3}", seconds * 1e3) } else { "—".into() }
}

pub fn mpix(texels: usize, seconds: f64) -> f64 {
    texels as f64 / seconds / 1e6
}

/// Projection: generic f64, separable f64 and separable f32 SIMD per size,
/// order and thread count; ratios against separable f64 in the same run.
/// (The CLI appends the GPU rows after these.)
pub fn projection(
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
                    // In u64: S·(L+1)² passes 2³² on wasm32's usize.
                    let work = (w * h) as u64 * ((order + 1) * (order + 1)) as u64;
                    let generic = if work <= plan.generic_work_limit as u64 {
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
    Ok(())
}

/// The per-row transform of the f32 path: folded DFT against real FFT, one
/// thread, on the largest size: where the FFT starts to pay.
pub fn row_transforms(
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
pub fn exact(
    plan: &Plan,
    md: &mut String,
    json: &mut serde_json::Map<String, serde_json::Value>,
) -> Result<(), String> {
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
    // In f64: S·T passes 2³² on wasm32's usize (1024×512 texels × 256×128 normals).
    let pairs = hierarchy.texel_count() as f64 * (gw * gh) as f64;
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
        "## Exact irradiance ({pw}×{ph} probe, {gw}×{gh} normals, {} thread(s))\n\n\
         | method | seconds | texel·normal pairs/s | speed-up | max relative difference |\n|---|---|---|---|---|\n\
         | brute force O(S·T) (timed on {} normals, scaled) | {:.3} | {:.3e} | 1× | — |\n\
         | {rings_method} (build {:.3} s + map {:.3} s) | {:.3} | {:.3e} (equivalent) | {:.0}× | {rings_vs_grid:.1e} (vs the whole grid) |\n\
         | {method} (build {:.3} s + map {:.3} s) | {:.3} | {:.3e} (equivalent) | {:.0}× | {worst:.1e} |\n",
        threads(),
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

/// Fitting every representation ([`crate::represent::registry`]) to one
/// probe against one exact map of it, same run: a 1024×512 probe (the
/// quick plan's smaller one) on the app's grid. The fits read the exact map
/// and an order-4 projection; both are timed apart, the projection with
/// the fits.
pub fn representations(
    plan: &Plan,
    md: &mut String,
    json: &mut serde_json::Map<String, serde_json::Value>,
) -> Result<(), String> {
    let quick = plan.exact_grid.0 < crate::reference::EXACT_GRID.0;
    let (pw, ph) = if quick { plan.exact_probe } else { (1024, 512) };
    let (gw, gh) = if quick { plan.exact_grid } else { crate::reference::EXACT_GRID };
    let probe = Probe::seeded_sky(pw, ph);
    let exact_timer = Timer::start();
    let exact = reference::exact_irradiance(&probe, gw, gh, &|_| {});
    let exact_seconds = exact_timer.seconds();
    let projection_timer = Timer::start();
    let radiance = project::project(&probe, 4);
    let projection_seconds = projection_timer.seconds();
    let input = crate::represent::FitInput { probe: &probe, radiance: &radiance, exact: &exact };
    let mut rows = Vec::new();
    for rep in crate::represent::registry() {
        let t = Timer::start();
        let fit = rep.fit(&input);
        let seconds = t.seconds();
        std::hint::black_box(fit.evaluate([0.0, 0.0, 1.0]));
        rows.push((rep.name(), seconds));
    }
    let fits: f64 = rows.iter().map(|r| r.1).sum::<f64>() + projection_seconds;
    let _ = writeln!(
        md,
        "## Representations ({pw}×{ph} probe, {gw}×{gh} normals, {} thread(s))\n\n\
         | what | ms |\n|---|---|\n| exact map (hierarchy build + map) | {} |\n| SH projection, order 4 | {} |",
        threads(),
        ms(exact_seconds),
        ms(projection_seconds),
    );
    for (name, seconds) in &rows {
        let _ = writeln!(md, "| fit {name} | {} |", ms(*seconds));
    }
    let _ = writeln!(
        md,
        "| **every fit and the projection** | **{}** ({:.2}× the exact map) |\n",
        ms(fits),
        fits / exact_seconds
    );
    json.insert(
        "representations".into(),
        serde_json::json!({
            "probe": [pw, ph], "grid": [gw, gh], "exact_seconds": exact_seconds,
            "projection_seconds": projection_seconds, "fits_seconds": fits,
            "fits_over_exact": fits / exact_seconds,
            "rows": rows.iter().map(|(n, s)| serde_json::json!({"representation": n, "fit_seconds": s})).collect::<Vec<_>>(),
        }),
    );
    Ok(())
}

/// The exact map ring by ring (rings in parallel), without the whole-grid path.
fn parallel_rings(hierarchy: &IrradianceHierarchy, width: usize, height: usize) -> Vec<[f64; 3]> {
    crate::parallel::map(height, |row| hierarchy.irradiance_grid_row(width, height, row)).concat()
}

/// Decode time of each input (a label and the bytes of a probe file, read
/// as the app reads it), against the first input's decode: `inputs` come
/// from the caller (the CLI writes one probe in each format; the browser
/// decodes the bundled probe inside the wasm).
pub fn decode(
    plan: &Plan,
    heading: &str,
    inputs: &[(String, Vec<u8>)],
    md: &mut String,
    json: &mut serde_json::Map<String, serde_json::Value>,
) -> Result<(), String> {
    let mut rows = Vec::new();
    for (label, bytes) in inputs {
        // Decoded once first: its size, and a clear error for a bad input.
        let probe = Probe::decode(label, bytes, LayoutChoice::Auto).map_err(|e| e.to_string())?;
        let texels = probe.width() * probe.height();
        let seconds = best_seconds(plan.min_seconds, || {
            std::hint::black_box(Probe::decode(label, bytes, LayoutChoice::Auto).ok());
        });
        rows.push((label, bytes.len(), texels, seconds));
    }
    let base = rows.first().map_or(f64::NAN, |r| r.3);
    let _ = writeln!(
        md,
        "## Decode ({heading}, from memory, {} thread(s))\n\n| input | bytes | ms | Mpix/s | ÷ first |\n|---|---|---|---|---|",
        threads()
    );
    for (label, bytes, texels, seconds) in &rows {
        let _ = writeln!(
            md,
            "| {label} | {bytes} | {} | {:.0} | {:.2}× |",
            ms(*seconds),
            mpix(*texels, *seconds),
            seconds / base
        );
    }
    md.push('\n');
    let list: Vec<_> =
        rows.iter().map(|(l, b, _, s)| serde_json::json!({"format": l, "bytes": b, "seconds": s})).collect();
    json.insert("decode".into(), list.into());
    Ok(())
}

/// Threads the parallel paths use: rayon's (`RAYON_NUM_THREADS` honoured)
/// natively, 1 in wasm.
pub fn threads() -> usize {
    crate::platform::threads()
}
