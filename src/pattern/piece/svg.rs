//! A garment piece from SVG: a drawing program's closed paths.

use std::path::Path;

use glam::DVec2;
use usvg::tiny_skia_path::PathSegment;

use super::{Bad, Found, JOIN_MM, MAX_LOOPS};
use crate::geom::outline::{cubic_points, quadratic_as_cubic};

/// mm per CSS pixel.
const PX_MM: f64 = 25.4 / 96.0;

/// The drawing of `path` (`name` in messages), parsed once.
pub(super) fn open(path: &Path, name: &str) -> Result<usvg::Tree, Bad> {
    let data = std::fs::read(path).map_err(|e| Bad {
        key: "file",
        message: format!("cannot read the SVG file {name}: {e}"),
        help:
            "an SVG drawing holding the piece's outline, its path relative to the pattern's folder"
                .into(),
    })?;
    usvg::Tree::from_data(
        &data,
        &usvg::Options::default(),
        &usvg::Resolvers::default(),
    )
    .map_err(|e| Bad {
        key: "file",
        message: format!("cannot read the SVG file {name}: {e}"),
        help: "an SVG drawing (as Inkscape or Illustrator save it) holding the piece's outline"
            .into(),
    })
}

/// The loops of the drawing `tree` (`name` in messages), or of its
/// element `id`.
pub(super) fn read(
    tree: &usvg::Tree,
    name: &str,
    id: Option<&str>,
    scale: Option<f64>,
    tol: f64,
) -> Result<Found, Bad> {
    let k = scale.unwrap_or(PX_MM);
    let height = tree.size().height() as f64;
    let to_mm = |q: DVec2| DVec2::new(q.x * k, (height - q.y) * k);
    let mut w = Walk {
        to_mm: &to_mm,
        tol_px: tol / k,
        loops: Vec::new(),
        open: Vec::new(),
    };
    let mut ids = Vec::new();
    ids_of(tree.root(), &mut ids);
    match id {
        Some(id) => match tree.node_by_id(id) {
            Some(n) => w.node(n),
            None => {
                return Err(Bad {
                    key: "id",
                    message: format!("{name} has no element with id {id:?}"),
                    help: if ids.is_empty() {
                        "the drawing's elements have no ids: give one to the piece's path or group"
                            .into()
                    } else {
                        format!("an id of a path or group{}", super::names(&ids))
                    },
                });
            }
        },
        None => {
            for n in tree.root().children() {
                w.node(n);
            }
        }
    }
    Ok(Found::chained(w.loops, w.open, ids))
}

fn ids_of(g: &usvg::Group, out: &mut Vec<String>) {
    for n in g.children() {
        if !n.id().is_empty() {
            out.push(n.id().to_string());
        }
        if let usvg::Node::Group(c) = n {
            ids_of(c, out);
        }
    }
}

struct Walk<'a> {
    /// Canvas pixels to mm.
    to_mm: &'a dyn Fn(DVec2) -> DVec2,
    tol_px: f64,
    loops: Vec<Vec<DVec2>>,
    open: Vec<Vec<DVec2>>,
}

impl Walk<'_> {
    fn node(&mut self, n: &usvg::Node) {
        match n {
            usvg::Node::Group(g) => {
                for c in g.children() {
                    self.node(c);
                }
            }
            usvg::Node::Path(p)
                if p.is_visible() && self.loops.len() + self.open.len() < MAX_LOOPS =>
            {
                self.path(p)
            }
            _ => {}
        }
    }

    /// Each subpath of a path: flattened in the path's own units
    /// (the tolerance scaled to them), then placed on the canvas and
    /// taken to mm.
    fn path(&mut self, p: &usvg::Path) {
        let ts = p.abs_transform();
        let s = ((ts.sx * ts.sy - ts.kx * ts.ky).abs() as f64)
            .sqrt()
            .max(crate::geom::tol::SAME);
        let tol = self.tol_px / s;
        let place = |q: DVec2| {
            let mut t = usvg::tiny_skia_path::Point::from_xy(q.x as f32, q.y as f32);
            ts.map_point(&mut t);
            (self.to_mm)(DVec2::new(t.x as f64, t.y as f64))
        };
        let mut subpaths: Vec<(Vec<DVec2>, bool)> = Vec::new();
        let mut cur: Vec<DVec2> = Vec::new();
        for seg in p.data().segments() {
            match seg {
                PathSegment::MoveTo(q) => {
                    if cur.len() >= 2 {
                        subpaths.push((std::mem::take(&mut cur), false));
                    }
                    cur = vec![v(q)];
                }
                PathSegment::LineTo(q) => cur.push(v(q)),
                PathSegment::QuadTo(a, b) => {
                    let from = cur.last().copied().unwrap_or(v(a));
                    let [_, a, b, c] = quadratic_as_cubic(from, v(a), v(b));
                    cur.extend(cubic_points(from, a, b, c, tol));
                }
                PathSegment::CubicTo(a, b, c) => {
                    let from = cur.last().copied().unwrap_or(v(a));
                    cur.extend(cubic_points(from, v(a), v(b), v(c), tol));
                }
                PathSegment::Close => {
                    let start = cur.first().copied();
                    if cur.len() >= 2 {
                        subpaths.push((std::mem::take(&mut cur), true));
                    }
                    // a path goes on from the closed subpath's start
                    cur = start.into_iter().collect();
                }
            }
        }
        if cur.len() >= 2 {
            subpaths.push((cur, false));
        }
        for (pts, closed) in subpaths {
            let mm: Vec<DVec2> = pts.into_iter().map(place).collect();
            let meet = mm[0].distance(mm[mm.len() - 1]) < JOIN_MM;
            if closed || (mm.len() > 2 && meet) {
                self.loops.push(mm);
            } else {
                self.open.push(mm);
            }
        }
    }
}

fn v(q: usvg::tiny_skia_path::Point) -> DVec2 {
    DVec2::new(q.x as f64, q.y as f64)
}
