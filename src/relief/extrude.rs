//! `extrude`: straight walls to the height h.

use super::Piece;
use super::faces::walls;
use crate::mesh::Builder;

pub(super) fn build(b: &mut Builder, x: &Piece) {
    x.bottom_cap(b);
    walls(b, x.p, x.z0, x.z1);
    x.top_cap(b, &x.pts);
}
