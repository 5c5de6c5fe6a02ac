//! Garment pattern pieces: the outline of a piece drawn in a fashion CAD
//! program (DXF, the DXF-AAMA / ASTM exchange of garment systems) or in
//! a drawing program (SVG), read as the fabric region the tiles fill.
//!
//! Every closed loop of the file (or of its chosen layer or element) is
//! read, its curves flattened to the quality tolerance: the largest is
//! the piece's outline, the loops inside it are its holes (darts, button
//! holes). A loop inside a hole, or a second outline beside the first,
//! is a located error: the file holds more than one piece, and `piece`
//! (a DXF block, as garment CAD exports each piece, or an SVG id),
//! `layer` (DXF) or `id` (SVG) names the one to use. `pieces` names
//! several, laid side by side ([`Sheet::laid_out`]) and printed at once.
//!
//! Units come from the file: DXF's `$INSUNITS` (unitless drawings are
//! taken as mm), SVG's `width` and `height` with the `viewBox` (CSS
//! pixels are 1/96 in). An explicit `scale` (mm per drawing unit, or per
//! CSS pixel) overrides them. SVG's y axis points down; the piece is
//! turned up the right way, the page's lower left corner at (0, 0).

use glam::DVec2;

use crate::geom::outline::{arc_steps, point_in_ring, signed_area};

/// A piece in mm: its outline counter-clockwise, its holes clockwise.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    pub outer: Vec<DVec2>,
    pub holes: Vec<Vec<DVec2>>,
}

impl Outline {
    /// Shrunk by `by` mm inside its outline and grown by it around its
    /// holes (round corners): what stays `by` from every cut edge. Where
    /// a narrow part closes up the piece falls apart; the largest part is
    /// kept. None when nothing is left.
    pub fn inset(&self, by: f64) -> Option<Outline> {
        use crate::geom::poly::{Polygon, ring_from_mm};
        let poly = Polygon {
            outer: ring_from_mm(&self.outer),
            holes: self.holes.iter().map(|h| ring_from_mm(h)).collect(),
        };
        let parts = crate::geom::clip::offset_polygons(&[poly], -by);
        let best = parts
            .into_iter()
            .max_by(|a, b| a.area_mm2().total_cmp(&b.area_mm2()))?;
        let mm = |r: &crate::geom::poly::Ring| r.iter().map(|q| q.to_mm()).collect::<Vec<DVec2>>();
        let mut outer = mm(&best.outer);
        if signed_area(&outer) < 0.0 {
            outer.reverse();
        }
        let holes = best
            .holes
            .iter()
            .map(|h| {
                let mut h = mm(h);
                if signed_area(&h) > 0.0 {
                    h.reverse();
                }
                h
            })
            .collect();
        Some(Outline { outer, holes })
    }

    /// The lower left corner of its bounds (infinite when it is empty).
    pub fn lower_left(&self) -> DVec2 {
        self.outer
            .iter()
            .fold(DVec2::splat(f64::INFINITY), |a, q| a.min(*q))
    }

    /// Every point of its outline and holes through `f`.
    pub(super) fn map(&mut self, f: &impl Fn(DVec2) -> DVec2) {
        for q in self.outer.iter_mut().chain(self.holes.iter_mut().flatten()) {
            *q = f(*q);
        }
    }

    /// Moved by `d` mm (not at all when `d` is not finite).
    pub fn moved_by(mut self, d: DVec2) -> Outline {
        if d.is_finite() {
            self.map(&|q| q + d);
        }
        self
    }

    /// Turned by `deg` degrees (counter-clockwise) about the origin.
    pub fn turned(mut self, deg: f64) -> Outline {
        let r = DVec2::from_angle(deg.to_radians());
        self.map(&|q| r.rotate(q));
        self
    }

    /// Moved so that its bounds start at the origin.
    pub fn moved_to_origin(self) -> Outline {
        let lo = self.lower_left();
        self.moved_by(-lo)
    }

    /// Width and height of its bounds, mm.
    pub fn size(&self) -> DVec2 {
        let (lo, hi) = self.outer.iter().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(a, b), q| (a.min(*q), b.max(*q)),
        );
        hi - lo
    }

    /// Its area less its holes', mm².
    pub fn area(&self) -> f64 {
        signed_area(&self.outer).abs()
            - self.holes.iter().map(|h| signed_area(h).abs()).sum::<f64>()
    }
}

/// Which reader a piece's file goes to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Dxf,
    Svg,
}

