//! The design written for other programs: SVG, 3MF for other slicers,
//! the OpenSCAD program that rebuilds the relief from the rules (and
//! running OpenSCAD on it). The two meshes are held against each other
//! by [`crate::measure::compare`]; the pictures for the eye are
//! [`crate::render`]'s.

pub mod openscad;
pub mod scad;
pub mod svg;
pub mod threemf;
