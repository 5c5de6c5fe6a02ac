//! The rules of the stack (Table 1: R1 to R9).

use super::{Checker, MAX_REPEAT, Use, p};
use crate::error::Key;
use crate::pattern::rule::{self, BezierMode, Rule};
use crate::pattern::spec::{MAX_FACTOR, MAX_REPEAT_SCALE, MAX_SKEW, MIN_FACTOR};

impl Checker<'_> {
    pub(super) fn rule(&mut self, i: usize, r: &Rule) {
        let base = vec![Key::Field("rules".into()), Key::Index(i)];
        let sel = r.select();
        if let Some(t) = sel.target {
            self.label(p(&base, "target"), t);
        }
        match r {
            Rule::Replace(x) => {
                self.primitive(&p(&base, "with"), &x.with, Use::Replacement);
                if let Some(s) = x.scale {
                    self.positive(p(&base, "scale"), "scale", s, MAX_FACTOR);
                }
                if let Some(a) = x.rotation {
                    self.angle(p(&base, "rotation"), "rotation", a);
                }
            }
            Rule::Add(x) => {
                self.primitive(&p(&base, "shape"), &x.shape, Use::Added);
                if x.index.is_some() && x.at == rule::Anchor::Center {
                    self.err(
                        p(&base, "index"),
                        "`index` needs at = \"vertex\" or \"edge\"",
                        "remove `index`, or anchor at a vertex or an edge",
                    );
                }
            }
            Rule::Scale(x) => self.scale_rule(&base, x),
            Rule::Mirror(x) => self.mirror_rule(&base, x),
            Rule::Repeat(x) => self.repeat_rule(&base, x),
            Rule::Rotate(x) => {
                self.angle(p(&base, "angle"), "angle", x.angle);
                self.pivot(&base, &x.pivot);
            }
            Rule::Skew(x) => self.skew_rule(&base, x),
            Rule::Screen(x) => {
                let at = p(&base, "region");
                if x.region.shape.is_piece() {
                    self.err(
                        p(&at, "shape"),
                        format!(
                            "a screen's region cannot be a {} piece",
                            x.region.shape.name()
                        ),
                        "shape = \"rect\", \"circle\" or \"polygon\"; garment pieces (dxf, svg) are fabrics, in [tiling.fabric]",
                    );
                } else {
                    self.region(&at, &x.region);
                }
            }
            Rule::Bezier(x) => self.bezier_rule(&base, x),
        }
    }

    fn scale_rule(&mut self, base: &[Key], x: &rule::Scale) {
        if x.factor.is_none() && x.sx.is_none() && x.sy.is_none() {
            self.err(
                base.to_vec(),
                "a scale rule needs `factor`, or `sx` and/or `sy`",
                "factor = 0.8, or sx = 1.2, sy = 0.9",
            );
        }
        if x.factor.is_some() && (x.sx.is_some() || x.sy.is_some()) {
            self.err(
                p(base, "factor"),
                "`factor` conflicts with `sx`/`sy`",
                "give either a uniform factor or sx/sy",
            );
        }
        for (k, v) in [("factor", x.factor), ("sx", x.sx), ("sy", x.sy)] {
            if let Some(v) = v
                && self.finite(p(base, k), v)
                && (v.abs() < MIN_FACTOR || v.abs() > MAX_FACTOR)
            {
                self.err(
                    p(base, k),
                    format!("{k} = {v} would collapse or explode the shapes"),
                    format!("{MIN_FACTOR:e} < |{k}| ≤ {MAX_FACTOR} (negative values mirror)"),
                );
            }
        }
        self.pivot(base, &x.pivot);
    }

    fn mirror_rule(&mut self, base: &[Key], x: &rule::Mirror) {
        match (&x.axis, &x.line) {
            (None, None) => self.err(
                base.to_vec(),
                "a mirror rule needs `axis` or `line`",
                "axis = \"x\" (over the X axis), \"y\" or \"both\"; or line = [[x0, y0], [x1, y1]]",
            ),
            (Some(_), Some(_)) => self.err(
                p(base, "line"),
                "`axis` conflicts with `line`",
                "give one of them",
            ),
            (None, Some([a, b])) => {
                self.point(p(base, "line"), a);
                self.point(p(base, "line"), b);
                if (a[0] - b[0]).hypot(a[1] - b[1]) < crate::geom::tol::NO_LENGTH_MM {
                    self.err(
                        p(base, "line"),
                        "the two points of `line` are the same",
                        "a line needs two different points",
                    );
                }
            }
            _ => {}
        }
        self.pivot(base, &x.pivot);
    }

    fn repeat_rule(&mut self, base: &[Key], x: &rule::Repeat) {
        if x.count == 0 || x.count > MAX_REPEAT {
            self.err(
                p(base, "count"),
                format!("count = {} is out of range", x.count),
                format!("count = 1 to {MAX_REPEAT} (units in the result, the original included)"),
            );
        }
        if let Some(o) = &x.offset {
            self.point(p(base, "offset"), o);
        }
        if let Some(a) = x.rotate {
            self.angle(p(base, "rotate"), "rotate", a);
        }
        if let Some(s) = x.scale {
            self.positive(p(base, "scale"), "scale", s, MAX_REPEAT_SCALE);
        }
        self.pivot(base, &x.pivot);
    }

    fn skew_rule(&mut self, base: &[Key], x: &rule::Skew) {
        for (k, v) in [("hx", x.hx), ("hy", x.hy)] {
            if self.finite(p(base, k), v) && v.abs() > MAX_SKEW {
                self.err(
                    p(base, k),
                    format!("{k} = {v} is out of range"),
                    format!("-{MAX_SKEW} ≤ {k} ≤ {MAX_SKEW}"),
                );
            }
        }
        if (1.0 - x.hx * x.hy).abs() < crate::geom::tol::SINGULAR {
            self.err(
                p(base, "hy"),
                "hx · hy = 1 flattens every shape onto a line",
                "choose hx and hy with hx · hy ≠ 1",
            );
        }
        self.pivot(base, &x.pivot);
    }

    fn bezier_rule(&mut self, base: &[Key], x: &rule::Bezier) {
        match x.mode {
            BezierMode::Curve => {
                for (k, v) in [("p0", x.p0), ("p1", x.p1), ("p2", x.p2), ("p3", x.p3)] {
                    match v {
                        None => self.err(
                            p(base, k),
                            format!("a bezier curve needs `{k}`"),
                            "p0, p1, p2, p3 = [x, y] in mm",
                        ),
                        Some(pt) => self.point(p(base, k), &pt),
                    }
                }
                if x.edges.is_some() {
                    self.err(
                        p(base, "edges"),
                        "`edges` applies to mode = \"bend\"",
                        "remove `edges`",
                    );
                }
                if let Some(l) = &x.label {
                    self.label(p(base, "label"), l);
                }
                if let Some(w) = x.stroke_width {
                    self.positive(p(base, "stroke_width"), "stroke_width", w, MAX_FACTOR);
                }
            }
            BezierMode::Bend => {
                for (k, v) in [("p1", x.p1), ("p2", x.p2)] {
                    match v {
                        None => self.err(p(base, k), format!("bending needs `{k}`"), "p1, p2 = [u, v]: u along the edge, v to its left, as fractions of the edge length"),
                        Some(pt) => self.point(p(base, k), &pt),
                    }
                }
                for (k, present) in [
                    ("p0", x.p0.is_some()),
                    ("p3", x.p3.is_some()),
                    ("stroke_width", x.stroke_width.is_some()),
                ] {
                    if present {
                        self.err(
                            p(base, k),
                            format!("`{k}` does not apply to mode = \"bend\""),
                            "the edge ends are P0 and P3; remove it",
                        );
                    }
                }
                if x.label.is_some() {
                    self.err(
                        p(base, "label"),
                        "`label` does not apply to mode = \"bend\"",
                        "bending keeps the shapes' labels",
                    );
                }
            }
        }
    }

    fn pivot(&mut self, base: &[Key], pv: &rule::Pivot) {
        if let rule::Pivot::Point(pt) = pv {
            self.point(p(base, "pivot"), pt);
        }
    }
}