/// Why a piece could not be read: the key of the fabric it is told at
/// (`file`, `layer` or `id`), the message and what would be valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Bad {
    pub key: &'static str,
    pub message: String,
    pub help: String,
}

/// The pieces a fabric region read, kept with the pattern.
pub type Piece = super::attached::Attached<Sheet>;

impl super::attached::Brief for Sheet {
    const NAME: &'static str = "Piece";
    fn brief(&self) -> String {
        self.parts
            .iter()
            .map(|p| {
                format!(
                    "{}{} points, {} holes",
                    p.name
                        .as_deref()
                        .map_or(String::new(), |n| format!("{n}: ")),
                    p.region.outer.len(),
                    p.region.holes.len()
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// At most this many loops are kept from one file.
const MAX_LOOPS: usize = 10_000;

/// Ends closer than this, mm, meet (a loop is closed, two lines join).
const JOIN_MM: f64 = 1e-3;

/// What a file's chosen part held: its closed loops in mm, and what did
/// not close.
struct Found {
    loops: Vec<Vec<DVec2>>,
    open: usize,
    /// What `layer` or `id` may name: the file's layers, or the ids of
    /// its elements.
    names: Vec<String>,
}

impl Found {
    /// What a reader found: its `loops`, and the `open` polylines joined
    /// into loops where their ends meet ([`chain`]); at most
    /// [`MAX_LOOPS`] loops are kept.
    fn chained(mut loops: Vec<Vec<DVec2>>, open: Vec<Vec<DVec2>>, names: Vec<String>) -> Found {
        let (mut joined, open) = chain(open);
        loops.append(&mut joined);
        loops.truncate(MAX_LOOPS);
        Found { loops, open, names }
    }
}

pub use dxf::{AAMA_CUT, AAMA_GRAIN, AAMA_NOTCH};
pub use sheet::{Part, Sheet, clean_name};
pub use source::{Choice, Listed, Source, list, part};

/// The outline and holes of the loops found: the largest loop is the
/// outline, and every other must lie inside it and outside the rest.
fn classify(found: Found, what: &str, key: &'static str) -> Result<Outline, Bad> {
    let Found {
        loops,
        open,
        names: choices,
    } = found;
    let mut loops: Vec<(f64, Vec<DVec2>)> = loops
        .into_iter()
        .map(|mut l| {
            l.dedup_by(|a, b| a.distance(*b) < crate::geom::tol::SAME_MM);
            while l.len() > 1 && l[0].distance(l[l.len() - 1]) < crate::geom::tol::SAME_MM {
                l.pop();
            }
            (signed_area(&l).abs(), l)
        })
        .filter(|(a, l)| l.len() >= 3 && *a > crate::geom::tol::NO_AREA_MM2)
        .collect();
    if loops.is_empty() {
        let open = match open {
            0 => String::new(),
            1 => " (one open line or curve, whose ends do not meet)".into(),
            n => format!(" ({n} open lines or curves, whose ends do not meet)"),
        };
        return Err(Bad {
            key,
            message: format!("{what} holds no closed outline{open}"),
            help: format!(
                "draw the piece's cut line as one closed polyline, spline or path (its ends meeting within 0.001 mm), or name the layer (DXF) or element id (SVG) that holds it{}",
                names(&choices)
            ),
        });
    }
    loops.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut it = loops.into_iter();
    let (_, mut outer) = it.next().expect("one loop at least");
    if signed_area(&outer) < 0.0 {
        outer.reverse();
    }
    let mut holes: Vec<Vec<DVec2>> = Vec::new();
    for (_, mut l) in it {
        let inside = l.iter().all(|q| point_in_ring(*q, &outer));
        if !inside {
            return Err(Bad {
                key,
                message: format!(
                    "{what} holds more than one piece: a closed outline at ({:.1}, {:.1}) mm lies outside the largest",
                    l[0].x, l[0].y
                ),
                help: format!(
                    "name the one piece to tile: `layer = \"…\"` for a DXF layer, `id = \"…\"` for an SVG element or group{}",
                    names(&choices)
                ),
            });
        }
        if holes.iter().any(|h| point_in_ring(l[0], h)) {
            return Err(Bad {
                key,
                message: format!(
                    "{what} has a closed outline at ({:.1}, {:.1}) mm inside a hole",
                    l[0].x, l[0].y
                ),
                help: "a piece's holes hold no fabric: remove the inner outline or name the piece's own layer or element".into(),
            });
        }
        if signed_area(&l) > 0.0 {
            l.reverse();
        }
        holes.push(l);
    }
    Ok(Outline { outer, holes })
}

/// `; its layers or ids: a, b, c` (at most 12), or nothing.
fn names(n: &[String]) -> String {
    if n.is_empty() {
        return String::new();
    }
    let more = if n.len() > 12 {
        format!(" and {} more", n.len() - 12)
    } else {
        String::new()
    };
    let shown: Vec<&str> = n.iter().take(12).map(String::as_str).collect();
    format!("; in the file: {}{more}", shown.join(", "))
}

/// Join open polylines whose ends meet into loops: the loops, and how
/// many pieces were left open.
fn chain(mut open: Vec<Vec<DVec2>>) -> (Vec<Vec<DVec2>>, usize) {
    let mut loops = Vec::new();
    let mut left = 0;
    while let Some(mut cur) = open.pop() {
        loop {
            let start = cur[0];
            let end = cur[cur.len() - 1];
            if cur.len() > 2 && start.distance(end) < JOIN_MM {
                loops.push(cur);
                break;
            }
            let next = open.iter().position(|o| {
                o[0].distance(end) < JOIN_MM || o[o.len() - 1].distance(end) < JOIN_MM
            });
            match next {
                Some(k) => {
                    let mut o = open.swap_remove(k);
                    if o[0].distance(end) >= JOIN_MM {
                        o.reverse();
                    }
                    cur.extend(o.into_iter().skip(1));
                }
                None => {
                    left += 1;
                    break;
                }
            }
        }
    }
    (loops, left)
}

mod dxf;
mod sheet;
mod source;

mod svg;

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x: f64, y: f64, s: f64) -> Vec<DVec2> {
        vec![
            DVec2::new(x, y),
            DVec2::new(x + s, y),
            DVec2::new(x + s, y + s),
            DVec2::new(x, y + s),
        ]
    }

    /// Lines whose ends meet, in any direction, close into one loop; a
    /// line left over is open.
    #[test]
    fn lines_join_into_loops_whatever_their_direction() {
        let (a, b, c) = (
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(1.0, 3.0),
        );
        let lines = vec![
            vec![a, b],
            vec![c, b],
            vec![c, a + DVec2::splat(1e-4)],
            vec![DVec2::new(5.0, 5.0), DVec2::new(6.0, 5.0)],
        ];
        let (loops, open) = chain(lines);
        assert_eq!(open, 1);
        assert_eq!(loops.len(), 1);
        let l = &loops[0];
        assert_eq!(l.len(), 4, "{l:?}");
        assert!((signed_area(&l[..3]).abs() - 3.0).abs() < 1e-3);
    }

    /// The largest loop is the outline, counter-clockwise; the loops in
    /// it are holes, clockwise; one beside it or inside a hole is refused.
    #[test]
    fn the_largest_loop_is_the_outline_and_the_loops_in_it_holes() {
        let mut hole = square(2.0, 2.0, 1.0);
        hole.reverse();
        let found = |loops: Vec<Vec<DVec2>>| Found {
            loops,
            open: 0,
            names: vec!["CUT".into()],
        };
        let o = classify(
            found(vec![hole.clone(), square(0.0, 0.0, 10.0)]),
            "f",
            "file",
        )
        .unwrap();
        assert!(signed_area(&o.outer) > 0.0);
        assert_eq!(o.holes.len(), 1);
        assert!(signed_area(&o.holes[0]) < 0.0);
        // beside it
        let e = classify(
            found(vec![square(0.0, 0.0, 10.0), square(20.0, 0.0, 1.0)]),
            "f",
            "file",
        )
        .unwrap_err();
        assert!(e.message.contains("more than one piece"), "{}", e.message);
        assert!(e.help.contains("in the file: CUT"), "{}", e.help);
        // inside a hole
        let e = classify(
            found(vec![
                square(0.0, 0.0, 10.0),
                square(2.0, 2.0, 4.0),
                square(3.0, 3.0, 1.0),
            ]),
            "f",
            "file",
        )
        .unwrap_err();
        assert!(e.message.contains("inside a hole"), "{}", e.message);
        // nothing closed
        let e = classify(
            Found {
                loops: vec![],
                open: 2,
                names: vec![],
            },
            "f",
            "layer",
        )
        .unwrap_err();
        assert_eq!(e.key, "layer");
        assert!(
            e.message.contains("2 open lines or curves"),
            "{}",
            e.message
        );
    }
}
