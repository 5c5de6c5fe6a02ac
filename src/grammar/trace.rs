//! How each shape of a motif came to be: the primitive it was built from
//! and every Table 1 transform applied to it since, by rule and with the
//! rule's own parameters. The grammar computes its matrices from these
//! steps, and the SCAD export ([`crate::export::scad`]) writes the same steps as
//! OpenSCAD `multmatrix` calls whose matrices OpenSCAD computes itself, so
//! that a CGAL render of the export checks the rules, not a copy of
//! tessera's output.

use glam::{DAffine2, DVec2};

use super::matrix;
use crate::geom::Outline;

/// Where a shape's primitive is defined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// The pattern's `[primitive]`.
    Main,
    /// The primitive of rule `i` (counted from 0): R1's `with`, R2's `shape`.
    Rule(usize),
}

/// What a shape's transforms start from.
#[derive(Clone, Debug, PartialEq)]
pub enum Base {
    /// The unit primitive of `source` (see [`crate::grammar::build`]) mapped
    /// by `place`.
    Primitive { source: Source, place: DAffine2 },
    /// An outline with Bézier segments made by rule `rule` (R9), in the
    /// coordinates of that moment.
    Outline { rule: usize, outline: Outline },
}

/// One Table 1 transform with its parameters. Pivots are resolved points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Xf {
    /// R3 about `pivot`.
    Scale { l: DVec2, pivot: DVec2 },
    /// R4 with diag(Kx, Ky) about `pivot`.
    Mirror { k: DVec2, pivot: DVec2 },
    /// R4 about the line through `a` and `b`.
    MirrorLine { a: DVec2, b: DVec2 },
    /// R5, copy `k`.
    Repeat {
        k: u32,
        offset: DVec2,
        deg: f64,
        s: f64,
        pivot: DVec2,
    },
    /// R6 about `pivot`, degrees.
    Rotate { deg: f64, pivot: DVec2 },
    /// R7 about `pivot`.
    Skew { h: DVec2, pivot: DVec2 },
    /// A placement worked out by a rule (R2's anchor).
    Place(DAffine2),
}

impl Xf {
    /// The matrix of this transform.
    pub fn matrix(&self) -> DAffine2 {
        match *self {
            Xf::Scale { l, pivot } => matrix::about(pivot, matrix::scaling(l.x, l.y)),
            Xf::Mirror { k, pivot } => matrix::about(pivot, matrix::mirroring(k.x, k.y)),
            Xf::MirrorLine { a, b } => matrix::mirror_line(a, b),
            Xf::Repeat {
                k,
                offset,
                deg,
                s,
                pivot,
            } => matrix::repetition(k, offset, deg, s, pivot),
            Xf::Rotate { deg, pivot } => matrix::about(pivot, matrix::rotation(deg)),
            Xf::Skew { h, pivot } => matrix::about(pivot, matrix::skewing(h.x, h.y)),
            Xf::Place(m) => m,
        }
    }
}

/// A transform applied by rule `rule` (counted from 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub rule: usize,
    pub xf: Xf,
}

/// A shape's history: its base, then its steps in the order applied.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    pub base: Base,
    pub steps: Vec<Step>,
}

impl Trace {
    pub fn primitive(source: Source, place: DAffine2) -> Trace {
        Trace {
            base: Base::Primitive { source, place },
            steps: Vec::new(),
        }
    }

    /// The product of the steps, last applied leftmost.
    pub fn steps_matrix(&self) -> DAffine2 {
        self.steps
            .iter()
            .fold(DAffine2::IDENTITY, |m, s| s.xf.matrix() * m)
    }
}
