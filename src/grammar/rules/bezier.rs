//! R9 Bézier: B(t) = P0(1-t)³ + 3P1(1-t)²t + 3P2(1-t)t² + P3t³.
//!
//! - `mode = "curve"` adds the cubic P0..P3 as an open, stroked element;
//! - `mode = "bend"` turns straight edges of the selected shapes into
//!   cubics. P0 and P3 are the edge's ends; P1 and P2 are given as [u, v]:
//!   u along the edge and v across it, both as fractions of the edge
//!   length. v > 0 bulges a closed shape outward (whatever its winding), and
//!   lies to the left of an open path.

use glam::{DAffine2, DVec2};

use crate::geom::outline::signed_area;
use crate::geom::{Outline, Seg};
use crate::grammar::trace::{Base, Trace};
use crate::grammar::{Ctx, Motif, Paint, Shape};
use crate::pattern::rule::{Bezier, BezierMode};
use crate::pattern::{PaintMode, ShapeKind};

fn v2(p: Option<[f64; 2]>) -> DVec2 {
    DVec2::from(p.unwrap_or([0.0, 0.0]))
}

/// Bend every straight edge of an outline (or those listed).
pub fn bend(o: &mut Outline, p1: DVec2, p2: DVec2, edges: Option<&[usize]>) {
    let outward = if o.closed {
        let sign = signed_area(&o.anchors()).signum();
        // for a counter-clockwise outline the outside is to the right
        -sign
    } else {
        1.0
    };
    let mut cur = o.start;
    for (i, seg) in o.segs.iter_mut().enumerate() {
        let end = seg.end();
        if let Seg::Line(b) = *seg
            && edges.is_none_or(|e| e.contains(&i))
        {
            let d = b - cur;
            let n = d.perp() * outward;
            *seg = Seg::Cubic(cur + d * p1.x + n * p1.y, cur + d * p2.x + n * p2.y, b);
        }
        cur = end;
    }
}

pub fn apply(r: &Bezier, motif: &mut Motif, ctx: &Ctx) {
    match r.mode {
        BezierMode::Curve => {
            let (p0, p3) = (v2(r.p0), v2(r.p3));
            let prim = &ctx.pattern.primitive;
            let d = p3 - p0;
            let outline = Outline::cubic(p0, v2(r.p1), v2(r.p2), p3);
            motif.shapes.push(Shape {
                kind: ShapeKind::Curve,
                labels: r.label.iter().cloned().collect(),
                trace: Trace {
                    base: Base::Outline {
                        rule: ctx.rule,
                        outline: outline.clone(),
                    },
                    steps: Vec::new(),
                },
                outline,
                frame: DAffine2::from_scale_angle_translation(
                    DVec2::splat(d.length().max(crate::geom::tol::SAME_MM)),
                    d.to_angle(),
                    (p0 + p3) * 0.5,
                ),
                paint: Paint {
                    mode: PaintMode::Stroke,
                    width: r
                        .stroke_width
                        .or(prim.stroke_width)
                        .unwrap_or(crate::pattern::primitive::DEFAULT_STROKE_WIDTH),
                    join: r
                        .join
                        .or(prim.join)
                        .unwrap_or(crate::geom::clip::Join::Round),
                },
                fillet: 0.0,
            });
        }
        BezierMode::Bend => {
            let sel = r.select();
            for s in motif.shapes.iter_mut().filter(|s| s.is_selected(&sel)) {
                bend(&mut s.outline, v2(r.p1), v2(r.p2), r.edges.as_deref());
                s.trace = Trace {
                    base: Base::Outline {
                        rule: ctx.rule,
                        outline: s.outline.clone(),
                    },
                    steps: Vec::new(),
                };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::outline::cubic_point;
    use crate::grammar::rules::testutil::*;

    fn rule(mode: BezierMode) -> Bezier {
        Bezier {
            enabled: true,
            target: None,
            of_kind: None,
            mode,
            p0: None,
            p1: None,
            p2: None,
            p3: None,
            edges: None,
            label: None,
            stroke_width: None,
            join: None,
        }
    }

    #[test]
    fn curve_element_passes_through_its_ends() {
        let p = pattern();
        let mut m = motif(vec![]);
        let mut r = rule(BezierMode::Curve);
        r.p0 = Some([0.0, 0.0]);
        r.p1 = Some([0.0, 10.0]);
        r.p2 = Some([10.0, 10.0]);
        r.p3 = Some([10.0, 0.0]);
        r.label = Some("b".into());
        apply(&r, &mut m, &ctx(&p));
        let s = &m.shapes[0];
        assert_eq!(s.kind, ShapeKind::Curve);
        let pts = s.outline.flatten(0.0, 0.01);
        assert!(close(pts[0], DVec2::ZERO) && close(*pts.last().unwrap(), DVec2::new(10.0, 0.0)));
        // the apex B(0.5) = (5, 7.5) lies within the flattening tolerance of the polyline
        let apex = DVec2::new(5.0, 7.5);
        let d = pts
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let t = ((apex - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                (a + (b - a) * t).distance(apex)
            })
            .fold(f64::MAX, f64::min);
        assert!(d <= 0.01 + 1e-9, "{d}");
    }

    #[test]
    fn bending_bulges_outward_and_keeps_corners() {
        let p = pattern();
        let mut m = motif(vec![square_at([0.0, 0.0], "a")]);
        let mut r = rule(BezierMode::Bend);
        r.p1 = Some([1.0 / 3.0, 0.3]);
        r.p2 = Some([2.0 / 3.0, 0.3]);
        r.edges = Some(vec![0]);
        apply(&r, &mut m, &ctx(&p));
        let o = &m.shapes[0].outline;
        assert!(matches!(o.segs[0], Seg::Cubic(..)));
        assert!(matches!(o.segs[1], Seg::Line(..)));
        // the bottom edge (y = -5) bulges down: B(0.5).y = -5 - 0.75 * 0.3 * 10
        if let Seg::Cubic(a, b, c) = o.segs[0] {
            let mid = cubic_point(o.start, a, b, c, 0.5);
            assert!(close(mid, DVec2::new(0.0, -5.0 - 2.25)), "{mid}");
        }
        // corners are unchanged
        assert!(close(o.start, DVec2::new(-5.0, -5.0)));
    }
}
