//! Checks on a parsed pattern that the TOML schema cannot express: value
//! ranges, keys that do not fit the chosen shape, undeclared labels, limits.

use super::Pattern;
use super::primitive::{Primitive, ShapeKind};
use super::rule::{BezierMode, Region, RegionShape, Rule};
use super::sections::{MapperKind, VaryParam};
use crate::error::{Key, Problem};

pub use super::spec::{
    MAX_COUNT_AXIS, MAX_DEGREES, MAX_MM, MAX_REPEAT, MAX_SIDES, MAX_STAR_POINTS,
};

/// The first pair of edges of a closed outline that cross (edge `i` runs
/// from vertex `i` to the next), not counting edges that share a vertex.
fn first_crossing(v: &[[f64; 2]]) -> Option<(usize, usize)> {
    let n = v.len();
    let o = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (a, b, c, d) = (v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]);
            let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
            if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                return Some((i, j));
            }
        }
    }
    None
}

/// A number as people read it in a message: rounded to a millionth, and
/// in exponent form when very large or very small (`1e308`, not 309
/// digits).
pub fn num(v: f64) -> String {
    if v != 0.0 && v.is_finite() && (v.abs() >= 1e7 || v.abs() < 1e-4) {
        format!("{v:e}")
    } else {
        format!("{}", (v * 1e6).round() / 1e6)
    }
}

/// What a primitive is used for; replacements are sized relative to the
/// shape they replace.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Use {
    Primary,
    Replacement,
    Added,
}

struct Checker<'a> {
    labels: &'a [String],
    out: Vec<Problem>,
}

fn p(base: &[Key], k: &str) -> Vec<Key> {
    let mut v = base.to_vec();
    v.push(Key::Field(k.to_string()));
    v
}

