//! Checks on a parsed pattern that the TOML schema cannot express: value
//! ranges, keys that do not fit the chosen shape, undeclared labels, limits.

use super::Pattern;
use crate::error::{Key, Problem};

mod primitive;
mod region;
mod rule;
mod sections;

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
pub(super) enum Use {
    Primary,
    Replacement,
    Added,
}

pub(super) struct Checker<'a> {
    labels: &'a [String],
    out: Vec<Problem>,
}

pub(super) fn p(base: &[Key], k: &str) -> Vec<Key> {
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
        if n >= 3 && crate::geom::outline::signed_area(&pts).abs() >= crate::geom::tol::NO_AREA_MM2
        {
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
    c.paint(pat);
    c.tiling(&pat.tiling);
    if pat.primitive.shape == crate::pattern::ShapeKind::Tile
        && pat.tiling.kind != crate::pattern::sections::TilingKind::Isohedral
    {
        c.err(
            vec![Key::Field("primitive".into()), Key::Field("shape".into())],
            "the `tile` primitive is an isohedral tiling's tile, and this tiling is not one",
            "set [tiling] kind = \"isohedral\" and a `type`, or choose another shape",
        );
    }
    c.relief(pat);
    c.print(pat);
    c.quality(pat);
    c.out
}
