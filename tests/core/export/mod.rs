//! The export room: every engine convention pinned by a known answer.

mod conventions;
