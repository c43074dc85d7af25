//! What ships inside the binary: one default probe, so the app and
//! `shlab render` work offline with nothing beside them.

/// File name and bytes of the embedded default probe (CC0, see
/// assets/probes/README.md).
pub const DEFAULT_PROBE_NAME: &str = "sunrise.exr";
pub const DEFAULT_PROBE: &[u8] = include_bytes!("../assets/probes/sunrise.exr");

/// The embedded default probe, decoded.
pub fn default_probe() -> crate::probe::Probe {
    crate::probe::Probe::decode(DEFAULT_PROBE_NAME, DEFAULT_PROBE, crate::probe::LayoutChoice::Auto)
        .expect("the embedded default probe decodes (tested)")
}
