//! The projection room: the analytic ladder of known answers, and the fast paths.

mod fast;
mod ladder;
