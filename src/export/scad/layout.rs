//! The layout and the relief as OpenSCAD: the fabric, the tiles placed
//! and trimmed, the garment pieces, and the solid over them.

use std::fmt::Write as _;

use glam::DVec2;

use super::{HOLE_FN, n, pts, v};
use crate::geom::clip;
use crate::pattern::Pattern;
use crate::pattern::resolve::{HollowTop, LoftTop, ReliefPlan, ReliefShape};
use crate::pattern::rule::RegionShape;
use crate::pattern::sections::{BaseMode, Trim};
use crate::relief::BASE_MARGIN;
use crate::units::IPoint;

pub(super) fn fabric(out: &mut String, p: &Pattern) {
    let f = &p.tiling.fabric;
    let body = match f.shape {
        RegionShape::Rect => {
            let (a, b) = f.rect_corners();
            format!("translate({}) square({})", v(a), v(b - a))
        }
        RegionShape::Circle => {
            let (c, r) = f.circle();
            let count = f.outline_mm(p.quality.tolerance).len();
            format!("translate({}) circle(r = {}, $fn = {count})", v(c), n(r))
        }
        RegionShape::Polygon => {
            let vs: Vec<DVec2> = crate::geom::points(f.vertices.as_deref());
            format!("polygon({})", pts(&vs))
        }
        RegionShape::Dxf | RegionShape::Svg => {
            // each piece as read: its outline, then each hole, one path each
            let each: Vec<String> = f
                .parts()
                .iter()
                .map(|q| {
                    let mut outer = q.region.outer.clone();
                    if crate::geom::outline::signed_area(&outer) < 0.0 {
                        outer.reverse();
                    }
                    let mut all = outer.clone();
                    let mut paths = vec![(0..outer.len()).collect::<Vec<_>>()];
                    for h in &q.region.holes {
                        paths.push((all.len()..all.len() + h.len()).collect());
                        all.extend_from_slice(h);
                    }
                    let paths: Vec<String> = paths.iter().map(|p| format!("{p:?}")).collect();
                    format!(
                        "polygon(points = {}, paths = [{}])",
                        pts(&all),
                        paths.join(", ")
                    )
                })
                .collect();
            if each.len() == 1 {
                each.concat()
            } else {
                format!("union() {{ {}; }}", each.join("; "))
            }
        }
    };
    let _ = writeln!(out, "module fabric() {body};");
    let holes: Vec<&Vec<DVec2>> = f.parts().iter().flat_map(|q| &q.region.holes).collect();
    if !holes.is_empty() {
        let each: Vec<String> = holes
            .iter()
            .map(|h| format!("polygon({});", pts(h)))
            .collect();
        let _ = writeln!(out, "module fabric_holes() {{ {} }}", each.join(" "));
    }
}

/// The module `tile(k)`: the motif placed as tile k, clipped to the fabric
/// when the tiling clips.
pub(super) fn tiles(out: &mut String, p: &Pattern, layout: &crate::tiling::Layout) {
    let c = IPoint::from_mm(layout.motif.bbox.center()).to_mm();
    let clip_fabric = p.tiling.trim == Trim::Clip;
    let _ = writeln!(
        out,
        "\n// --- tiling: {} tiles, the motif centred on its bounds ({}) and placed ---",
        layout.tiles.len(),
        v(c)
    );
    let _ = writeln!(out, "module tile(k) {{");
    for (k, t) in layout.tiles.iter().enumerate() {
        let sx = if t.mirrored { -t.scale } else { t.scale };
        let place = format!(
            "T({}) * R6({}) * R3({}, {}) * T({})",
            v(t.center),
            n(t.rotation),
            n(sx),
            n(t.scale),
            v(-c)
        );
        let placed = format!("multmatrix({place}) motif()");
        let body = if clip_fabric {
            format!("intersection() {{ {placed}; fabric(); }}")
        } else {
            placed
        };
        let _ = writeln!(
            out,
            "  // col {}, row {}\n  if (k == {k}) {body};",
            t.col, t.row
        );
    }
    let _ = writeln!(out, "}}\n");
}

