//! The ground-truth room: the exact irradiance by the tile hierarchy.

mod hierarchy;
