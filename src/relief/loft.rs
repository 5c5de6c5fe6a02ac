//! `loft`: a taper to a top scaled about each piece's centroid, a chamfer
//! along the top edge, or a faceted pyramid roof over hole-free,
//! star-shaped pieces.

use glam::DVec2;

use super::Piece;
use super::faces::{at, band, inset_ring, mm, vertex_tags, walls};
use crate::error::Problem;
use crate::geom::triangulate::centroid;
use crate::mesh::Builder;
use crate::pattern::resolve::LoftTop;

/// Whether a piece can take this top: a roof needs a hole-free piece,
/// star-shaped about its centroid; a chamfer needs a relief higher than
/// it and corners and parts wide enough for its inset.
pub(super) fn fits(x: &Piece, top: LoftTop) -> Result<(), Problem> {
    match top {
        LoftTop::Scale(_) => Ok(()),
        LoftTop::Roof(_) => {
            if !x.p.holes.is_empty() {
                return Err(Problem::field(
                    "relief",
                    "roof",
                    "a pyramid roof needs pieces without holes; this layout has pieces with holes",
                    "use top_scale or chamfer for stroked shapes, or paint = \"fill\"",
                ));
            }
            let ring = mm(&x.p.outer);
            let c = centroid(x.p);
            if (0..ring.len())
                .any(|i| (ring[i] - c).perp_dot(ring[(i + 1) % ring.len()] - c) <= 0.0)
            {
                return Err(Problem::field(
                    "relief",
                    "roof",
                    "a pyramid roof needs pieces that are star-shaped about their centroid",
                    "use top_scale or chamfer for this shape",
                ));
            }
            Ok(())
        }
        LoftTop::Chamfer(ch) => chamfer_top(x, ch).map(|_| ()),
    }
}

/// The chamfer's top rings laid end to end, or why it does not fit.
fn chamfer_top(x: &Piece, ch: f64) -> Result<Vec<DVec2>, Problem> {
    let h = x.z1 - x.z0;
    if ch >= h {
        return Err(Problem::field(
            "relief",
            "chamfer",
            format!("a chamfer of {ch} mm does not fit a relief {h} mm high"),
            "chamfer < height",
        ));
    }
    let mut tops: Vec<DVec2> = Vec::with_capacity(x.pts.len());
    for ring in x.p.rings() {
        let inner = inset_ring(&mm(ring), ch).ok_or_else(|| {
            Problem::field(
                "relief",
                "chamfer",
                "a corner is too sharp to chamfer",
                "lower the chamfer, or round the corners with a fillet",
            )
        })?;
        tops.extend(inner);
    }
    for t in x.tris.iter() {
        if (tops[t[1]] - tops[t[0]]).perp_dot(tops[t[2]] - tops[t[0]]) <= 0.0 {
            return Err(Problem::field(
                "relief",
                "chamfer",
                format!("a chamfer of {ch} mm is wider than the narrowest part of the pattern"),
                "lower the chamfer (less than half the stroke width)",
            ));
        }
    }
    Ok(tops)
}

/// Builds a piece that [`fits`].
pub(super) fn build(b: &mut Builder, x: &Piece, top: LoftTop) {
    x.bottom_cap(b);
    let (p, z0, z1) = (x.p, x.z0, x.z1);
    match top {
        LoftTop::Roof(roof) => {
            let ring = mm(&p.outer);
            let c = centroid(p);
            let zr = z1 - roof.min(z1 - z0);
            if zr > z0 {
                walls(b, p, z0, zr);
            }
            let apex = b.vertex(c.extend(z1));
            let t = vertex_tags(&p.outer);
            let ids: Vec<u32> = ring
                .iter()
                .zip(&t)
                .map(|(q, t)| b.tagged(q.extend(zr), *t))
                .collect();
            for i in 0..ids.len() {
                b.triangle(ids[i], ids[(i + 1) % ids.len()], apex);
            }
        }
        LoftTop::Chamfer(ch) => {
            let zc = z1 - ch;
            let mut tops: Vec<DVec2> = Vec::with_capacity(x.pts.len());
            for ring in p.rings() {
                let t = vertex_tags(ring);
                let ring = mm(ring);
                // fits() has found every inset
                let inner = inset_ring(&ring, ch).unwrap_or_else(|| ring.clone());
                band(b, &at(&ring, z0), &at(&ring, zc), &t);
                band(b, &at(&ring, zc), &at(&inner, z1), &t);
                tops.extend(inner);
            }
            x.top_cap(b, &tops);
        }
        LoftTop::Scale(s) => {
            let c = centroid(p);
            let mut tops = Vec::with_capacity(x.pts.len());
            for ring in p.rings() {
                let t = vertex_tags(ring);
                let ring = mm(ring);
                let top: Vec<DVec2> = ring.iter().map(|q| c + (*q - c) * s).collect();
                band(b, &at(&ring, z0), &at(&top, z1), &t);
                tops.extend(top);
            }
            x.top_cap(b, &tops);
        }
    }
}
