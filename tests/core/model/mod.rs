//! The model room: its background jobs, the browser worker's side of them, and the numbers the figures show.

mod derived_worker;
mod exact_worker;
mod figures;
mod jobs;
