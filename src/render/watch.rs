//! What the GPU device reports between frames: that it was lost, and the
//! errors no error scope caught.
//!
//! A device can go away under a running app: a laptop switches GPUs, a
//! driver resets, the browser drops a WebGL context or destroys a
//! `GPUDevice`. wgpu's default reaction to an uncaptured error is a panic
//! (natively) and eframe installs no device-lost handler, so without this
//! watch the app would die or freeze on a blank canvas. [`GpuWatch::install`]
//! sets both handlers on a device; the UI reads the watch once per frame,
//! shows the errors as messages and, once the device is lost, rebuilds its
//! renderer on a new device from the model (which keeps every setting: the
//! model holds no GPU object, see `ui::recovery`).

use std::sync::{Arc, Mutex, PoisonError};

/// The shared state the device's callbacks write and the UI reads.
#[derive(Debug, Default)]
struct Reports {
    /// Why the device was lost, once it was.
    lost: Option<String>,
    /// Uncaptured errors not yet taken, oldest first.
    errors: Vec<String>,
}

/// Reports of one device; cheap to clone (every clone sees the same device).
#[derive(Clone, Debug, Default)]
pub struct GpuWatch {
    reports: Arc<Mutex<Reports>>,
}

/// At most this many uncaptured errors are kept between two reads: a lost
/// device fails every call of a frame, and one frame's worth says enough.
const MAX_KEPT_ERRORS: usize = 8;

impl GpuWatch {
    /// Installs a device-lost callback and an uncaptured-error handler on
    /// `device` (replacing wgpu's panicking default); `wake` asks the UI for
    /// a frame so a report is seen at once.
    pub fn install(device: &wgpu::Device, wake: impl Fn() + Send + Sync + Clone + 'static) -> GpuWatch {
        let watch = GpuWatch::default();
        let (lost, wake_lost) = (watch.clone(), wake.clone());
        device.set_device_lost_callback(move |reason, message| {
            let why = match reason {
                wgpu::DeviceLostReason::Destroyed => "the device was destroyed",
                wgpu::DeviceLostReason::Unknown => "the driver or browser dropped it",
            };
            lost.with(|r| {
                r.lost.get_or_insert_with(|| {
                    if message.is_empty() { why.to_string() } else { format!("{why}: {message}") }
                });
            });
            wake_lost();
        });
        let errors = watch.clone();
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            errors.with(|r| {
                if r.errors.len() < MAX_KEPT_ERRORS {
                    r.errors.push(error.to_string());
                }
            });
            wake();
        }));
        watch
    }

    fn with<T>(&self, f: impl FnOnce(&mut Reports) -> T) -> T {
        // A panic inside a callback leaves the reports usable.
        f(&mut self.reports.lock().unwrap_or_else(PoisonError::into_inner))
    }

    /// Why the device was lost, if it was (stays set: a lost device does not come back).
    pub fn lost(&self) -> Option<String> {
        self.with(|r| r.lost.clone())
    }

    /// The uncaptured errors since the last call, oldest first.
    pub fn take_errors(&self) -> Vec<String> {
        self.with(|r| std::mem::take(&mut r.errors))
    }
}
