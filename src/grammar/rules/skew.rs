//! R7 skewing: TS = HS with the standard shear x' = x + Hx·y,
//! y' = Hy·x + y about the pivot (see [`crate::grammar::matrix::skewing`]
//! for the typo in Table 1).

use glam::DVec2;

use crate::grammar::trace::Xf;
use crate::grammar::{Ctx, Motif, transform_selected};
use crate::pattern::rule::Skew;

pub fn apply(r: &Skew, motif: &mut Motif, ctx: &Ctx) {
    transform_selected(
        motif,
        &r.select(),
        &r.pivot,
        |pivot| Xf::Skew {
            h: DVec2::new(r.hx, r.hy),
            pivot,
        },
        ctx,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::outline::signed_area;
    use crate::grammar::rules::testutil::*;
    use crate::pattern::rule::Pivot;

    #[test]
    fn horizontal_shear_makes_a_parallelogram_of_equal_area() {
        let p = pattern();
        let mut m = motif(vec![square_at([0.0, 0.0], "a")]);
        let r = Skew {
            enabled: true,
            target: None,
            of_kind: None,
            hx: 0.5,
            hy: 0.0,
            pivot: Pivot::Origin,
        };
        apply(&r, &mut m, &ctx(&p));
        let v = m.shapes[0].outline.anchors();
        // top corners move by 0.5 * 5 to the right, bottom ones to the left
        assert!(close(v[0], DVec2::new(-7.5, -5.0)));
        assert!(close(v[2], DVec2::new(7.5, 5.0)));
        assert!((signed_area(&v) - 100.0).abs() < 1e-9);
    }
}
