//! Primitives as shapes. Each regular primitive is built at unit size in a
//! canonical position and mapped into place by its frame:
//!
//! - n-gons (triangle..hexagon, ngon): edge length 1, centred on the origin,
//!   the first edge horizontal at the bottom, from vertex 0 to vertex 1;
//! - circle: diameter 1, vertex 0 on the +x axis (as OpenSCAD's `circle`);
//! - star: outer diameter 1, the first tip on the +y axis.
//!
//! `size` is therefore the edge length of polygons and the (outer) diameter
//! of circles and stars.

use std::f64::consts::{PI, TAU};

use glam::{DAffine2, DVec2};

use super::trace::{Source, Trace};
use super::{Paint, Shape};
use crate::geom::Outline;
use crate::geom::clip::Join;
use crate::geom::outline::{arc_steps, centroid, signed_area};
use crate::pattern::primitive::DEFAULT_STROKE_WIDTH;
use crate::pattern::{PaintMode, Primitive, ShapeKind};

/// Side count of a regular polygon primitive.
pub fn sides(p: &Primitive) -> Option<u32> {
    p.shape.fixed_sides().or(if p.shape == ShapeKind::Ngon {
        p.sides
    } else {
        None
    })
}

/// Vertices of an n-gon with unit edge: the first edge runs from
/// (-0.5, -a) to (0.5, -a), a being the apothem.
pub fn unit_ngon(n: u32) -> Vec<DVec2> {
    let r = 0.5 / (PI / n as f64).sin();
    let a0 = -PI / 2.0 - PI / n as f64;
    (0..n)
        .map(|k| DVec2::from_angle(a0 + TAU * k as f64 / n as f64) * r)
        .collect()
}

/// Circle of unit diameter with `n` vertices.
pub fn unit_circle(n: u32) -> Vec<DVec2> {
    (0..n)
        .map(|k| DVec2::from_angle(TAU * k as f64 / n as f64) * 0.5)
        .collect()
}

/// Star of unit outer diameter.
pub fn unit_star(points: u32, inner: f64) -> Vec<DVec2> {
    (0..2 * points)
        .map(|k| {
            let r = if k % 2 == 0 { 0.5 } else { 0.5 * inner };
            DVec2::from_angle(PI / 2.0 + PI * k as f64 / points as f64) * r
        })
        .collect()
}

/// Segment count of a circle of radius `r` mm.
pub fn circle_segments(p: &Primitive, r: f64, default_tol: f64) -> u32 {
    p.segments.unwrap_or_else(|| {
        let tol = p.tolerance.unwrap_or(default_tol);
        (arc_steps(r, TAU, tol) as u32).clamp(8, crate::pattern::validate::MAX_SIDES)
    })
}

/// The `tile` primitive as the polygon it stands for: its isohedral
/// tiling's prototile at the tiling's edge about the tile's centre (the
/// motif's origin), inset so that painted tiles keep the gap: by half the
/// gap for a fill, and by half the stroke more for a stroke. Any other
/// primitive as it is.
pub fn resolved<'a>(
    p: &crate::pattern::Pattern,
    prim: &'a Primitive,
) -> Result<std::borrow::Cow<'a, Primitive>, crate::error::Problem> {
    use crate::error::{Key, Problem};
    use crate::geom::isohedral::TILE_EDGE;
    if prim.shape != ShapeKind::Tile {
        return Ok(std::borrow::Cow::Borrowed(prim));
    }
    let t = &p.tiling;
    let at = |k: &str| vec![Key::Field("tiling".into()), Key::Field(k.into())];
    let proto = t.prototile().map_err(|e| {
        Problem::new(at("type"), e)
            .help("the tile primitive needs kind = \"isohedral\" and one of its types")
    })?;
    let edge = t.edge.unwrap_or(TILE_EDGE);
    let paint = paint(prim, None);
    let inset = 0.5 * t.gap
        + if paint.mode == PaintMode::Stroke {
            0.5 * paint.width
        } else {
            0.0
        };
    let outline: Vec<DVec2> = proto.outline.iter().map(|q| *q * edge).collect();
    // mitred: the inset keeps the outline's own points, no arcs between
    let tile = crate::geom::poly::Polygon {
        outer: crate::geom::poly::ring_from_mm(&outline),
        holes: Vec::new(),
    };
    let inset_tile = crate::geom::clip::offset_each_miter(std::slice::from_ref(&tile), -inset);
    let Some(ring) = inset_tile
        .iter()
        .map(|p| &p.outer)
        .max_by_key(|r| crate::geom::poly::ring_area2(r))
        .filter(|r| crate::geom::poly::ring_area2(r) > 0)
    else {
        return Err(Problem::new(
            at("edge"),
            format!(
                "a tile of edge {edge} mm leaves nothing once inset by {inset} mm for the gap{}",
                if paint.mode == PaintMode::Stroke {
                    " and half the stroke"
                } else {
                    ""
                }
            ),
        )
        .help("lengthen tiling.edge, or lower the gap or the stroke width"));
    };
    let vertices = ring.iter().map(|q| q.to_mm().to_array()).collect();
    Ok(std::borrow::Cow::Owned(Primitive {
        shape: ShapeKind::Polygon,
        vertices: Some(vertices),
        ..prim.clone()
    }))
}

