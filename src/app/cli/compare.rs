//! `shlab compare PROBE... [--json | --md]`: every irradiance representation
//! (core::represent) fitted to each probe and measured against the exact
//! irradiance map at the app's resolution: nrms (as `shlab error`), max
//! relative error, the share of the sphere where a channel goes negative,
//! the MSE ratio to `sh2` (Probulator's figure), the certified minimum of
//! the polynomial rows, bytes, shader cost and fit time.

use super::{CliError, ProbeArgs, load, parse_layout_choice, parse_size, progress_printer};
use shlab_core::probe::LayoutChoice;
use shlab_core::represent::{self, FitInput, Measured, Representation};
use shlab_core::{project, reference};
use std::fmt::Write as _;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Probe files (.exr, .hdr, .png, .jpg).
    #[arg(required = true)]
    probes: Vec<String>,
    /// Image layout of every probe: auto, equirect, angular, mirrorball, hcross or vcross.
    #[arg(long, default_value = "auto", value_parser = parse_layout_choice)]
    layout: LayoutChoice,
    /// Only these rows (comma-separated names; default: every row).
    #[arg(long, value_delimiter = ',')]
    rows: Vec<String>,
    /// Grid of normals, WxH (equirect): the app's exact map by default.
    #[arg(long, default_value = "256x128", value_parser = parse_size)]
    grid: (usize, usize),
    /// JSON: one object per probe (a list for several).
    #[arg(long, conflicts_with = "md")]
    json: bool,
    /// A Markdown table (one row per representation and probe).
    #[arg(long)]
    md: bool,
}

/// One probe's rows, as `--json` prints them.
#[derive(serde::Serialize)]
pub struct ProbeReport {
    pub probe: String,
    pub width: usize,
    pub height: usize,
    pub grid: [usize; 2],
    pub exact_seconds: f64,
    pub rows: Vec<Measured>,
}

/// The rows asked for, by name.
fn chosen(names: &[String]) -> Result<Vec<Box<dyn Representation>>, CliError> {
    if names.is_empty() {
        return Ok(represent::registry());
    }
    names
        .iter()
        .map(|n| represent::by_name(n).ok_or_else(|| CliError::UnknownRepresentation { name: n.clone() }))
        .collect()
}

/// The SH order the rows read: 2 at least (ZH3's band 2), or the highest `shN`.
fn projection_order(reps: &[Box<dyn Representation>]) -> usize {
    reps.iter().filter_map(|r| represent::Sh::from_name(r.name().as_str()).map(|s| s.order)).fold(2, usize::max)
}

pub fn run(args: Args) -> Result<(), CliError> {
    let reps = chosen(&args.rows)?;
    let (gw, gh) = args.grid;
    let mut reports = Vec::new();
    for path in &args.probes {
        let p = load(&ProbeArgs { probe: path.clone(), layout: args.layout })?;
        let timer = shlab_core::platform::Timer::start();
        let exact = reference::exact_irradiance(&p, gw, gh, &progress_printer("exact irradiance"));
        let exact_seconds = timer.seconds();
        let radiance = project::project(&p, projection_order(&reps));
        let input = FitInput { probe: &p, radiance: &radiance, exact: &exact };
        let rows = represent::measure_all(&reps, &input, &mut fit_progress());
        reports.push(ProbeReport {
            probe: path.clone(),
            width: p.width(),
            height: p.height(),
            grid: [gw, gh],
            exact_seconds,
            rows,
        });
    }
    if args.json {
        let text = if reports.len() == 1 {
            serde_json::to_string_pretty(&reports[0])
        } else {
            serde_json::to_string_pretty(&reports)
        };
        println!("{}", text.expect("the report serialises"));
    } else {
        print!("{}", table(&reports, args.md));
    }
    Ok(())
}

/// "fitting zh3 (4/12)" on stderr when it is a terminal.
fn fit_progress() -> impl FnMut(usize, usize, &str) {
    use std::io::IsTerminal;
    let tty = std::io::stderr().is_terminal();
    move |done, total, name| {
        if !tty {
            return;
        }
        if done < total {
            eprint!("\rfitting {name:<20} ({}/{total})", done + 1);
        } else {
            eprint!("\r{:<40}\r", "");
        }
    }
}

/// The table a lecturer pastes into slides (Markdown) or reads in a terminal.
pub fn table(reports: &[ProbeReport], markdown: bool) -> String {
    let header = [
        "probe",
        "representation",
        "k",
        "bytes",
        "nrms %",
        "max rel %",
        "negative %",
        "MSE / sh2",
        "certified min",
        "fit ms",
        "MADs/pixel",
    ];
    let mut lines: Vec<Vec<String>> = Vec::new();
    for report in reports {
        let name = std::path::Path::new(&report.probe)
            .file_stem()
            .map_or(report.probe.clone(), |s| s.to_string_lossy().into_owned());
        for r in &report.rows {
            let bytes = match (r.packed_bytes, r.packing) {
                (Some(b), Some(what)) => format!("{} ({b} {what})", r.bytes),
                _ => r.bytes.to_string(),
            };
            lines.push(vec![
                name.clone(),
                r.representation.clone(),
                r.coefficients_per_channel.to_string(),
                bytes,
                format!("{:.2}", 100.0 * r.nrms),
                format!("{:.1}", 100.0 * r.max_rel),
                format!("{:.1}", 100.0 * r.negative_share),
                format!("{:.2}", r.mse_ratio_to_sh2),
                r.certified_min.map_or("—".into(), |m| format!("{m:.4}")),
                format!("{:.2}", 1e3 * r.fit_seconds),
                r.cost_per_pixel.to_string(),
            ]);
        }
    }
    let mut out = String::new();
    if markdown {
        let _ = writeln!(out, "| {} |", header.join(" | "));
        let _ = writeln!(out, "|{}", "---|".repeat(header.len()));
        for l in &lines {
            let _ = writeln!(out, "| {} |", l.join(" | "));
        }
    } else {
        let widths: Vec<usize> = (0..header.len())
            .map(|i| lines.iter().map(|l| l[i].chars().count()).chain([header[i].chars().count()]).max().unwrap_or(0))
            .collect();
        let row = |cells: Vec<String>| -> String {
            cells
                .iter()
                .zip(&widths)
                .map(|(c, w)| format!("{c:<w$}"))
                .collect::<Vec<_>>()
                .join("  ")
                .trim_end()
                .to_string()
        };
        let _ = writeln!(out, "{}", row(header.iter().map(|s| s.to_string()).collect()));
        for l in lines {
            let _ = writeln!(out, "{}", row(l));
        }
    }
    let _ = writeln!(
        out,
        "\nnrms and max rel are for the mean of R, G, B against the exact map ({}×{} normals); negative: share of the sphere by solid angle; MSE / sh2: Σ_RGB solid-angle-weighted squared error over sh2's (Probulator's ratio); certified min: E's minimum over the whole sphere, polynomial rows only.",
        reports.first().map_or(0, |r| r.grid[0]),
        reports.first().map_or(0, |r| r.grid[1]),
    );
    out
}
