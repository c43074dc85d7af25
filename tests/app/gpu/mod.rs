//! The app on a real (software) GPU: pictures, its own projection, probe rotation, a lost device.

mod device_loss;
mod pictures;
mod probe_rotation;
mod projection;