impl Checker<'_> {
    fn err(&mut self, path: Vec<Key>, msg: impl Into<String>, help: impl Into<String>) {
        self.out.push(Problem::new(path, msg).help(help));
    }

    /// A number at all (not NaN or infinite); its range is the caller's.
    fn finite(&mut self, path: Vec<Key>, v: f64) -> bool {
        if !v.is_finite() {
            self.err(
                path,
                format!("{v} is not a finite number"),
                "give a number, such as 1.0 (nan and inf are not allowed)",
            );
            return false;
        }
        true
    }

    /// An angle in degrees.
    fn angle(&mut self, path: Vec<Key>, what: &str, v: f64) {
        if self.finite(path.clone(), v) && v.abs() > MAX_DEGREES {
            self.err(
                path,
                format!("{what} = {}° is out of range", num(v)),
                format!("{what} = -{0} to {0} degrees", num(MAX_DEGREES)),
            );
        }
    }

    /// The vertices of a polygon (`what`): each a coordinate in range, and
    /// together an outline that encloses some area without crossing
    /// itself there.
    fn outline(&mut self, path: Vec<Key>, v: &[[f64; 2]], what: &str) {
        for (i, pt) in v.iter().enumerate() {
            let mut q = path.clone();
            q.push(Key::Index(i));
            self.point(q, pt);
        }
        let n = v.len();
        let pts: Vec<glam::DVec2> = v.iter().map(|p| glam::DVec2::from(*p)).collect();
        if n >= 3 && crate::geom::outline::signed_area(&pts).abs() >= 1e-6 {
            return;
        }
        let (msg, help) = match first_crossing(v) {
            Some((i, j)) => (
                format!(
                    "{what}'s outline is self-intersecting: edge {} (vertices {} to {}) crosses edge {} (vertices {} to {})",
                    i + 1,
                    i + 1,
                    (i + 1) % n + 1,
                    j + 1,
                    j + 1,
                    (j + 1) % n + 1
                ),
                "list the vertices in order around the outline, so no two edges cross",
            ),
            None if n >= 3 => (
                format!("{what}'s {n} vertices lie on one line and enclose no area"),
                "at least 3 points that are not in a line",
            ),
            None => (
                format!("{what} needs at least 3 vertices, not {n}"),
                "vertices = [[x, y], ...] with at least 3 points",
            ),
        };
        self.err(path, msg, help);
    }

    fn positive(&mut self, path: Vec<Key>, what: &str, v: f64, max: f64) {
        if self.finite(path.clone(), v) && (v <= 0.0 || v > max) {
            self.err(
                path,
                format!(
                    "{what} must be greater than 0 and at most {}, got {}",
                    num(max),
                    num(v)
                ),
                format!("0 < {what} ≤ {}", num(max)),
            );
        }
    }

    fn point(&mut self, path: Vec<Key>, pt: &[f64; 2]) {
        for (i, v) in pt.iter().enumerate() {
            let mut q = path.clone();
            q.push(Key::Index(i));
            if self.finite(q.clone(), *v) && v.abs() > MAX_MM {
                self.err(
                    q,
                    format!("coordinate {v} mm is outside ±{MAX_MM} mm"),
                    format!("|coordinate| ≤ {MAX_MM}"),
                );
            }
        }
    }

    fn label(&mut self, path: Vec<Key>, l: &str) {
        if !self.labels.iter().any(|x| x == l) {
            let declared = if self.labels.is_empty() {
                "none are declared".to_string()
            } else {
                format!("declared labels: {}", self.labels.join(", "))
            };
            self.err(
                path,
                format!("unknown label `{l}`"),
                format!("{declared}; add it to `labels = [...]` at the top of the file"),
            );
        }
    }

    fn not_for(&mut self, base: &[Key], key: &str, present: bool, shape: &str, applies: &str) {
        if present {
            self.err(
                p(base, key),
                format!("`{key}` does not apply to a {shape}"),
                format!("`{key}` applies to {applies}; remove it"),
            );
        }
    }

    fn primitive(&mut self, base: &[Key], s: &Primitive, use_: Use) {
        let kind = s.shape;
        let name = kind.name();
        if kind == ShapeKind::Curve {
            self.err(p(base, "shape"), "`curve` is not a primitive", "curves are added by the bezier rule; primitives: triangle, square, pentagon, hexagon, ngon, circle, star, polygon");
            return;
        }
        self.not_for(
            base,
            "sides",
            s.sides.is_some() && kind != ShapeKind::Ngon,
            name,
            "shape = \"ngon\"",
        );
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
        let circle = kind == ShapeKind::Circle;
        let star = kind == ShapeKind::Star;
        let poly = kind == ShapeKind::Polygon;
        self.not_for(
            base,
            "segments",
            s.segments.is_some() && !circle,
            name,
            "circles",
        );
        self.not_for(
            base,
            "tolerance",
            s.tolerance.is_some() && !circle,
            name,
            "circles",
        );
        self.not_for(base, "points", s.points.is_some() && !star, name, "stars");
        self.not_for(
            base,
            "inner_ratio",
            s.inner_ratio.is_some() && !star,
            name,
            "stars",
        );
        self.not_for(
            base,
            "vertices",
            s.vertices.is_some() && !poly,
            name,
            "shape = \"polygon\"",
        );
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
                    if (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-6 {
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
        if let Some(c) = &s.center {
            self.point(p(base, "center"), c);
        }
        if let Some(r) = s.rotation {
            self.angle(p(base, "rotation"), "rotation", r);
        }
        if poly {
            match &s.vertices {
                None => self.err(
                    base.to_vec(),
                    "a polygon needs `vertices`",
                    "vertices = [[x, y], ...] with at least 3 points",
                ),
                Some(v) => self.outline(p(base, "vertices"), v, "the polygon"),
            }
        }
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
            self.positive(p(base, "stroke_width"), "stroke_width", w, 1000.0);
        }
        if let Some(l) = &s.label {
            self.label(p(base, "label"), l);
        }
    }

    fn region(&mut self, base: &[Key], r: &Region) {
        let name = match r.shape {
            RegionShape::Rect => "rect",
            RegionShape::Circle => "circle",
            RegionShape::Polygon => "polygon",
        };
        let rect = r.shape == RegionShape::Rect;
        let circle = r.shape == RegionShape::Circle;
        let poly = r.shape == RegionShape::Polygon;
        self.not_for(
            base,
            "origin",
            r.origin.is_some() && !rect,
            name,
            "shape = \"rect\"",
        );
        self.not_for(
            base,
            "size",
            r.size.is_some() && !rect,
            name,
            "shape = \"rect\"",
        );
        self.not_for(
            base,
            "center",
            r.center.is_some() && !circle,
            name,
            "shape = \"circle\"",
        );
        self.not_for(
            base,
            "radius",
            r.radius.is_some() && !circle,
            name,
            "shape = \"circle\"",
        );
        self.not_for(
            base,
            "vertices",
            r.vertices.is_some() && !poly,
            name,
            "shape = \"polygon\"",
        );
        if let Some(o) = &r.origin {
            self.point(p(base, "origin"), o);
        }
        if let Some(c) = &r.center {
            self.point(p(base, "center"), c);
        }
        match r.shape {
            RegionShape::Rect => match r.size {
                None => self.err(
                    base.to_vec(),
                    "a rect region needs `size`",
                    "size = [width, height] in mm; origin = [x, y] (lower-left, default [0, 0])",
                ),
                Some([w, h]) => {
                    self.positive(p(base, "size"), "width", w, MAX_MM);
                    self.positive(p(base, "size"), "height", h, MAX_MM);
                }
            },
            RegionShape::Circle => match r.radius {
                None => self.err(
                    base.to_vec(),
                    "a circle region needs `radius`",
                    "radius = <mm>; center = [x, y] (default [0, 0])",
                ),
                Some(v) => self.positive(p(base, "radius"), "radius", v, MAX_MM),
            },
            RegionShape::Polygon => match &r.vertices {
                Some(v) if v.len() >= 3 => self.outline(p(base, "vertices"), v, "the region"),
                _ => self.err(
                    p(base, "vertices"),
                    "a polygon region needs at least 3 vertices",
                    "vertices = [[x, y], ...]",
                ),
            },
        }
    }

    fn rule(&mut self, i: usize, r: &Rule) {
        let base = vec![Key::Field("rules".into()), Key::Index(i)];
        let sel = r.select();
        if let Some(t) = sel.target {
            self.label(p(&base, "target"), t);
        }
        match r {
            Rule::Replace(x) => {
                self.primitive(&p(&base, "with"), &x.with, Use::Replacement);
                if let Some(s) = x.scale {
                    self.positive(p(&base, "scale"), "scale", s, 1000.0);
                }
                if let Some(a) = x.rotation {
                    self.angle(p(&base, "rotation"), "rotation", a);
                }
            }
            Rule::Add(x) => {
                self.primitive(&p(&base, "shape"), &x.shape, Use::Added);
                if x.index.is_some() && x.at == super::rule::Anchor::Center {
                    self.err(
                        p(&base, "index"),
                        "`index` needs at = \"vertex\" or \"edge\"",
                        "remove `index`, or anchor at a vertex or an edge",
                    );
                }
            }
            Rule::Scale(x) => {
                if x.factor.is_none() && x.sx.is_none() && x.sy.is_none() {
                    self.err(
                        base.clone(),
                        "a scale rule needs `factor`, or `sx` and/or `sy`",
                        "factor = 0.8, or sx = 1.2, sy = 0.9",
                    );
                }
                if x.factor.is_some() && (x.sx.is_some() || x.sy.is_some()) {
                    self.err(
                        p(&base, "factor"),
                        "`factor` conflicts with `sx`/`sy`",
                        "give either a uniform factor or sx/sy",
                    );
                }
                for (k, v) in [("factor", x.factor), ("sx", x.sx), ("sy", x.sy)] {
                    if let Some(v) = v
                        && self.finite(p(&base, k), v)
                        && (v.abs() < 1e-6 || v.abs() > 1000.0)
                    {
                        self.err(
                            p(&base, k),
                            format!("{k} = {v} would collapse or explode the shapes"),
                            format!("1e-6 < |{k}| ≤ 1000 (negative values mirror)"),
                        );
                    }
                }
                self.pivot(&base, &x.pivot);
            }
            Rule::Mirror(x) => {
                match (&x.axis, &x.line) {
                    (None, None) => self.err(base.clone(), "a mirror rule needs `axis` or `line`", "axis = \"x\" (over the X axis), \"y\" or \"both\"; or line = [[x0, y0], [x1, y1]]"),
                    (Some(_), Some(_)) => self.err(p(&base, "line"), "`axis` conflicts with `line`", "give one of them"),
                    (None, Some([a, b])) => {
                        self.point(p(&base, "line"), a);
                        self.point(p(&base, "line"), b);
                        if (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-6 {
                            self.err(p(&base, "line"), "the two points of `line` are the same", "a line needs two different points");
                        }
                    }
                    _ => {}
                }
                self.pivot(&base, &x.pivot);
            }
            Rule::Repeat(x) => {
                if x.count == 0 || x.count > MAX_REPEAT {
                    self.err(
                        p(&base, "count"),
                        format!("count = {} is out of range", x.count),
                        format!(
                            "count = 1 to {MAX_REPEAT} (units in the result, the original included)"
                        ),
                    );
                }
                if let Some(o) = &x.offset {
                    self.point(p(&base, "offset"), o);
                }
                if let Some(a) = x.rotate {
                    self.angle(p(&base, "rotate"), "rotate", a);
                }
                if let Some(s) = x.scale {
                    self.positive(p(&base, "scale"), "scale", s, 10.0);
                }
                self.pivot(&base, &x.pivot);
            }
            Rule::Rotate(x) => {
                self.angle(p(&base, "angle"), "angle", x.angle);
                self.pivot(&base, &x.pivot);
            }
            Rule::Skew(x) => {
                for (k, v) in [("hx", x.hx), ("hy", x.hy)] {
                    if self.finite(p(&base, k), v) && v.abs() > 10.0 {
                        self.err(
                            p(&base, k),
                            format!("{k} = {v} is out of range"),
                            format!("-10 ≤ {k} ≤ 10"),
                        );
                    }
                }
                if (1.0 - x.hx * x.hy).abs() < 1e-6 {
                    self.err(
                        p(&base, "hy"),
                        "hx · hy = 1 flattens every shape onto a line",
                        "choose hx and hy with hx · hy ≠ 1",
                    );
                }
                self.pivot(&base, &x.pivot);
            }
            Rule::Screen(x) => self.region(&p(&base, "region"), &x.region),
            Rule::Bezier(x) => match x.mode {
                BezierMode::Curve => {
                    for (k, v) in [("p0", x.p0), ("p1", x.p1), ("p2", x.p2), ("p3", x.p3)] {
                        match v {
                            None => self.err(
                                p(&base, k),
                                format!("a bezier curve needs `{k}`"),
                                "p0, p1, p2, p3 = [x, y] in mm",
                            ),
                            Some(pt) => self.point(p(&base, k), &pt),
                        }
                    }
                    if x.edges.is_some() {
                        self.err(
                            p(&base, "edges"),
                            "`edges` applies to mode = \"bend\"",
                            "remove `edges`",
                        );
                    }
                    if let Some(l) = &x.label {
                        self.label(p(&base, "label"), l);
                    }
                    if let Some(w) = x.stroke_width {
                        self.positive(p(&base, "stroke_width"), "stroke_width", w, 1000.0);
                    }
                }
                BezierMode::Bend => {
                    for (k, v) in [("p1", x.p1), ("p2", x.p2)] {
                        match v {
                            None => self.err(p(&base, k), format!("bending needs `{k}`"), "p1, p2 = [u, v]: u along the edge, v to its left, as fractions of the edge length"),
                            Some(pt) => self.point(p(&base, k), &pt),
                        }
                    }
                    for (k, present) in [
                        ("p0", x.p0.is_some()),
                        ("p3", x.p3.is_some()),
                        ("stroke_width", x.stroke_width.is_some()),
                    ] {
                        if present {
                            self.err(
                                p(&base, k),
                                format!("`{k}` does not apply to mode = \"bend\""),
                                "the edge ends are P0 and P3; remove it",
                            );
                        }
                    }
                    if x.label.is_some() {
                        self.err(
                            p(&base, "label"),
                            "`label` does not apply to mode = \"bend\"",
                            "bending keeps the shapes' labels",
                        );
                    }
                }
            },
        }
    }

    fn pivot(&mut self, base: &[Key], pv: &super::rule::Pivot) {
        if let super::rule::Pivot::Point(pt) = pv {
            self.point(p(base, "pivot"), pt);
        }
    }
}

/// Every problem in a parsed pattern; empty when it is valid.
pub fn validate(pat: &Pattern) -> Vec<Problem> {
    let mut c = Checker {
        labels: &pat.labels,
        out: Vec::new(),
    };
    for (i, l) in pat.labels.iter().enumerate() {
        if l.is_empty() || pat.labels[..i].contains(l) {
            c.err(
                vec![Key::Field("labels".into()), Key::Index(i)],
                format!("label `{l}` is empty or declared twice"),
                "labels must be distinct, non-empty names",
            );
        }
    }
    c.primitive(
        &[Key::Field("primitive".into())],
        &pat.primitive,
        Use::Primary,
    );
    for (i, r) in pat.rules.iter().enumerate() {
        c.rule(i, r);
    }
    let t = &pat.tiling;
    let tb = [Key::Field("tiling".into())];
    if c.finite(p(&tb, "gap"), t.gap) && !(0.0..=100.0).contains(&t.gap) {
        c.err(
            p(&tb, "gap"),
            format!("gap = {} mm is out of range", t.gap),
            "0 ≤ gap ≤ 100 mm (the paper uses 1 to 5)",
        );
    }
    if let Some([nx, ny]) = t.count {
        for (v, i) in [(nx, 0usize), (ny, 1)] {
            if v == 0 || v > MAX_COUNT_AXIS {
                let mut q = p(&tb, "count");
                q.push(Key::Index(i));
                c.err(
                    q,
                    format!("tile count {v} is out of range"),
                    format!("count = [columns, rows], each 1 to {MAX_COUNT_AXIS}"),
                );
            }
        }
    }
    if c.finite(p(&tb, "row_offset"), t.row_offset) && !(0.0..=1.0).contains(&t.row_offset) {
        c.err(
            p(&tb, "row_offset"),
            format!("row_offset = {} is out of range", t.row_offset),
            "0 ≤ row_offset ≤ 1 (a fraction of Δx)",
        );
    }
    c.finite(p(&tb, "alternate_angle"), t.alternate_angle);
    c.region(&p(&tb, "fabric"), &t.fabric);
    for (i, v) in t.vary.iter().enumerate() {
        let mut vb = p(&tb, "vary");
        vb.push(Key::Index(i));
        let [lo, hi] = v.range;
        if c.finite(p(&vb, "range"), lo)
            && c.finite(p(&vb, "range"), hi)
            && v.param == VaryParam::Scale
            && (lo <= 0.0 || hi <= 0.0)
        {
            c.err(
                p(&vb, "range"),
                format!("scale range [{lo}, {hi}] must be positive"),
                "range = [min, max] with 0 < min, max",
            );
        }
        if v.param == VaryParam::Height && (lo < 0.0 || hi < 0.0) {
            c.err(
                p(&vb, "range"),
                format!("height range [{lo}, {hi}] must not be negative"),
                "range = [min, max] in mm, ≥ 0",
            );
        }
        if let Some(f) = v.frequency {
            c.positive(p(&vb, "frequency"), "frequency", f, 10.0);
        }
        if let Some(o) = v.octaves
            && !(1..=8).contains(&o)
        {
            c.err(
                p(&vb, "octaves"),
                format!("octaves = {o} is out of range"),
                "octaves = 1 to 8",
            );
        }
        match (&v.mapper, &v.points) {
            (MapperKind::Custom, None) => c.err(
                p(&vb, "points"),
                "a custom mapper needs `points`",
                "points = [[0, 0], [0.5, 1], [1, 0]] with x from 0 to 1",
            ),
            (MapperKind::Custom, Some(pts)) => {
                let sorted = pts.windows(2).all(|w| w[0][0] <= w[1][0]);
                let in_range = pts
                    .iter()
                    .all(|q| (0.0..=1.0).contains(&q[0]) && q[1].is_finite());
                if pts.len() < 2 || !sorted || !in_range {
                    c.err(
                        p(&vb, "points"),
                        "mapper points must be at least 2, with x rising from 0 to 1",
                        "points = [[0, 0], [0.5, 1], [1, 0]]",
                    );
                }
            }
            (_, Some(_)) => c.err(
                p(&vb, "points"),
                "`points` applies to mapper = \"custom\"",
                "remove `points`, or set mapper = \"custom\"",
            ),
            _ => {}
        }
    }
    let rb = [Key::Field("relief".into())];
    c.positive(p(&rb, "height"), "height", pat.relief.height, 1000.0);
    for (k, v) in [
        ("top_scale", pat.relief.top_scale),
        ("chamfer", pat.relief.chamfer),
        ("roof", pat.relief.roof),
        ("wall", pat.relief.wall),
        ("perforation", pat.relief.perforation),
        ("base_thickness", pat.relief.base_thickness),
    ] {
        if let Some(v) = v {
            c.positive(p(&rb, k), k, v, 1000.0);
        }
    }
    let pb = [Key::Field("print".into())];
    let pr = &pat.print;
    for (k, v) in [
        ("adhesion_height", pr.adhesion_height),
        ("fabric_thickness", pr.fabric_thickness),
    ] {
        if c.finite(p(&pb, k), v) && !(0.0..=100.0).contains(&v) {
            c.err(
                p(&pb, k),
                format!("{k} = {v} is out of range"),
                format!("0 ≤ {k} ≤ 100 mm"),
            );
        }
    }
    for (i, z) in pr.pause_at.iter().enumerate() {
        let mut q = p(&pb, "pause_at");
        q.push(Key::Index(i));
        if c.finite(q.clone(), *z) && *z <= 0.0 {
            c.err(
                q,
                format!("pause height {z} mm is not above the bed"),
                "pause_at = [heights in mm, > 0]",
            );
        }
    }
    for (k, v) in [
        ("min_thickness", pr.min_thickness),
        ("min_gap", pr.min_gap),
        ("min_radius", pr.min_radius),
    ] {
        c.positive(p(&pb, k), k, v, 100.0);
    }
    if let Some(a) = pr.min_island_area {
        c.positive(p(&pb, "min_island_area"), "min_island_area", a, 1e6);
    }
    let tol = pat.quality.tolerance;
    if c.finite(
        vec![Key::Field("quality".into()), Key::Field("tolerance".into())],
        tol,
    ) && !(0.001..=1.0).contains(&tol)
    {
        c.err(
            vec![Key::Field("quality".into()), Key::Field("tolerance".into())],
            format!("tolerance = {tol} mm is out of range"),
            "0.001 ≤ tolerance ≤ 1 mm",
        );
    }
    c.out
}
