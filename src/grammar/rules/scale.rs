//! R3 scaling: TS = λS with diag(λx, λy, 1), about the pivot.

use crate::grammar::trace::Xf;
use crate::grammar::{Ctx, Motif, transform_selected};
use crate::pattern::rule::Scale;
use glam::DVec2;

/// λx and λy of a scale rule.
pub fn factors(r: &Scale) -> (f64, f64) {
    let f = r.factor.unwrap_or(1.0);
    (r.sx.unwrap_or(f), r.sy.unwrap_or(f))
}

pub fn apply(r: &Scale, motif: &mut Motif, ctx: &Ctx) {
    let (sx, sy) = factors(r);
    transform_selected(
        motif,
        &r.select(),
        &r.pivot,
        |pivot| Xf::Scale {
            l: DVec2::new(sx, sy),
            pivot,
        },
        ctx,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grammar::rules::testutil::*;
    use crate::pattern::rule::Pivot;

    fn rule(sx: f64, sy: f64, pivot: Pivot) -> Scale {
        Scale {
            enabled: true,
            target: None,
            of_kind: None,
            factor: None,
            sx: Some(sx),
            sy: Some(sy),
            pivot,
        }
    }

    #[test]
    fn non_uniform_about_origin_matches_table_1() {
        let p = pattern();
        let mut m = motif(vec![square_at([10.0, 10.0], "a")]);
        apply(&rule(2.0, 0.5, Pivot::Origin), &mut m, &ctx(&p));
        let b = m.shapes[0].bbox(0.01);
        // x in [5, 15] → [10, 30]; y in [5, 15] → [2.5, 7.5]
        assert!(close(b.min, DVec2::new(10.0, 2.5)) && close(b.max, DVec2::new(30.0, 7.5)));
    }

    #[test]
    fn about_each_centre_keeps_centres() {
        let p = pattern();
        let mut m = motif(vec![
            square_at([10.0, 0.0], "a"),
            square_at([-10.0, 0.0], "a"),
        ]);
        apply(&rule(0.5, 0.5, Pivot::Each), &mut m, &ctx(&p));
        for (s, c) in m.shapes.iter().zip([10.0, -10.0]) {
            assert!(close(s.centroid(0.01), DVec2::new(c, 0.0)));
            assert!((s.bbox(0.01).size().x - 5.0).abs() < 1e-9);
        }
    }

    #[test]
    fn about_the_selection_centre_by_default() {
        let p = pattern();
        let mut m = motif(vec![
            square_at([10.0, 0.0], "a"),
            square_at([-10.0, 0.0], "b"),
        ]);
        let mut r = rule(2.0, 2.0, Pivot::Center);
        r.target = Some("a".into());
        apply(&r, &mut m, &ctx(&p));
        assert!(close(m.shapes[0].centroid(0.01), DVec2::new(10.0, 0.0)));
        assert!((m.shapes[0].bbox(0.01).size().x - 20.0).abs() < 1e-9);
        assert!(
            (m.shapes[1].bbox(0.01).size().x - 10.0).abs() < 1e-9,
            "untargeted shape unchanged"
        );
    }
}
