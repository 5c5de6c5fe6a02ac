//! The design written for other programs and for the eye: SVG, 3MF for
//! other slicers, the
//! OpenSCAD program that rebuilds the relief from the rules (and running
//! OpenSCAD on it, and comparing the two meshes), and the braille or
//! ASCII preview.

pub mod compare;
pub mod openscad;
pub mod preview;
pub mod scad;
pub mod svg;
pub mod threemf;
pub mod thumbnail;
