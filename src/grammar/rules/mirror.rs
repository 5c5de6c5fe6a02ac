//! R4 mirroring: TS = KS with diag(Kx, Ky, 1), Kx, Ky = ±1, about the
//! pivot, or a reflection about any line. The original is kept by default.

use glam::DVec2;

use crate::grammar::trace::Xf;
use crate::grammar::{Ctx, Motif, pivot_point};
use crate::pattern::rule::{Mirror, MirrorAxis};

/// Kx and Ky of an axis.
pub fn k(axis: MirrorAxis) -> (f64, f64) {
    match axis {
        MirrorAxis::X => (1.0, -1.0),
        MirrorAxis::Y => (-1.0, 1.0),
        MirrorAxis::Both => (-1.0, -1.0),
    }
}

pub fn apply(r: &Mirror, motif: &mut Motif, ctx: &Ctx) {
    let sel = r.select();
    let c = pivot_point(&r.pivot, &motif.shapes, &sel, ctx.tol);
    let mut images = Vec::new();
    for s in motif.shapes.iter_mut().filter(|s| s.is_selected(&sel)) {
        let xf = match (&r.line, r.axis) {
            (Some([a, b]), _) => Xf::MirrorLine {
                a: DVec2::from(*a),
                b: DVec2::from(*b),
            },
            (None, Some(axis)) => {
                let (kx, ky) = k(axis);
                Xf::Mirror {
                    k: DVec2::new(kx, ky),
                    pivot: c.unwrap_or_else(|| s.centroid(ctx.tol)),
                }
            }
            (None, None) => continue,
        };
        if r.keep {
            images.push(s.stepped(ctx.rule, xf));
        } else {
            s.step(ctx.rule, xf);
        }
    }
    motif.shapes.extend(images);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grammar::rules::testutil::*;
    use crate::pattern::rule::Pivot;

    fn rule(axis: Option<MirrorAxis>, line: Option<[[f64; 2]; 2]>, keep: bool) -> Mirror {
        Mirror {
            enabled: true,
            target: None,
            of_kind: None,
            axis,
            line,
            keep,
            pivot: Pivot::Origin,
        }
    }

    #[test]
    fn over_the_y_axis_keeps_the_original() {
        let p = pattern();
        let mut m = motif(vec![square_at([10.0, 3.0], "a")]);
        apply(&rule(Some(MirrorAxis::Y), None, true), &mut m, &ctx(&p));
        assert_eq!(m.shapes.len(), 2);
        assert!(close(m.shapes[1].centroid(0.01), DVec2::new(-10.0, 3.0)));
        assert_eq!(m.shapes[1].labels, m.shapes[0].labels);
    }

    #[test]
    fn over_the_x_axis_without_keeping() {
        let p = pattern();
        let mut m = motif(vec![square_at([10.0, 3.0], "a")]);
        apply(&rule(Some(MirrorAxis::X), None, false), &mut m, &ctx(&p));
        assert_eq!(m.shapes.len(), 1);
        assert!(close(m.shapes[0].centroid(0.01), DVec2::new(10.0, -3.0)));
    }

    #[test]
    fn about_a_line_and_twice_is_identity() {
        let p = pattern();
        let orig = motif(vec![square_at([10.0, 3.0], "a")]);
        let mut m = orig.clone();
        let r = rule(None, Some([[0.0, 0.0], [1.0, 1.0]]), false);
        apply(&r, &mut m, &ctx(&p));
        assert!(close(m.shapes[0].centroid(0.01), DVec2::new(3.0, 10.0)));
        apply(&r, &mut m, &ctx(&p));
        for (a, b) in m.shapes[0]
            .outline
            .anchors()
            .iter()
            .zip(orig.shapes[0].outline.anchors())
        {
            assert!(close(*a, b));
        }
    }
}
