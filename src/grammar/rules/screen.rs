//! R8 screening: S' = { sᵢ ∈ S | (xᵢ, yᵢ) ∈ Ω }. Selected shapes are kept
//! when their centroid (or, with `test = "all"`, every point of the
//! outline) lies in Ω; shapes the rule does not select are always kept.

use crate::grammar::{Ctx, Motif, Shape};
use crate::pattern::rule::{Screen, ScreenTest};

pub fn inside(r: &Screen, s: &Shape, tol: f64) -> bool {
    match r.test {
        ScreenTest::Centroid => r.region.contains(s.centroid(tol)),
        ScreenTest::All => s
            .outline
            .flatten(s.fillet, tol)
            .iter()
            .all(|p| r.region.contains(*p)),
    }
}

pub fn apply(r: &Screen, motif: &mut Motif, ctx: &Ctx) {
    let sel = r.select();
    motif
        .shapes
        .retain(|s| !s.is_selected(&sel) || inside(r, s, ctx.tol) != r.invert);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grammar::rules::testutil::*;
    use crate::pattern::rule::{Region, RegionShape};

    fn rule(region: Region, test: ScreenTest, invert: bool) -> Screen {
        Screen {
            enabled: true,
            target: None,
            of_kind: None,
            region,
            test,
            invert,
        }
    }

    fn row() -> Motif {
        motif(
            (0..5)
                .map(|i| square_at([i as f64 * 10.0, 0.0], "a"))
                .collect(),
        )
    }

    #[test]
    fn centroid_test_in_a_rectangle() {
        let p = pattern();
        let mut m = row();
        // centroids at 0, 10, 20, 30, 40: keep 10 and 20
        apply(
            &rule(
                Region::rect([5.0, -1.0], [20.0, 2.0]),
                ScreenTest::Centroid,
                false,
            ),
            &mut m,
            &ctx(&p),
        );
        assert_eq!(m.shapes.len(), 2);
        let mut m = row();
        apply(
            &rule(
                Region::rect([5.0, -1.0], [20.0, 2.0]),
                ScreenTest::Centroid,
                true,
            ),
            &mut m,
            &ctx(&p),
        );
        assert_eq!(m.shapes.len(), 3);
    }

    #[test]
    fn every_point_test_in_a_circle() {
        let p = pattern();
        let c = Region {
            center: Some([0.0, 0.0]),
            radius: Some(7.1),
            ..Region::of_shape(RegionShape::Circle)
        };
        let mut m = row();
        // the first square's corners are 7.07 mm out: inside; the rest are not
        apply(&rule(c.clone(), ScreenTest::All, false), &mut m, &ctx(&p));
        assert_eq!(m.shapes.len(), 1);
        let mut m = row();
        let mut tight = c;
        tight.radius = Some(7.0);
        apply(&rule(tight, ScreenTest::All, false), &mut m, &ctx(&p));
        assert_eq!(m.shapes.len(), 0);
    }
}
