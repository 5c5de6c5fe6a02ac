//! `hollow`: walls `wall` mm thick around a cavity with a floor of the
//! same thickness, open at the top or closed; a perforated top is pierced
//! by round holes of diameter d on a 2d grid, each clearing the walls by
//! the wall thickness.

use glam::DVec2;

use super::faces::{at, band, cap, mm, rev, vertex_tags, walls};
use super::{Piece, SLIVER};
use crate::error::Problem;
use crate::geom::clip;
use crate::geom::poly::{Polygon, Ring};
use crate::mesh::Builder;
use crate::pattern::resolve::HollowTop;

/// Whether walls of `t` mm leave a cavity in the piece's height.
pub(super) fn fits(x: &Piece, t: f64, top: HollowTop) -> Result<(), Problem> {
    let h = x.z1 - x.z0;
    let need = if top == HollowTop::Open {
        2.0 * t
    } else {
        3.0 * t
    };
    if need >= h {
        return Err(Problem::field(
            "relief",
            "wall",
            format!("walls of {t} mm leave no cavity in a relief {h} mm high"),
            "wall thickness × 2 (× 3 with a closed top) must stay below the height",
        ));
    }
    Ok(())
}

/// Builds a piece that [`fits`]; one too thin to hollow is solid.
pub(super) fn build(b: &mut Builder, x: &Piece, t: f64, top: HollowTop) {
    let (p, z0, z1) = (x.p, x.z0, x.z1);
    let open = top == HollowTop::Open;
    // the cavity: the piece shrunk by the wall thickness
    let rings: Vec<Ring> = p.rings().cloned().collect();
    let cavity = clip::tidy(clip::offset_rings_clean(&rings, -t, SLIVER));
    x.bottom_cap(b);
    walls(b, p, z0, z1);
    if cavity.is_empty() {
        x.top_cap(b, &x.pts);
        return;
    }
    let zf = z0 + t;
    let zt = if open { z1 } else { z1 - t };
    // perforations: round holes through the top skin into the cavity
    let holes: Vec<Ring> = match top {
        HollowTop::Perforated(d) => perforations(&cavity, d, t),
        _ => Vec::new(),
    };
    for c in &cavity {
        // cavity walls face into the cavity: the rings reversed
        for ring in c.rings() {
            let ring = rev(ring);
            band(
                b,
                &at(&mm(&ring), zf),
                &at(&mm(&ring), zt),
                &vertex_tags(&ring),
            );
        }
        cap(b, c, zf, true);
    }
    if open {
        // the top of the walls: the piece minus the cavity
        let mut rs: Vec<Ring> = p.rings().cloned().collect();
        rs.extend(cavity.iter().flat_map(|c| c.rings().map(rev)));
        for top in clip::nest(rs) {
            cap(b, &top, z1, true);
        }
        return;
    }
    // the cavity's ceiling and the top, both pierced by the holes
    let mut ceiling: Vec<Ring> = cavity.iter().flat_map(|c| c.rings().cloned()).collect();
    ceiling.extend(holes.iter().map(rev));
    for c in clip::nest(ceiling) {
        cap(b, &c, zt, false);
    }
    let mut top: Vec<Ring> = p.rings().cloned().collect();
    top.extend(holes.iter().map(rev));
    for c in clip::nest(top) {
        cap(b, &c, z1, true);
    }
    for hole in &holes {
        // the hole's wall faces into the hole
        let hole = rev(hole);
        band(
            b,
            &at(&mm(&hole), zt),
            &at(&mm(&hole), z1),
            &vertex_tags(&hole),
        );
    }
}

/// Round holes of diameter `d` on a square grid of pitch 2d, kept where
/// they clear the cavity's edge by the wall thickness `t`. Counter-clockwise
/// rings, 24 segments each.
pub fn perforations(cavity: &[Polygon], d: f64, t: f64) -> Vec<Ring> {
    let mut out = Vec::new();
    let b = cavity
        .iter()
        .fold(crate::geom::poly::BBox::EMPTY, |b, p| b.union(&p.bbox()));
    let pitch = 2.0 * d;
    // a grid through the centre of the cavity's box, reaching its edges
    let (nx, ny) = (
        (b.size().x / pitch * 0.5).ceil() as i64,
        (b.size().y / pitch * 0.5).ceil() as i64,
    );
    let circle = |c: DVec2, r: f64| -> Vec<DVec2> {
        (0..24)
            .map(|k| c + DVec2::from_angle(std::f64::consts::TAU * k as f64 / 24.0) * r)
            .collect()
    };
    for i in -nx..=nx {
        for j in -ny..=ny {
            let c = b.center() + DVec2::new(i as f64, j as f64) * pitch;
            // the hole grown by the wall must lie inside the cavity
            let probe = Polygon {
                outer: crate::geom::poly::ring_from_mm(&circle(c, d * 0.5 + t)),
                holes: Vec::new(),
            };
            if clip::area_outside(std::slice::from_ref(&probe), cavity) <= 0.0 {
                out.push(crate::geom::poly::clean_ring(
                    &crate::geom::poly::ring_from_mm(&circle(c, d * 0.5)),
                ));
            }
        }
    }
    out
}
