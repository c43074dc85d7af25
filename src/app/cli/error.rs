//! `shlab error`: error and cost of SH irradiance per order against the brute force.
//!
//! The most negative irradiance is the certified minimum of E_L over the
//! whole sphere (`sh::certify`), not the smallest value on the grid of
//! normals: a narrow negative lobe between grid normals is still found, and
//! the direction where it is reached is printed with it.

use super::{CliError, ProbeArgs, WindowArgs, check_order, load, parse_size, progress_printer, window_for};
use shlab_core::probe::Probe;
use shlab_core::reference::{self, ErrorMetrics};
use shlab_core::{project, sh};
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    probe: ProbeArgs,
    #[arg(long)]
    max_order: usize,
    #[command(flatten)]
    window: WindowArgs,
    /// Grid of normals for the comparison, WxH (equirect).
    #[arg(long, default_value = "64x32", value_parser = parse_size)]
    grid: (usize, usize),
    /// Brute force on a probe area-downsampled to at most this many texels.
    #[arg(long)]
    exact_max_texels: Option<usize>,
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let Args { probe, max_order, window, grid, exact_max_texels, json } = args;
    check_order(max_order)?;
    let (gw, gh) = grid;
    let p = load(&probe)?;
    let exact_probe = match exact_max_texels {
        Some(max) => {
            let f = p.downsample_factor_for(max);
            let d = p.downsample(f);
            if f > 1 {
                eprintln!("brute force on the probe downsampled {f}× to {}×{} (area averaging)", d.width(), d.height());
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
        let minimum = certified_minimum(&radiance, order, &w);
        rows.push(ErrorRow { order, window: w.name(), metrics, minimum, project_seconds, eval_seconds });
    }
    print_error(&probe.probe, &p, (gw, gh), exact_seconds, exact_probe.width() * exact_probe.height(), &rows, json);
    Ok(())
}

struct ErrorRow {
    order: usize,
    window: String,
    metrics: ErrorMetrics,
    minimum: Minimum,
    project_seconds: f64,
    eval_seconds: f64,
}

/// The certified minimum of E_L for R, G, B and their mean (index 3).
struct Minimum {
    value: [f64; 4],
    lower_bound: [f64; 4],
    direction: [[f64; 3]; 4],
}

fn certified_minimum(radiance: &sh::Coefficients, order: usize, window: &sh::Window) -> Minimum {
    let e = sh::irradiance_coefficients(radiance, order, window);
    let rgb = sh::certified_minimum(&e);
    // The mean of the channels is an expansion of its own (channel 0 here).
    let mean: Vec<[f64; 3]> = e.iter().map(|c| [(c[0] + c[1] + c[2]) / 3.0, 0.0, 0.0]).collect();
    let m = sh::certified_minimum(&mean);
    Minimum {
        value: [rgb.value[0], rgb.value[1], rgb.value[2], m.value[0]],
        lower_bound: [rgb.lower_bound[0], rgb.lower_bound[1], rgb.lower_bound[2], m.lower_bound[0]],
        direction: [rgb.direction[0], rgb.direction[1], rgb.direction[2], m.direction[0]],
    }
}

/// `shlab error --json`: the probe, the brute force's size and time, one
/// entry per order.
#[derive(serde::Serialize)]
struct ErrorReport<'a> {
    probe: &'a str,
    layout: &'a str,
    width: usize,
    height: usize,
    grid: [usize; 2],
    exact_texels: usize,
    exact_seconds: f64,
    orders: Vec<OrderReport<'a>>,
}

/// One order of [`ErrorReport`]: arrays are R, G, B and their mean.
#[derive(serde::Serialize)]
struct OrderReport<'a> {
    order: usize,
    window: &'a str,
    nrms: [f64; 4],
    max_rel: [f64; 4],
    /// Certified over the whole sphere, within `min_irradiance_tolerance`.
    min_irradiance: [f64; 4],
    min_irradiance_direction: [[f64; 3]; 4],
    min_irradiance_lower_bound: [f64; 4],
    min_irradiance_tolerance: f64,
    /// The smallest value on the grid of normals only.
    min_irradiance_grid: [f64; 4],
    project_seconds: f64,
    eval_seconds: f64,
}

impl<'a> OrderReport<'a> {
    fn of(r: &'a ErrorRow) -> OrderReport<'a> {
        OrderReport {
            order: r.order,
            window: &r.window,
            nrms: r.metrics.nrms,
            max_rel: r.metrics.max_rel,
            min_irradiance: r.minimum.value,
            min_irradiance_direction: r.minimum.direction,
            min_irradiance_lower_bound: r.minimum.lower_bound,
            min_irradiance_tolerance: sh::CERTIFIED_TOLERANCE,
            min_irradiance_grid: r.metrics.min_irradiance,
            project_seconds: r.project_seconds,
            eval_seconds: r.eval_seconds,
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
        let report = ErrorReport {
            probe: path,
            layout: p.layout().name(),
            width: p.width(),
            height: p.height(),
            grid: [grid.0, grid.1],
            exact_texels,
            exact_seconds,
            orders: rows.iter().map(OrderReport::of).collect(),
        };
        println!("{}", serde_json::to_string_pretty(&report).unwrap_or_default());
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
            r.minimum.value[3],
            r.project_seconds * 1e3,
            r.eval_seconds * 1e3
        );
    }
    println!(
        "nrms and max rel are for the mean of R, G, B; min E is certified over the whole sphere (within {:e} of max E); --json gives each channel and the direction.",
        sh::CERTIFIED_TOLERANCE
    );
}