/// The frame that places a unit primitive by size/center/rotation or by
/// the two reference points.
fn placement(p: &Primitive) -> DAffine2 {
    if let (Some(a), Some(b)) = (p.from, p.to) {
        let (a, b) = (DVec2::from(a), DVec2::from(b));
        let d = b - a;
        let len = d.length();
        let ang = d.to_angle();
        return match p.shape {
            ShapeKind::Circle => {
                DAffine2::from_scale_angle_translation(DVec2::splat(2.0 * len), ang, a)
            }
            ShapeKind::Star => {
                DAffine2::from_scale_angle_translation(DVec2::splat(2.0 * len), ang - PI / 2.0, a)
            }
            _ => {
                let v0 = unit_ngon(sides(p).unwrap_or(4))[0];
                DAffine2::from_scale_angle_translation(DVec2::splat(len), ang, a)
                    * DAffine2::from_translation(-v0)
            }
        };
    }
    let size = p.size.unwrap_or(1.0);
    let c = DVec2::from(p.center.unwrap_or([0.0, 0.0]));
    DAffine2::from_scale_angle_translation(
        DVec2::splat(size),
        p.rotation.unwrap_or(0.0).to_radians(),
        c,
    )
}

/// The paint of a primitive, its unset fields taken from `inherit` (or the
/// defaults: stroke, 2 mm, round joins).
pub fn paint(p: &Primitive, inherit: Option<&Paint>) -> Paint {
    Paint {
        mode: p
            .paint
            .or(inherit.map(|i| i.mode))
            .unwrap_or(PaintMode::Stroke),
        width: p
            .stroke_width
            .or(inherit.map(|i| i.width))
            .unwrap_or(DEFAULT_STROKE_WIDTH),
        join: p.join.or(inherit.map(|i| i.join)).unwrap_or(Join::Round),
    }
}

/// Unit vertices and the frame for a primitive. `within` is an outer frame
/// for replacements (the replaced shape's); the primitive's own placement
/// is then ignored.
fn geometry(p: &Primitive, tol: f64, within: Option<DAffine2>) -> (Vec<DVec2>, DAffine2) {
    let frame = within.unwrap_or_else(|| placement(p));
    let scale = frame.matrix2.determinant().abs().sqrt();
    let verts = match p.shape {
        ShapeKind::Circle => unit_circle(circle_segments(p, 0.5 * scale, tol)),
        ShapeKind::Star => unit_star(p.points.unwrap_or(5), p.inner_ratio.unwrap_or(0.5)),
        ShapeKind::Polygon => {
            let v: Vec<DVec2> = crate::geom::points(p.vertices.as_deref());
            if within.is_some() {
                // a replacement polygon's vertices are in units of the replaced shape
                v
            } else {
                // a primary polygon is in mm; its frame is centred on the centroid
                // with the size of the square of equal area
                let m = DAffine2::from_translation(DVec2::from(p.center.unwrap_or([0.0, 0.0])))
                    * DAffine2::from_angle(p.rotation.unwrap_or(0.0).to_radians());
                let placed: Vec<DVec2> = v.iter().map(|q| m.transform_point2(*q)).collect();
                let c = centroid(&placed, true);
                let s = signed_area(&placed)
                    .abs()
                    .sqrt()
                    .max(crate::geom::tol::SAME_MM);
                let f = DAffine2::from_scale_angle_translation(
                    DVec2::splat(s),
                    p.rotation.unwrap_or(0.0).to_radians(),
                    c,
                );
                let inv = f.inverse();
                return (placed.iter().map(|q| inv.transform_point2(*q)).collect(), f);
            }
        }
        ShapeKind::Curve => Vec::new(),
        _ => unit_ngon(sides(p).unwrap_or(4)),
    };
    (verts, frame)
}

/// The trace of a primitive built from `source`: its unit form (for a
/// primary `polygon`, its vertices as given) and the placement onto it.
pub fn trace(p: &Primitive, source: Source, within: Option<DAffine2>) -> Trace {
    let place = match (within, p.shape) {
        (Some(f), _) => f,
        (None, ShapeKind::Polygon) => {
            DAffine2::from_translation(DVec2::from(p.center.unwrap_or([0.0, 0.0])))
                * DAffine2::from_angle(p.rotation.unwrap_or(0.0).to_radians())
        }
        (None, _) => placement(p),
    };
    Trace::primitive(source, place)
}

