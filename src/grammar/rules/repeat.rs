//! R5 repetition: `count` units, the original included (the paper's
//! N + 1). Unit k is the original rotated by k·θ and scaled by sᵏ about the
//! pivot, then displaced by k·(Mx, My). The paper's swirl of rotated,
//! shrinking squares (Figures 3 and 5) is this rule with offset 0.

use glam::DVec2;

use crate::grammar::trace::Xf;
use crate::grammar::{Ctx, Motif, pivot_point};
use crate::pattern::rule::Repeat;

pub fn apply(r: &Repeat, motif: &mut Motif, ctx: &Ctx) {
    let sel = r.select();
    let c = pivot_point(&r.pivot, &motif.shapes, &sel, ctx.tol);
    let m = DVec2::from(r.offset.unwrap_or([0.0, 0.0]));
    let (deg, s) = (r.rotate.unwrap_or(0.0), r.scale.unwrap_or(1.0));
    let originals: Vec<_> = motif
        .shapes
        .iter()
        .filter(|x| x.is_selected(&sel))
        .cloned()
        .collect();
    for k in 1..r.count {
        for o in &originals {
            let p = c.unwrap_or_else(|| o.centroid(ctx.tol));
            motif.shapes.push(o.stepped(
                ctx.rule,
                Xf::Repeat {
                    k,
                    offset: m,
                    deg,
                    s,
                    pivot: p,
                },
            ));
        }
    }
}

/// The first copy (k, counted from 1 after the original) that would
/// reach beyond `limit` mm from the origin on either axis, or not be a
/// finite number at all, with how far it reaches. Worked out from each
/// selected shape's convex hull before any copy is made: a scale above 1
/// grows as sᵏ, so 500 copies at 10× ask for 10⁴⁹⁹ times the first.
pub fn first_beyond(r: &Repeat, motif: &Motif, ctx: &Ctx, limit: f64) -> Option<(u32, f64)> {
    let sel = r.select();
    let c = pivot_point(&r.pivot, &motif.shapes, &sel, ctx.tol);
    let m = DVec2::from(r.offset.unwrap_or([0.0, 0.0]));
    let (deg, s) = (r.rotate.unwrap_or(0.0), r.scale.unwrap_or(1.0));
    let hulls: Vec<(DVec2, Vec<DVec2>)> = motif
        .shapes
        .iter()
        .filter(|x| x.is_selected(&sel))
        .map(|o| {
            let p = c.unwrap_or_else(|| o.centroid(ctx.tol));
            let hull = crate::geom::outline::convex_hull(o.outline.flatten(o.fillet, ctx.tol));
            (p, hull)
        })
        .collect();
    for k in 1..r.count {
        let mut reach = 0.0f64;
        for (p, hull) in &hulls {
            let x = crate::grammar::matrix::repetition(k, m, deg, s, *p);
            for q in hull {
                let v = x.transform_point2(*q);
                let far = v.x.abs().max(v.y.abs());
                // NaN counts as beyond: it is no place at all
                reach = if far.is_nan() {
                    f64::INFINITY
                } else {
                    reach.max(far)
                };
            }
        }
        if reach > limit {
            return Some((k, reach));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grammar::rules::testutil::*;
    use crate::pattern::rule::Pivot;

    fn rule(count: u32, offset: [f64; 2], rotate: f64, scale: f64) -> Repeat {
        Repeat {
            enabled: true,
            target: None,
            of_kind: None,
            count,
            offset: Some(offset),
            rotate: Some(rotate),
            scale: Some(scale),
            pivot: Pivot::Center,
        }
    }

    #[test]
    fn translation_copies() {
        let p = pattern();
        let mut m = motif(vec![square_at([0.0, 0.0], "a")]);
        apply(&rule(4, [12.0, 1.0], 0.0, 1.0), &mut m, &ctx(&p));
        assert_eq!(m.shapes.len(), 4);
        for (k, s) in m.shapes.iter().enumerate() {
            assert!(close(
                s.centroid(0.01),
                DVec2::new(12.0 * k as f64, k as f64)
            ));
        }
    }

    #[test]
    fn swirl_of_rotated_scaled_squares() {
        let p = pattern();
        let mut m = motif(vec![square_at([0.0, 0.0], "a")]);
        apply(&rule(8, [0.0, 0.0], 36.0, 0.9), &mut m, &ctx(&p));
        assert_eq!(m.shapes.len(), 8);
        for (k, s) in m.shapes.iter().enumerate() {
            let v = s.outline.anchors();
            let e = v[1] - v[0];
            assert!((e.length() - 10.0 * 0.9f64.powi(k as i32)).abs() < 1e-9);
            let ang = (e.to_angle().to_degrees() - 36.0 * k as f64).rem_euclid(360.0);
            assert!(
                !(1e-6..=360.0 - 1e-6).contains(&ang),
                "copy {k} turned {ang}"
            );
            assert!(close(s.centroid(0.01), DVec2::ZERO));
        }
    }

    #[test]
    fn count_one_is_identity() {
        let p = pattern();
        let orig = motif(vec![square_at([3.0, 0.0], "a")]);
        let mut m = orig.clone();
        apply(&rule(1, [5.0, 5.0], 10.0, 0.5), &mut m, &ctx(&p));
        assert_eq!(m, orig);
    }
}