/// The module `piece(k)`: tile k's relief of the resolved `shape`.
pub(super) fn pieces(
    out: &mut String,
    p: &Pattern,
    layout: &crate::tiling::Layout,
    shape: ReliefShape,
) {
    let r = &p.relief;
    let _ = writeln!(out, "module piece(k) {{");
    for (k, t) in layout.tiles.iter().enumerate() {
        let h = t.height.unwrap_or(r.height);
        let body = match shape {
            ReliefShape::Extrude => format!("linear_extrude(height = {}) tile({k})", n(h)),
            ReliefShape::Loft(top) => {
                let scale = match top {
                    LoftTop::Scale(s) => s,
                    _ => 1.0,
                };
                let c = crate::geom::triangulate::centroid(&t.polygons[0]);
                format!(
                    "translate({}) linear_extrude(height = {}, scale = {}) translate({}) tile({k})",
                    v(c),
                    n(h),
                    n(scale),
                    v(-c)
                )
            }
            ReliefShape::Hollow { wall: w, top } => {
                let open = top == HollowTop::Open;
                let (zf, depth) = if open { (w, h) } else { (w, h - 2.0 * w) };
                let mut cut = format!(
                    "translate([0, 0, {}]) linear_extrude(height = {}) offset(r = -{}, $fn = OFFSET_FN) tile({k});",
                    n(zf),
                    n(depth),
                    n(w)
                );
                if let HollowTop::Perforated(d) = top {
                    let rings: Vec<_> =
                        t.polygons.iter().flat_map(|q| q.rings().cloned()).collect();
                    let cavity = clip::offset_rings_clean(&rings, -w, 2);
                    for hole in crate::relief::perforations(&cavity, d, w) {
                        let pts: Vec<DVec2> = hole.iter().map(|q| q.to_mm()).collect();
                        let centre = pts.iter().copied().sum::<DVec2>() / pts.len() as f64;
                        let _ = write!(
                            cut,
                            " translate([{}, {}, {}]) cylinder(d = {}, h = {}, $fn = {HOLE_FN});",
                            n(centre.x),
                            n(centre.y),
                            n(h - w - 0.01),
                            n(d),
                            n(w + 0.02)
                        );
                    }
                }
                format!(
                    "difference() {{ linear_extrude(height = {}) tile({k}); {cut} }}",
                    n(h)
                )
            }
        };
        let _ = writeln!(out, "  if (k == {k}) {body};");
    }
    let _ = writeln!(out, "}}\n");
}

/// The solid: the base plate (if any) and every piece, one CGAL union.
pub(super) fn solid(out: &mut String, layout: &crate::tiling::Layout, plan: &ReliefPlan) {
    let base_t = plan.base_thickness();
    let _ = writeln!(
        out,
        "// --- the solid: one 3-D union, evaluated by CGAL ---"
    );
    let _ = writeln!(out, "union() {{");
    if let Some(base) = plan.base.filter(|_| base_t > 0.0) {
        match base.mode {
            BaseMode::Region
                if layout
                    .fabric
                    .parts()
                    .iter()
                    .any(|q| !q.region.holes.is_empty()) =>
            {
                // the offset closes in on the holes: they are cut again
                let _ = writeln!(
                    out,
                    "  linear_extrude(height = {}) difference() {{ offset(r = {}, $fn = OFFSET_FN) fabric(); fabric_holes(); }}",
                    n(base_t),
                    n(BASE_MARGIN)
                );
            }
            BaseMode::Region => {
                let _ = writeln!(
                    out,
                    "  linear_extrude(height = {}) offset(r = {}, $fn = OFFSET_FN) fabric();",
                    n(base_t),
                    n(BASE_MARGIN)
                );
            }
            _ => {
                let _ = writeln!(
                    out,
                    "  for (k = [0 : {}]) linear_extrude(height = {}) offset(r = {}, $fn = OFFSET_FN) hull() tile(k);",
                    layout.tiles.len().saturating_sub(1),
                    n(base_t),
                    n(BASE_MARGIN)
                );
            }
        }
    }
    let _ = writeln!(
        out,
        "  for (k = [0 : {}]) translate([0, 0, {}]) piece(k);",
        layout.tiles.len().saturating_sub(1),
        n(base_t)
    );
    let _ = writeln!(out, "}}");
}
