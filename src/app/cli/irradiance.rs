//! `shlab irradiance`: an irradiance environment map, SH of an order or exact.

use super::{CliError, ProbeArgs, WindowArgs, check_order, load, parse_size, progress_printer, window_for};
use shlab_core::probe::write_image;
use shlab_core::{project, reference, sh};
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    probe: ProbeArgs,
    #[arg(long, conflicts_with = "exact", required_unless_present = "exact")]
    order: Option<usize>,
    /// The exact irradiance instead of SH.
    #[arg(long)]
    exact: bool,
    /// How --exact sums: hierarchy (row arcs on an equirect probe, tile moments on the others; exact to round-off, about
    /// O(T·√S)) or brute (every texel for every normal, O(S·T)).
    #[arg(long, default_value = "hierarchy", value_parser = ["hierarchy", "brute"], requires = "exact")]
    method: String,
    #[command(flatten)]
    window: WindowArgs,
    /// Output size WxH (equirect).
    #[arg(long, default_value = "128x64", value_parser = parse_size)]
    size: (usize, usize),
    /// .exr or .hdr (irradiance in W/m²) or .png (E/π, the colour of a white Lambertian surface).
    #[arg(long)]
    out: String,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let Args { probe, order, exact, method, window, size, out } = args;
    let (w, h) = size;
    let p = load(&probe)?;
    let start = Instant::now();
    let map = if exact && method == "brute" {
        reference::brute_force_irradiance(&p, w, h, &progress_printer("exact irradiance (brute force)"))
    } else if exact {
        reference::exact_irradiance(&p, w, h, &progress_printer("exact irradiance (hierarchy)"))
    } else {
        let order = order.unwrap_or(2);
        check_order(order)?;
        let radiance = project::project(&p, order);
        let win = window_for(&window, &radiance, order)?;
        reference::sh_irradiance(&sh::irradiance_coefficients(&radiance, order, &win), w, h)
    };
    write_image(&out, w, h, &map.to_f32(), 1.0 / std::f32::consts::PI)?;
    eprintln!("wrote {out} ({w}×{h}, {:.3} s)", start.elapsed().as_secs_f64());
    Ok(())
}
