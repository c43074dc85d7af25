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

/// File names of the probes in assets/probes/ (served as `probes/` on the web).
pub const BUNDLED_PROBE_NAMES: [&str; 6] =
    ["city.exr", "forest.exr", "interior.exr", "night.exr", "studio.exr", "sunrise.exr"];

/// Every probe shipped in assets/probes/. Natively all are embedded (1.4 MB);
/// on the web only the default is, and the others are fetched.
#[cfg(not(target_arch = "wasm32"))]
pub const BUNDLED_PROBES: [(&str, &[u8]); 6] = [
    ("city.exr", include_bytes!("../assets/probes/city.exr")),
    ("forest.exr", include_bytes!("../assets/probes/forest.exr")),
    ("interior.exr", include_bytes!("../assets/probes/interior.exr")),
    ("night.exr", include_bytes!("../assets/probes/night.exr")),
    ("studio.exr", include_bytes!("../assets/probes/studio.exr")),
    ("sunrise.exr", DEFAULT_PROBE),
];

/// The paper's published 9-coefficient radiance tables (Ramamoorthi &
/// Hanrahan 2001), offered as coefficient-only presets: there is no probe
/// image behind them, so no exact irradiance either. Values in k order
/// (L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22), RGB, in the paper's
/// frame (z up), which is SH Lab's probe frame.
pub const PAPER_PRESETS: [(&str, [[f64; 3]; 9]); 1] = [(
    "Grace Cathedral (paper)",
    [
        [0.79, 0.44, 0.54],
        [0.39, 0.35, 0.60],
        [-0.34, -0.18, -0.27],
        [-0.29, -0.06, 0.01],
        [-0.11, -0.05, -0.12],
        [-0.26, -0.22, -0.47],
        [-0.16, -0.09, -0.15],
        [0.56, 0.21, 0.14],
        [0.21, -0.05, -0.30],
    ],
)];
