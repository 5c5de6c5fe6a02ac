//! R6 rotation: TS = RS, θ counter-clockwise about the pivot.

use crate::grammar::trace::Xf;
use crate::grammar::{Ctx, Motif, transform_selected};
use crate::pattern::rule::Rotate;

pub fn apply(r: &Rotate, motif: &mut Motif, ctx: &Ctx) {
    transform_selected(
        motif,
        &r.select(),
        &r.pivot,
        |pivot| Xf::Rotate {
            deg: r.angle,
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
    use glam::DVec2;

    fn rule(angle: f64, pivot: Pivot) -> Rotate {
        Rotate {
            enabled: true,
            target: None,
            of_kind: None,
            angle,
            pivot,
        }
    }

    #[test]
    fn about_origin_and_about_a_point() {
        let p = pattern();
        let mut m = motif(vec![square_at([10.0, 0.0], "a")]);
        apply(&rule(90.0, Pivot::Origin), &mut m, &ctx(&p));
        assert!(close(m.shapes[0].centroid(0.01), DVec2::new(0.0, 10.0)));
        apply(&rule(180.0, Pivot::Point([0.0, 5.0])), &mut m, &ctx(&p));
        assert!(close(m.shapes[0].centroid(0.01), DVec2::new(0.0, 0.0)));
    }

    #[test]
    fn about_own_centre_turns_the_edges() {
        let p = pattern();
        let mut m = motif(vec![square_at([10.0, 0.0], "a")]);
        apply(&rule(45.0, Pivot::Center), &mut m, &ctx(&p));
        assert!(close(m.shapes[0].centroid(0.01), DVec2::new(10.0, 0.0)));
        let b = m.shapes[0].bbox(0.01);
        assert!((b.size().x - 10.0 * 2f64.sqrt()).abs() < 1e-9);
    }
}
