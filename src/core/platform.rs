//! What differs between the native app and the browser, behind one door:
//! a clock that works in both, and the hook that records the steps of the
//! page's first frame. The crates above call these and name no platform.
//! (Threads, bundled-file reads and the native-only FFT still have their
//! own `cfg`s in their rooms.)

use std::sync::OnceLock;

/// Whether this platform runs work on threads of its own: natively yes;
/// the browser's wasm has one thread (its work goes to the page's Web
/// Worker, or runs on the page between frames).
pub const THREADS: bool = cfg!(not(target_arch = "wasm32"));

/// Wall-clock timer (web-time's `Instant` is `performance.now()` on wasm,
/// where `std::time::Instant` panics).
#[derive(Debug, Clone, Copy)]
pub struct Timer(web_time::Instant);

impl Timer {
    pub fn start() -> Timer {
        Timer(web_time::Instant::now())
    }

    pub fn seconds(&self) -> f64 {
        self.0.elapsed().as_secs_f64()
    }
}

/// Where [`mark`] sends a step: set once by the web entry point to the
/// page's `shlabMark` hook; natively nothing is set and a mark costs one load.
static MARK_HOOK: OnceLock<fn(&str)> = OnceLock::new();

/// Installs the hook that records the page's start steps (the first call wins).
pub fn set_mark_hook(hook: fn(&str)) {
    let _ = MARK_HOOK.set(hook);
}

/// Records a step of the start (adapter and device ready, probe decoded,
/// each pipeline built, first pass begun): where the time to the first
/// frame goes. A no-op until a hook is installed.
pub fn mark(step: &str) {
    if let Some(hook) = MARK_HOOK.get() {
        hook(step);
    }
}