/// Build a primitive as a shape. With `within`, it is built in that frame
/// (a replacement), inheriting the paint, fillet and labels of `like`.
pub fn primitive(p: &Primitive, tol: f64, like: Option<(&Shape, DAffine2)>) -> Shape {
    let (mut verts, frame) = geometry(p, tol, like.map(|l| l.1));
    if signed_area(&verts) < 0.0 {
        verts.reverse();
    }
    let outline = Outline::polygon(&verts).transformed(&frame);
    let inherit = like.map(|l| &l.0.paint);
    let labels = match (&p.label, like) {
        (Some(l), _) => vec![l.clone()],
        (None, Some((s, _))) => s.labels.clone(),
        (None, None) => Vec::new(),
    };
    Shape {
        kind: p.shape,
        labels,
        outline,
        frame,
        paint: paint(p, inherit),
        fillet: p.fillet.or(like.map(|l| l.0.fillet)).unwrap_or(0.0),
        trace: trace(p, Source::Main, like.map(|l| l.1)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prim(kind: ShapeKind) -> Primitive {
        let mut p = Primitive::of(kind);
        p.size = Some(10.0);
        p
    }

    #[test]
    fn regular_polygons_have_the_given_edge_length() {
        for (kind, n) in [
            (ShapeKind::Triangle, 3),
            (ShapeKind::Square, 4),
            (ShapeKind::Pentagon, 5),
            (ShapeKind::Hexagon, 6),
        ] {
            let s = primitive(&prim(kind), 0.01, None);
            let v = s.outline.anchors();
            assert_eq!(v.len(), n);
            for i in 0..n {
                assert!((v[i].distance(v[(i + 1) % n]) - 10.0).abs() < 1e-9);
            }
            // centred on the origin, counter-clockwise
            assert!(s.centroid(0.01).length() < 1e-9);
            assert!(signed_area(&v) > 0.0);
        }
    }

    #[test]
    fn square_is_axis_aligned_and_centred() {
        let s = primitive(&prim(ShapeKind::Square), 0.01, None);
        let b = s.bbox(0.01);
        assert!(
            (b.min - DVec2::splat(-5.0)).length() < 1e-9
                && (b.max - DVec2::splat(5.0)).length() < 1e-9
        );
    }

    #[test]
    fn two_reference_points_give_the_first_edge() {
        let mut p = Primitive::of(ShapeKind::Hexagon);
        p.from = Some([1.0, 1.0]);
        p.to = Some([1.0, 5.0]);
        let s = primitive(&p, 0.01, None);
        let v = s.outline.anchors();
        assert!((v[0] - DVec2::new(1.0, 1.0)).length() < 1e-9);
        assert!((v[1] - DVec2::new(1.0, 5.0)).length() < 1e-9);
        // the hexagon lies to the left of the edge (x < 1)
        assert!(s.centroid(0.01).x < 1.0);
        let mut c = Primitive::of(ShapeKind::Circle);
        c.from = Some([0.0, 0.0]);
        c.to = Some([3.0, 4.0]);
        c.segments = Some(36);
        let s = primitive(&c, 0.01, None);
        assert!(
            s.outline
                .anchors()
                .iter()
                .all(|q| (q.length() - 5.0).abs() < 1e-9)
        );
        assert!((s.outline.anchors()[0] - DVec2::new(3.0, 4.0)).length() < 1e-9);
    }

    #[test]
    fn circle_segments_from_tolerance() {
        let mut c = prim(ShapeKind::Circle);
        c.tolerance = Some(0.01);
        let s = primitive(&c, 0.5, None);
        let n = s.outline.anchors().len();
        // chord error r(1 - cos(pi/n)) within 0.01 for r = 5
        assert!(5.0 * (1.0 - (PI / n as f64).cos()) <= 0.01);
        assert!(5.0 * (1.0 - (PI / (n - 1) as f64).cos()) > 0.01 * 0.9);
    }

    #[test]
    fn star_points_and_ratio() {
        let mut s = prim(ShapeKind::Star);
        s.points = Some(6);
        s.inner_ratio = Some(0.4);
        let sh = primitive(&s, 0.01, None);
        let v = sh.outline.anchors();
        assert_eq!(v.len(), 12);
        assert!((v[0] - DVec2::new(0.0, 5.0)).length() < 1e-9);
        assert!((v[1].length() - 2.0).abs() < 1e-9);
    }

    #[test]
    fn custom_polygon_keeps_its_vertices() {
        let mut p = Primitive::of(ShapeKind::Polygon);
        p.vertices = Some(vec![[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]]);
        let s = primitive(&p, 0.01, None);
        let v = s.outline.anchors();
        assert!((v[1] - DVec2::new(4.0, 0.0)).length() < 1e-9);
        assert!((signed_area(&v) - 6.0).abs() < 1e-9);
    }
}
