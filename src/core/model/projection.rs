//! Who projects the app's probes onto SH, and the record of who did.
//!
//! Projection is the sum L_lm = Σ L Δω Y_lm(ω) over every texel: on a real
//! GPU it is a two-stage reduction over millions of texels that the GPU
//! finishes in a few milliseconds; on a software rasteriser (lavapipe,
//! llvmpipe, SwiftShader) the "GPU" is the same CPU cores running a
//! shader interpreter, about 300× slower than the CPU path
//! (docs/performance.md). So the app chooses ([`Projection`]): `Auto` takes the GPU
//! only when the adapter has compute and is not a CPU adapter.
//!
//! The model knows no wgpu: the host (the app's window) hands it a
//! [`Projector`] built on its own device, and [`ProjectionPath`] runs it,
//! falling back to the CPU for that probe when it fails (device lost, a
//! probe over the device's buffer limits), with a warning the student
//! sees. What really ran is recorded with the probe ([`ProjectionRun`],
//! in [`super::ProbeState::projection`]) and the status line shows that,
//! not a guess from the settings.

use crate::platform::Timer;
use crate::probe::Probe;
use crate::sh::Coefficients;
use std::sync::Arc;

/// Where the app projects its probes, as the student (or `--projection`) chose.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Projection {
    /// The GPU when the adapter has compute and is not a software
    /// rasteriser; the CPU otherwise.
    #[default]
    Auto,
    /// Always the CPU (the separable sums on the thread pool).
    Cpu,
    /// The GPU whenever it has compute, even a software rasteriser.
    Gpu,
}

impl Projection {
    pub const ALL: [Projection; 3] = [Projection::Auto, Projection::Cpu, Projection::Gpu];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Projection::Auto => "auto",
            Projection::Cpu => "cpu",
            Projection::Gpu => "gpu",
        }
    }

    /// Reads `auto`, `cpu` or `gpu`.
    pub fn parse(name: &str) -> Result<Projection, String> {
        Projection::ALL
            .into_iter()
            .find(|p| p.name() == name.trim().to_ascii_lowercase())
            .ok_or_else(|| format!("unknown projection '{name}' (auto, cpu or gpu)"))
    }

    /// Whether this choice projects on an adapter named `adapter` that has
    /// compute (`compute`) and is (`software`) or is not a CPU adapter:
    /// `Ok` to use the GPU, or the reason it is not used, in the status
    /// line's words.
    pub fn use_gpu(self, adapter: &str, compute: bool, software: bool) -> Result<(), String> {
        match self {
            Projection::Cpu => Err("GPU not used: the CPU was chosen".to_string()),
            _ if !compute => Err(format!("GPU not used: {adapter} has no compute shaders")),
            // The CPU path is about 300× faster there; `--projection gpu` forces it.
            Projection::Auto if software => Err(format!("GPU not used: {adapter} is a software rasteriser")),
            Projection::Auto | Projection::Gpu => Ok(()),
        }
    }
}

/// A projection the host runs for the model (the GPU on the app's device).
pub trait Projector: Send + Sync {
    /// What runs it, as the status line names it: "GPU (Vulkan, NVIDIA …)".
    fn label(&self) -> String;
    /// Radiance coefficients L_lm of bands 0..=order, or why not.
    fn project(&self, probe: &Probe, order: usize) -> Result<Coefficients, String>;
}

/// What projects the model's probes: a [`Projector`] when the host gave
/// one, the CPU otherwise (with the reason the GPU is not used). Cheap to
/// clone: the loader thread takes a copy.
#[derive(Clone, Default)]
pub struct ProjectionPath {
    gpu: Option<Arc<dyn Projector>>,
    /// Why the GPU is not used (shown beside the CPU's time).
    why_not_gpu: Option<String>,
}

impl std::fmt::Debug for ProjectionPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ProjectionPath")
            .field("gpu", &self.gpu.as_ref().map(|p| p.label()))
            .field("why_not_gpu", &self.why_not_gpu)
            .finish()
    }
}

impl ProjectionPath {
    /// The CPU, and why the GPU is not used (None: nothing to say, e.g. no window).
    pub fn cpu(why_not_gpu: Option<String>) -> ProjectionPath {
        ProjectionPath { gpu: None, why_not_gpu }
    }

    /// `projector` first, the CPU when it fails.
    pub fn gpu(projector: Arc<dyn Projector>) -> ProjectionPath {
        ProjectionPath { gpu: Some(projector), why_not_gpu: None }
    }

    /// Whether a GPU projector is tried first.
    pub fn has_gpu(&self) -> bool {
        self.gpu.is_some()
    }

    /// Projects `probe` at `order`: on the GPU when there is one, on the CPU
    /// when there is none or it failed; never both unless it failed.
    pub fn project(&self, probe: &Probe, order: usize) -> (Coefficients, ProjectionRun) {
        let mut note = self.why_not_gpu.clone();
        let mut warning = None;
        if let Some(gpu) = &self.gpu {
            let timer = Timer::start();
            match gpu.project(probe, order) {
                Ok(radiance) if radiance.len() == crate::sh::coefficient_count(order) => {
                    let run = ProjectionRun { path: gpu.label(), seconds: timer.seconds(), note: None, warning: None };
                    return (radiance, run);
                }
                Ok(radiance) => {
                    let why =
                        format!("{} coefficients, {} expected", radiance.len(), crate::sh::coefficient_count(order));
                    warning = Some(fallback_warning(&probe.name, &gpu.label(), &why));
                }
                Err(why) => warning = Some(fallback_warning(&probe.name, &gpu.label(), &why)),
            }
            note = Some(format!("{} failed, CPU used", gpu.label()));
        }
        let timer = Timer::start();
        let radiance = crate::project::project(probe, order);
        let run = ProjectionRun { path: cpu_label(), seconds: timer.seconds(), note, warning };
        (radiance, run)
    }
}

