//! Seeded, reproducible bench inputs shared by the benches.

use shlab_core::probe::Probe;

/// The seeded sky every bench projects (`Probe::seeded_sky`).
pub fn seeded_probe(width: usize, height: usize) -> Probe {
    Probe::seeded_sky(width, height)
}
