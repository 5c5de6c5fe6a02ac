//! Numbers of a design: its layout statistics (tiles, area, coverage,
//! path length) and the texture metrics of its relief (periods,
//! roughness, element-to-gap ratio) that a sweep writes out.

pub mod metrics;
pub mod stats;
