//! The pieces a fabric read, in the fabric's coordinates: each piece's
//! tiled region, its cut line and its marks, and the pieces laid side by
//! side.

use glam::DVec2;

use super::Outline;

/// One piece of a fabric, in the fabric's coordinates (mm): what is
/// tiled, where it is cut, and the marks drawn on it, which are not
/// printed.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// The name the pattern chose it by (`piece`, or one of `pieces`);
    /// None for a file's, a layer's or an element's one outline.
    pub name: Option<String>,
    /// Where the tiles go: the cut line, inset by the seam allowance,
    /// or the sew line.
    pub region: Outline,
    /// Where the fabric is cut.
    pub cut: Outline,
    /// Its grain line (a DXF piece's, on [`super::AAMA_GRAIN`]), end to end.
    pub grain: Option<[DVec2; 2]>,
    /// Its notches (a DXF piece's lines on [`super::AAMA_NOTCH`]).
    pub notches: Vec<Vec<DVec2>>,
}

impl Part {
    /// Every point of it, its marks' with its outlines', through `f`.
    fn mapped(mut self, f: impl Fn(DVec2) -> DVec2) -> Part {
        self.region.map(&f);
        self.cut.map(&f);
        for q in self
            .grain
            .iter_mut()
            .flatten()
            .chain(self.notches.iter_mut().flatten())
        {
            *q = f(*q);
        }
        self
    }

    /// Moved by `d` mm (not at all when `d` is not finite), its marks
    /// with it.
    pub fn moved_by(self, d: DVec2) -> Part {
        if !d.is_finite() {
            return self;
        }
        self.mapped(|q| q + d)
    }

    /// Turned by `deg` degrees about the origin, its marks with it.
    pub fn turned(self, deg: f64) -> Part {
        let r = DVec2::from_angle(deg.to_radians());
        self.mapped(|q| r.rotate(q))
    }

    /// Its grain line's angle from x, degrees in (-90, 90].
    pub fn grain_angle(&self) -> Option<f64> {
        let [a, b] = self.grain?;
        let d = b - a;
        if d.length().is_nan() || d.length() <= 0.0 {
            return None;
        }
        let mut deg = d.y.atan2(d.x).to_degrees();
        while deg > 90.0 {
            deg -= 180.0;
        }
        while deg <= -90.0 {
            deg += 180.0;
        }
        Some(deg)
    }
}

/// A piece's name as a host takes an object's: its letters and digits
/// lower-cased, every other run of characters one `_` (Klipper's
/// `EXCLUDE_OBJECT` names stop at a space and are upper-cased);
/// `SKIRT-FRONT` is `skirt_front`.
pub fn clean_name(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.is_empty() && !out.ends_with('_') {
            out.push('_');
        }
    }
    while out.ends_with('_') {
        out.pop();
    }
    out
}

/// The pieces a fabric region read, side by side.
#[derive(Clone, Debug, PartialEq)]
pub struct Sheet {
    pub parts: Vec<Part>,
}

impl Sheet {
    /// `parts` laid out along x, `spacing` mm apart, their cut lines'
    /// bounds on the x axis; one part stays where it is.
    pub fn laid_out(parts: Vec<Part>, spacing: f64) -> Sheet {
        if parts.len() < 2 {
            return Sheet { parts };
        }
        let mut x = 0.0;
        let parts = parts
            .into_iter()
            .map(|p| {
                let lo = p.cut.lower_left();
                let w = p.cut.size().x;
                let p = p.moved_by(DVec2::new(x, 0.0) - lo);
                x += w + spacing;
                p
            })
            .collect();
        Sheet { parts }
    }

    /// A sheet of the one part `k`.
    pub fn only(&self, k: usize) -> Option<Sheet> {
        Some(Sheet {
            parts: vec![self.parts.get(k)?.clone()],
        })
    }
}
