//! R1 replacement: TS = S'. Each selected shape is replaced by another
//! primitive built in the shape's own frame, so the replacement keeps its
//! place, size and turn (and any mirroring or shear applied so far).

use glam::{DAffine2, DVec2};

use crate::grammar::trace::Source;
use crate::grammar::{Ctx, Motif, build};
use crate::pattern::rule::Replace;

pub fn apply(r: &Replace, motif: &mut Motif, ctx: &Ctx) {
    let sel = r.select();
    let extra = DAffine2::from_scale_angle_translation(
        DVec2::splat(r.scale.unwrap_or(1.0)),
        r.rotation.unwrap_or(0.0).to_radians(),
        DVec2::ZERO,
    );
    for s in motif.shapes.iter_mut() {
        if s.is_selected(&sel) {
            let frame = s.frame * extra;
            let mut new = build::primitive(&r.with, ctx.tol, Some((s, frame)));
            // the replacement keeps the steps that placed the shape, and
            // starts from the old base placement turned and scaled by `extra`
            let place = s.trace.steps_matrix().inverse() * frame;
            new.trace = build::trace(&r.with, Source::Rule(ctx.rule), Some(place));
            new.trace.steps = std::mem::take(&mut s.trace.steps);
            *s = new;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grammar::rules::testutil::*;
    use crate::pattern::{Primitive, ShapeKind};

    fn rule(kind: ShapeKind, target: Option<&str>) -> Replace {
        let mut with = Primitive::of(kind);
        with.segments = (kind == ShapeKind::Circle).then_some(32);
        Replace {
            enabled: true,
            target: target.map(String::from),
            of_kind: None,
            with,
            scale: None,
            rotation: None,
        }
    }

    #[test]
    fn replaces_only_the_target_label_in_place() {
        let p = pattern();
        let mut m = motif(vec![
            square_at([0.0, 0.0], "a"),
            square_at([20.0, 0.0], "b"),
        ]);
        apply(&rule(ShapeKind::Circle, Some("b")), &mut m, &ctx(&p));
        assert_eq!(m.shapes[0].kind, ShapeKind::Square);
        assert_eq!(m.shapes[1].kind, ShapeKind::Circle);
        // same centre; diameter = the square's edge length (same size number)
        let c = &m.shapes[1];
        assert!(close(c.centroid(0.01), DVec2::new(20.0, 0.0)));
        assert!(
            c.outline
                .anchors()
                .iter()
                .all(|q| (q.distance(DVec2::new(20.0, 0.0)) - 5.0).abs() < 1e-9)
        );
        assert_eq!(c.labels, vec!["b".to_string()]);
    }

    #[test]
    fn replacement_follows_the_frame_turn_and_kind_filter() {
        let p = pattern();
        let mut sq = square_at([0.0, 0.0], "a");
        sq.transform(&crate::grammar::matrix::rotation(30.0));
        let mut m = motif(vec![sq]);
        let mut r = rule(ShapeKind::Triangle, None);
        r.of_kind = Some(ShapeKind::Circle);
        apply(&r, &mut m, &ctx(&p));
        assert_eq!(
            m.shapes[0].kind,
            ShapeKind::Square,
            "kind filter leaves squares alone"
        );
        r.of_kind = Some(ShapeKind::Square);
        apply(&r, &mut m, &ctx(&p));
        let v = m.shapes[0].outline.anchors();
        assert_eq!(v.len(), 3);
        // the first edge turned 30°, edge length still 10
        let e = v[1] - v[0];
        assert!((e.length() - 10.0).abs() < 1e-9);
        assert!((e.to_angle().to_degrees() - 30.0).abs() < 1e-9);
    }
}
