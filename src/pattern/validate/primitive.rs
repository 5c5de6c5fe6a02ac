//! The primitive S, and the shapes inside R1 and R2.

use super::{Checker, MAX_MM, MAX_SIDES, MAX_STAR_POINTS, Use, p};
use crate::error::Key;
use crate::pattern::primitive::{Primitive, ShapeKind};
use crate::pattern::spec::{MAX_FACTOR, SHAPE_KEYS};

impl Checker<'_> {
    pub(super) fn primitive(&mut self, base: &[Key], s: &Primitive, use_: Use) {
        if s.shape == ShapeKind::Tile {
            self.tile(base, s, use_);
            return;
        }
        if !self.shape_keys(base, s) {
            return;
        }
        self.placement(base, s, use_);
        if let Some(c) = &s.center {
            self.point(p(base, "center"), c);
        }
        if let Some(r) = s.rotation {
            self.angle(p(base, "rotation"), "rotation", r);
        }
        if s.shape == ShapeKind::Polygon {
            match &s.vertices {
                None => self.err(
                    base.to_vec(),
                    "a polygon needs `vertices`",
                    "vertices = [[x, y], ...] with at least 3 points",
                ),
                Some(v) => self.outline(p(base, "vertices"), v, "the polygon"),
            }
        }
        self.paint_keys(base, s);
    }

    /// The `tile` primitive: the pattern's own, and placed by its tiling
    /// alone (whose kind the tiling's checks hold to isohedral).
    fn tile(&mut self, base: &[Key], s: &Primitive, use_: Use) {
        if use_ != Use::Primary {
            self.err(
                p(base, "shape"),
                "`tile` can only be the pattern's primitive",
                "set [primitive] shape = \"tile\"; rules replace or add the other shapes",
            );
            return;
        }
        let placement = ["size", "center", "rotation", "from", "to"];
        for k in placement
            .into_iter()
            .chain(SHAPE_KEYS.iter().map(|k| k.key))
        {
            self.not_for(
                base,
                k,
                s.given(k),
                "tile",
                "other shapes: a tile takes its place and size from the tiling (tiling.edge)",
            );
        }
        self.paint_keys(base, s);
    }

    /// The keys that belong to the shape: counts, ratios, vertices. False
    /// for a shape that cannot be a primitive (nothing more is checked).
    fn shape_keys(&mut self, base: &[Key], s: &Primitive) -> bool {
        let kind = s.shape;
        let name = kind.name();
        if kind == ShapeKind::Curve {
            self.err(p(base, "shape"), "`curve` is not a primitive", "curves are added by the bezier rule; primitives: triangle, square, pentagon, hexagon, ngon, circle, star, polygon");
            return false;
        }
        // (the n-gon's own check first: a key that does not apply is
        // never the n-gon's `sides`)
        if kind == ShapeKind::Ngon {
            match s.sides {
                None => self.err(
                    p(base, "sides"),
                    "an ngon needs `sides`",
                    format!("sides = 3 to {MAX_SIDES}"),
                ),
                Some(n) if !(3..=MAX_SIDES).contains(&n) => self.err(
                    p(base, "sides"),
                    format!("sides = {n} is out of range"),
                    format!("sides = 3 to {MAX_SIDES}"),
                ),
                _ => {}
            }
        }
        for k in SHAPE_KEYS {
            self.not_for(
                base,
                k.key,
                s.given(k.key) && !k.applies_to(kind),
                name,
                k.words,
            );
        }
        if let Some(n) = s.segments
            && !(3..=MAX_SIDES).contains(&n)
        {
            self.err(
                p(base, "segments"),
                format!("segments = {n} is out of range"),
                format!("segments = 3 to {MAX_SIDES}"),
            );
        }
        if let Some(t) = s.tolerance {
            self.positive(p(base, "tolerance"), "tolerance", t, 10.0);
        }
        if let Some(n) = s.points
            && !(3..=MAX_STAR_POINTS).contains(&n)
        {
            self.err(
                p(base, "points"),
                format!("points = {n} is out of range"),
                format!("points = 3 to {MAX_STAR_POINTS}"),
            );
        }
        if let Some(r) = s.inner_ratio
            && self.finite(p(base, "inner_ratio"), r)
            && !(r > 0.0 && r < 1.0)
        {
            self.err(
                p(base, "inner_ratio"),
                format!("inner_ratio = {r} is out of range"),
                "0 < inner_ratio < 1",
            );
        }
        true
    }

    /// Where and how large: size, or two reference points, or (for a
    /// polygon) neither; a replacement takes its place from what it
    /// replaces.
    fn placement(&mut self, base: &[Key], s: &Primitive, use_: Use) {
        let name = s.shape.name();
        let poly = s.shape == ShapeKind::Polygon;
        let two_points = s.from.is_some() || s.to.is_some();
        if use_ == Use::Replacement {
            for (k, present) in [
                ("size", s.size.is_some()),
                ("center", s.center.is_some()),
                ("from", s.from.is_some()),
                ("to", s.to.is_some()),
            ] {
                if present {
                    self.err(p(base, k), format!("`{k}` cannot be set on a replacement"), "a replacement takes the place, size and turn of the shape it replaces; use the rule's `scale` and `rotation`");
                }
            }
        } else if poly {
            for (k, present) in [
                ("size", s.size.is_some()),
                ("from", s.from.is_some()),
                ("to", s.to.is_some()),
            ] {
                self.not_for(
                    base,
                    k,
                    present,
                    name,
                    "regular shapes; a polygon is given by `vertices`",
                );
            }
        } else if two_points {
            match (s.from, s.to) {
                (Some(a), Some(b)) => {
                    self.point(p(base, "from"), &a);
                    self.point(p(base, "to"), &b);
                    if (a[0] - b[0]).hypot(a[1] - b[1]) < crate::geom::tol::NO_LENGTH_MM {
                        self.err(
                            p(base, "to"),
                            "`from` and `to` are the same point",
                            "the two reference points must differ",
                        );
                    }
                }
                (Some(_), None) => self.err(
                    p(base, "from"),
                    "`from` needs `to`",
                    "give both reference points, or `size`",
                ),
                _ => self.err(
                    p(base, "to"),
                    "`to` needs `from`",
                    "give both reference points, or `size`",
                ),
            }
            for (k, present) in [
                ("size", s.size.is_some()),
                ("center", s.center.is_some()),
                ("rotation", s.rotation.is_some()),
            ] {
                if present {
                    self.err(
                        p(base, k),
                        format!("`{k}` conflicts with the reference points `from`/`to`"),
                        "place a primitive either by size, center and rotation, or by from and to",
                    );
                }
            }
        } else {
            match s.size {
                None => self.err(base.to_vec(), format!("this {name} has no `size`"), "add size = <mm> (edge length; diameter for circles and stars), or two reference points from/to"),
                Some(v) => self.positive(p(base, "size"), "size", v, MAX_MM),
            }
        }
    }

    /// The fillet, the stroke and the label.
    fn paint_keys(&mut self, base: &[Key], s: &Primitive) {
        if let Some(f) = s.fillet
            && self.finite(p(base, "fillet"), f)
            && !(0.0..=MAX_MM).contains(&f)
        {
            self.err(
                p(base, "fillet"),
                format!("fillet = {f} is negative"),
                "fillet ≥ 0 mm (0 = sharp corners; the paper asks for r ≥ 1 mm)",
            );
        }
        if let Some(w) = s.stroke_width {
            self.positive(p(base, "stroke_width"), "stroke_width", w, MAX_FACTOR);
        }
        if let Some(l) = &s.label {
            self.label(p(base, "label"), l);
        }
    }
}
