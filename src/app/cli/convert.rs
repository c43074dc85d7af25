//! `shlab convert`: resample a probe into another layout.

use super::{CliError, ProbeArgs, load, parse_layout};
use shlab_core::probe::{Layout, write_image};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    probe: ProbeArgs,
    /// equirect, angular, mirrorball, hcross or vcross.
    #[arg(long, value_parser = parse_layout)]
    to: Layout,
    /// Resolution: equirect 2N×N, angular/mirrorball N×N, crosses with N×N
    /// faces; N in 1..=8192.
    #[arg(long, value_parser = parse_resolution)]
    size: usize,
    #[arg(long)]
    out: String,
}

/// `--size`: the resolution N, 1..=8192.
fn parse_resolution(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=8192).contains(&n) => Ok(n),
        _ => Err(format!("'{s}' is not a resolution between 1 and 8192")),
    }
}

pub fn run(args: Args) -> Result<(), CliError> {
    let Args { probe, to, size, out } = args;
    let p = load(&probe)?;
    let layout = to;
    let r = p.resample(layout, size);
    write_image(&out, r.width(), r.height(), &r.pixels, 1.0)?;
    eprintln!("wrote {out} ({} {}×{})", layout.name(), r.width(), r.height());
    Ok(())
}
