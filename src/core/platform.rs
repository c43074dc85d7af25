//! What differs between the native app and the browser, behind one door:
//! a clock that works in both, the hook that records the steps of the
//! page's first frame, and threads (rayon natively, none in the browser's
//! wasm). The crates above call these and name no platform where they can.
//! (Bundled-file embedding, file-only functions, the native-only FFT and
//! the SIMD paths still have `cfg`s in their rooms.)

use std::sync::OnceLock;

/// Whether this platform runs work on threads of its own: natively yes;
/// the browser's wasm has one thread (its work goes to the page's Web
/// Worker, or runs on the page between frames).
pub const THREADS: bool = cfg!(not(target_arch = "wasm32"));

/// Whether this is the native app (files, an embedded copy of every
/// bundled probe) rather than the browser's page (which fetches them).
pub const NATIVE: bool = cfg!(not(target_arch = "wasm32"));

/// Threads the parallel paths use: rayon's (`RAYON_NUM_THREADS` honoured)
/// natively, 1 in wasm.
pub fn threads() -> usize {
    #[cfg(not(target_arch = "wasm32"))]
    return rayon::current_num_threads();
    #[cfg(target_arch = "wasm32")]
    1
}

/// `items.map(f)` in order, on rayon's threads natively, one by one in wasm.
pub fn par_map<A: Sync, T: Send>(items: &[A], f: impl Fn(&A) -> T + Sync + Send) -> Vec<T> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        items.par_iter().map(f).collect()
    }
    #[cfg(target_arch = "wasm32")]
    {
        items.iter().map(f).collect()
    }
}

/// `(0..n).map(f)` in order, on rayon's threads natively, one by one in wasm.
pub fn par_map_range<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().map(f).collect()
    }
    #[cfg(target_arch = "wasm32")]
    {
        (0..n).map(f).collect()
    }
}

/// Runs `f` on a pool of `threads` threads (rayon), or on the global pool
/// (all threads, `RAYON_NUM_THREADS` honoured) when `threads` is None; in
/// wasm on the one thread there is.
pub fn on_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T, String> {
    #[cfg(target_arch = "wasm32")]
    {
        let _ = threads;
        Ok(f())
    }
    #[cfg(not(target_arch = "wasm32"))]
    match threads {
        None => Ok(f()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().map_err(|e| e.to_string())?;
            Ok(pool.install(f))
        }
    }
}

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
