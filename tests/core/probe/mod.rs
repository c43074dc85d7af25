//! The probe room: decoding bad and unusual input, and every layout.

mod input;
mod layouts;
