//! The scene room: the meshes.

mod meshes;