fn fallback_warning(probe: &str, gpu: &str, why: &str) -> String {
    format!("{probe}: the projection on the {gpu} failed ({why}); projected on the CPU instead")
}

/// The CPU path's name: its threads natively, the Web Worker in the browser.
pub fn cpu_label() -> String {
    if crate::platform::THREADS {
        format!("CPU ({} threads)", crate::platform::threads())
    } else {
        "CPU (WebAssembly)".to_string()
    }
}

/// What projected one probe, and how long it took: recorded when it ran.
#[derive(Clone, Debug, PartialEq)]
pub struct ProjectionRun {
    /// "GPU (Vulkan, NVIDIA …)" or "CPU (2 threads)".
    pub path: String,
    /// The projection alone (for the GPU: texel records, upload, both
    /// passes and readback).
    pub seconds: f64,
    /// Why the GPU was not used, when it was not.
    pub note: Option<String>,
    /// The GPU failed and the CPU projected instead: the student's warning.
    pub warning: Option<String>,
}

impl ProjectionRun {
    /// A projection the CPU ran in `seconds`, with nothing to say about the GPU.
    pub fn cpu(path: String, seconds: f64) -> ProjectionRun {
        ProjectionRun { path, seconds, note: None, warning: None }
    }

    /// Whether the GPU projected it.
    pub fn on_gpu(&self) -> bool {
        self.path.starts_with("GPU")
    }

    /// The status line: "projection: GPU (Vulkan, …) 3.1 ms" or
    /// "projection: CPU (2 threads) 13.6 ms; GPU not used: …".
    pub fn status(&self) -> String {
        format!("projection: {}", self.describe())
    }

    /// What ran, its time and why the GPU was not used: "CPU (2 threads)
    /// 13.6 ms; GPU not used: …" ([`ProjectionRun::status`] without its label).
    pub fn describe(&self) -> String {
        let mut text = format!("{} {:.1} ms", self.path, self.seconds * 1e3);
        if let Some(note) = &self.note {
            text.push_str("; ");
            text.push_str(note);
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A projector that always fails, as a lost device does.
    struct Failing;

    impl Projector for Failing {
        fn label(&self) -> String {
            "GPU (test)".to_string()
        }
        fn project(&self, _: &Probe, _: usize) -> Result<Coefficients, String> {
            Err("the device was lost".to_string())
        }
    }

    #[test]
    fn auto_takes_the_gpu_only_on_a_real_one() {
        assert_eq!(Projection::Auto.use_gpu("NVIDIA H100", true, false), Ok(()));
        let software = Projection::Auto.use_gpu("llvmpipe", true, true).expect_err("lavapipe is a CPU adapter");
        assert!(software.contains("llvmpipe is a software rasteriser"), "{software}");
        assert_eq!(Projection::Gpu.use_gpu("llvmpipe", true, true), Ok(()));
        let webgl = Projection::Gpu.use_gpu("WebGL2", false, false).expect_err("WebGL2 has no compute");
        assert!(webgl.contains("no compute"), "{webgl}");
        assert!(Projection::Cpu.use_gpu("NVIDIA H100", true, false).is_err());
    }

    #[test]
    fn names_round_trip() {
        for p in Projection::ALL {
            assert_eq!(Projection::parse(p.name()), Ok(p));
        }
        assert_eq!(Projection::parse(" GPU "), Ok(Projection::Gpu));
        assert!(Projection::parse("tpu").expect_err("not a path").contains("auto, cpu or gpu"));
    }

    #[test]
    fn a_failing_projector_falls_back_to_the_cpu_with_a_warning() {
        let probe = Probe::sun("sun", 32, [0.0, 0.0, 1.0], 0.2, 10.0, 1.0);
        let path = ProjectionPath::gpu(Arc::new(Failing));
        let (radiance, run) = path.project(&probe, 4);
        // The CPU path itself, bit for bit: the fallback is not another sum.
        assert_eq!(radiance, crate::project::project(&probe, 4));
        assert!(!run.on_gpu(), "{run:?}");
        let warning = run.warning.as_deref().expect("a warning for the student");
        assert!(warning.contains("sun") && warning.contains("the device was lost"), "{warning}");
        assert!(run.status().starts_with("projection: CPU") && run.status().contains("GPU (test) failed"));
    }

    #[test]
    fn the_cpu_path_says_why_the_gpu_is_not_used() {
        let probe = Probe::sun("sun", 16, [0.0, 0.0, 1.0], 0.2, 10.0, 1.0);
        let path = ProjectionPath::cpu(Some("GPU not used: llvmpipe is a software rasteriser".to_string()));
        let (_, run) = path.project(&probe, 2);
        assert!(run.warning.is_none());
        let status = run.status();
        assert!(status.starts_with("projection: CPU (") && status.ends_with("llvmpipe is a software rasteriser"));
    }
}
