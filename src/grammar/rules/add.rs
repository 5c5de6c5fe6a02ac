//! R2 addition: TS = S + S'. A new element is placed relative to each
//! selected shape: at its centroid, a vertex or an edge midpoint, offset by
//! the new element's `center`, and optionally turned with the anchor.

use glam::{DAffine2, DVec2};

use crate::geom::outline::cubic_point;
use crate::geom::{Outline, Seg};
use crate::grammar::matrix::frame_angle;
use crate::grammar::trace::{Source, Xf};
use crate::grammar::{Ctx, Motif, Shape, build};
use crate::pattern::rule::{Add, Anchor};

/// Point and direction (radians) of an anchor on a shape.
pub fn anchor(s: &Shape, at: Anchor, index: usize, tol: f64) -> (DVec2, f64) {
    let o: &Outline = &s.outline;
    match at {
        Anchor::Center => (s.centroid(tol), frame_angle(&s.frame)),
        Anchor::Vertex => {
            let a = o.anchors();
            (a[index % a.len()], frame_angle(&s.frame))
        }
        Anchor::Edge => {
            let n = o.segs.len().max(1);
            let i = index % n;
            let p0 = if i == 0 { o.start } else { o.segs[i - 1].end() };
            match o.segs[i] {
                Seg::Line(p1) => ((p0 + p1) * 0.5, (p1 - p0).to_angle()),
                Seg::Cubic(a, b, c) => (cubic_point(p0, a, b, c, 0.5), (c - p0).to_angle()),
            }
        }
    }
}

pub fn apply(r: &Add, motif: &mut Motif, ctx: &Ctx) {
    let sel = r.select();
    let mut added = Vec::new();
    for s in motif.shapes.iter().filter(|s| s.is_selected(&sel)) {
        let (p, dir) = anchor(s, r.at, r.index.unwrap_or(0), ctx.tol);
        let place =
            DAffine2::from_translation(p) * DAffine2::from_angle(if r.align { dir } else { 0.0 });
        let mut new = build::primitive(&r.shape, ctx.tol, None);
        new.trace = build::trace(&r.shape, Source::Rule(ctx.rule), None);
        // unset paint and fillet follow the anchor shape
        new.paint = build::paint(&r.shape, Some(&s.paint));
        new.fillet = r.shape.fillet.unwrap_or(s.fillet);
        new.step(ctx.rule, Xf::Place(place));
        added.push(new);
    }
    motif.shapes.extend(added);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grammar::rules::testutil::*;
    use crate::pattern::{Primitive, ShapeKind};

    fn rule(at: Anchor, index: Option<usize>, align: bool) -> Add {
        let mut shape = Primitive::of(ShapeKind::Circle);
        shape.size = Some(2.0);
        shape.segments = Some(16);
        shape.label = Some("b".into());
        Add {
            enabled: true,
            target: Some("a".into()),
            of_kind: None,
            shape,
            at,
            index,
            align,
        }
    }

    #[test]
    fn adds_at_centre_vertex_and_edge() {
        let p = pattern();
        let base = motif(vec![square_at([0.0, 0.0], "a")]);
        for (at, idx, want) in [
            (Anchor::Center, None, DVec2::ZERO),
            (Anchor::Vertex, Some(2), DVec2::new(5.0, 5.0)),
            (Anchor::Edge, Some(1), DVec2::new(5.0, 0.0)),
        ] {
            let mut m = base.clone();
            apply(&rule(at, idx, false), &mut m, &ctx(&p));
            assert_eq!(m.shapes.len(), 2);
            let new = &m.shapes[1];
            assert_eq!(new.kind, ShapeKind::Circle);
            assert!(
                close(new.centroid(0.01), want),
                "{at:?}: {}",
                new.centroid(0.01)
            );
            assert_eq!(new.labels, vec!["b".to_string()]);
            // inherited stroke from the anchor
            assert_eq!(new.paint, m.shapes[0].paint);
        }
    }

    #[test]
    fn offset_turns_with_the_edge_when_aligned() {
        let p = pattern();
        let mut m = motif(vec![square_at([0.0, 0.0], "a")]);
        let mut r = rule(Anchor::Edge, Some(1), true);
        // edge 1 runs up the right side (+y); an offset of +x along it is +y in the world
        r.shape.center = Some([1.0, 0.0]);
        apply(&r, &mut m, &ctx(&p));
        assert!(close(m.shapes[1].centroid(0.01), DVec2::new(5.0, 1.0)));
    }

    #[test]
    fn untargeted_shapes_get_nothing() {
        let p = pattern();
        let mut m = motif(vec![square_at([0.0, 0.0], "b")]);
        apply(&rule(Anchor::Center, None, false), &mut m, &ctx(&p));
        assert_eq!(m.shapes.len(), 1);
    }
}
