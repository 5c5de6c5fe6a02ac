//! Islands that are moved copies of one another walk alike: a garment
//! panel's thousand copies of a tile each hold the same islands, entered
//! from the same place in them (from the copy before, which ended where
//! it did in its own). The walk of an island (`order`'s) is kept
//! with where it was entered, and an island that is a copy of it, moved,
//! entered from the same place in it (and with the last seam in the same
//! place, where seams are aligned), takes its paths in the same order,
//! each turned the same way, without a walk of its own.
//!
//! An island is a copy when each of its paths is the kept island's moved
//! by one step (their first paths' first points apart), point for point
//! and width for width, within [`SAME_MM`]: the layers share each tile's
//! shell, so that copies are their first's to within f64's rounding.

use glam::DVec2;

use super::super::Seam;
use super::super::toolpath::Path;
use super::seam;
use crate::geom::hash::FastMap;
use crate::geom::tol::SAME_MM;

/// Where the walk of an island took one of its paths: its index among
/// the island's paths (`k`), and how it was turned (`how`): a loop's
/// first point, its seam, or for a line 1 where it was run from its end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Went {
    pub k: u32,
    pub how: u32,
}

/// The walks of a layer's islands so far, kept for their copies.
#[derive(Default)]
pub(super) struct Walks {
    /// The first island walked of each shape, by its [`Sig`].
    shapes: FastMap<Sig, Vec<usize>>,
    /// The islands walked (for each shape, by where each was entered).
    walked: Vec<Walked>,
    /// Each walk kept, by its [`Entry`].
    by_entry: FastMap<Entry, usize>,
}

/// A shape (its first island's place in [`Walks::walked`]), where its
/// island was entered and where the last seam was (where seams are
/// aligned), from the island's first point, in nm.
type Entry = (usize, [i64; 2], Option<[i64; 2]>);

/// The islands of a shape differ in none of these.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct Sig {
    paths: usize,
    points: usize,
    /// The last path's last point from the first's first, in µm.
    span: [i64; 2],
}

/// An island as it was walked.
struct Walked {
    /// Its first path's first point before the walk.
    anchor: DVec2,
    /// Its paths' place in the layer's order.
    from: usize,
    went: Vec<Went>,
}

/// `v` in units of `unit` mm, rounded.
fn grid(v: DVec2, unit: f64) -> [i64; 2] {
    [(v.x / unit).round() as i64, (v.y / unit).round() as i64]
}

/// A nanometre, mm: entries this close are one.
const ENTRY: f64 = 1e-6;
/// A micrometre, mm: the grain of a shape's [`Sig`].
const SPAN: f64 = 1e-3;
/// Shapes of one [`Sig`] an island is compared with, at most: more of
/// them are not copies of one another, and are walked each.
const SHAPES_PER_SIG: usize = 4;

impl Walks {
    /// The island of `paths` appended to `out` in its print order from
    /// `cur`, each loop started at its seam and `last_seam` moved on, by
    /// the walk of an island it is a copy of, entered from the same
    /// place, where one was kept; else by `fresh`, which walks it (from
    /// `cur`) and says how each path went.
    pub(super) fn walk(
        &mut self,
        paths: Vec<Path>,
        cur: DVec2,
        seam: Seam,
        last_seam: &mut Option<DVec2>,
        out: &mut Vec<Path>,
        fresh: impl FnOnce(Vec<Path>, &mut Option<DVec2>, &mut Vec<Path>, &mut Vec<Went>),
    ) {
        let Some(anchor) = paths.first().and_then(|p| p.pts.first()).copied() else {
            fresh(paths, last_seam, out, &mut Vec::new());
            return;
        };
        let sig = Sig {
            paths: paths.len(),
            points: paths.iter().map(|p| p.pts.len()).sum(),
            span: grid(
                paths
                    .last()
                    .and_then(|p| p.pts.last())
                    .map_or(DVec2::ZERO, |q| *q - anchor),
                SPAN,
            ),
        };
        let shapes = self.shapes.entry(sig).or_default();
        let shape = shapes
            .iter()
            .copied()
            .find(|&w| copy_of(&paths, anchor, &self.walked[w], out));
        let seen = match seam {
            Seam::Aligned => last_seam.map(|q| grid(q - anchor, ENTRY)),
            Seam::Nearest | Seam::Rear => None,
        };
        let key = shape.map(|w| (w, grid(cur - anchor, ENTRY), seen));
        if let Some(&w) = key.and_then(|k| self.by_entry.get(&k)) {
            replay(paths, &self.walked[w].went, last_seam, out);
            return;
        }
        let (from, n) = (out.len(), paths.len());
        let mut went = Vec::with_capacity(n);
        fresh(paths, last_seam, out, &mut went);
        if went.len() != n {
            // (a walk that left a path out is not one to repeat)
            return;
        }
        let w = self.walked.len();
        self.walked.push(Walked { anchor, from, went });
        let key = match key {
            Some(k) => k,
            None if shapes.len() < SHAPES_PER_SIG => {
                shapes.push(w);
                (w, grid(cur - anchor, ENTRY), seen)
            }
            None => return,
        };
        self.by_entry.insert(key, w);
    }

    /// How many islands were walked, not replayed.
    #[cfg(test)]
    pub(super) fn walked(&self) -> usize {
        self.walked.len()
    }
}

/// Whether the island of `paths` (its first point `anchor`) is a copy
/// of the island walked as `w`, whose paths lie in `out`.
fn copy_of(paths: &[Path], anchor: DVec2, w: &Walked, out: &[Path]) -> bool {
    let same = |a: DVec2, b: DVec2| (a - b).abs().max_element() <= SAME_MM;
    w.went.len() == paths.len()
        && w.went.iter().zip(&out[w.from..]).all(|(g, q)| {
            let Some(p) = paths.get(g.k as usize) else {
                return false;
            };
            let n = p.pts.len();
            let laid = if p.closed { n + 1 } else { n };
            if p.role != q.role
                || p.closed != q.closed
                || n == 0
                || p.widths.len() != n
                || q.pts.len() != laid
                || q.widths.len() != laid
            {
                return false;
            }
            // where point m of the path as laid was in the path
            let at = |m: usize| match (p.closed, g.how) {
                (true, j) => (j as usize + m) % n,
                (false, 1) => n - 1 - m,
                (false, _) => m,
            };
            (0..laid).all(|m| {
                let i = at(m);
                same(q.pts[m] - w.anchor, p.pts[i] - anchor)
                    && (q.widths[m] - p.widths[i]).abs() <= SAME_MM
            })
        })
}

/// The paths of an island in the order `went` gives, each turned as it
/// says, appended to `out`; the last wall loop's start is the last seam.
fn replay(paths: Vec<Path>, went: &[Went], last_seam: &mut Option<DVec2>, out: &mut Vec<Path>) {
    let mut paths: Vec<Option<Path>> = paths.into_iter().map(Some).collect();
    for g in went {
        let Some(mut p) = paths.get_mut(g.k as usize).and_then(Option::take) else {
            continue;
        };
        if p.closed {
            seam::start_from(&mut p, g.how as usize);
            if p.role.is_wall() {
                *last_seam = Some(p.pts[0]);
            }
        } else if g.how == 1 {
            p.pts.reverse();
            p.widths.reverse();
        }
        out.push(p);
    }
}
