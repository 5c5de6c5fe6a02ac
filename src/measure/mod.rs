//! Numbers of a design: its layout statistics (tiles, area, coverage,
//! path length) and the texture metrics of its relief (periods,
//! roughness, element-to-gap ratio) that a sweep writes out; how much
//! the print stiffens the fabric ([`flex`]); and the comparison of two
//! meshes of one design (tessera's and OpenSCAD's).

pub mod compare;
pub mod flex;
pub mod height_map;
pub mod metrics;
pub mod stats;
