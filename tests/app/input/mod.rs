//! Every input path under mutation and under an allocation cap.

mod alloc_cap;
mod fuzz;
