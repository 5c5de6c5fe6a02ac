//! The order a layer's paths print in: object by object (a tile at a
//! time, where the printer labels objects), and within each the walls
//! and fills as tours, nearest first, with the seam rule.

use glam::DVec2;

use super::super::Seam;
use super::super::toolpath::{Path, Role};
use super::objects::label;
use super::{Object, end_of};
use crate::geom::grid::{Cells, nearest};
use crate::geom::poly::Polygon;

/// A layer's paths in print order ([`order`]), a labelled object at a
/// time when there are objects: first what belongs to none (a base
/// plate), then the objects nearest first, each ordered on its own.
/// Returns the paths and each one's object.
pub(super) fn order_by_object(
    paths: Vec<Path>,
    objects: &[Object],
    region: &[Polygon],
    start: DVec2,
    seam: Seam,
    last_seam: &mut Option<DVec2>,
) -> (Vec<Path>, Vec<Option<u32>>) {
    if objects.is_empty() {
        let o = order(paths, start, seam, last_seam);
        let n = o.len();
        return (o, vec![None; n]);
    }
    let labels = label(&paths, objects, region);
    let mut groups: Vec<Vec<Path>> = vec![Vec::new(); objects.len() + 1];
    for (p, l) in paths.into_iter().zip(labels) {
        groups[l.map_or(0, |k| k as usize + 1)].push(p);
    }
    let mut out = Vec::new();
    let mut marks = Vec::new();
    let mut cur = start;
    let mut left: Vec<usize> = (1..groups.len())
        .filter(|&g| !groups[g].is_empty())
        .collect();
    let mut next = (!groups[0].is_empty()).then_some(0);
    loop {
        let g = match next.take() {
            Some(g) => g,
            None => {
                // the nearest object's centre
                let Some((i, _)) = left.iter().enumerate().min_by(|a, b| {
                    let d = |g: usize| objects[g - 1].centre.distance_squared(cur);
                    d(*a.1).total_cmp(&d(*b.1)).then(a.1.cmp(b.1))
                }) else {
                    break;
                };
                left.swap_remove(i)
            }
        };
        let o = order(std::mem::take(&mut groups[g]), cur, seam, last_seam);
        cur = end_of(&o, cur, DVec2::ZERO);
        let label = (g > 0).then(|| (g - 1) as u32);
        marks.extend(std::iter::repeat_n(label, o.len()));
        out.extend(o);
    }
    (out, marks)
}

/// Order paths nearest-neighbour from `start`, choosing each loop's seam
/// and each line's direction.
pub(super) fn order(
    mut paths: Vec<Path>,
    start: DVec2,
    seam: Seam,
    last_seam: &mut Option<DVec2>,
) -> Vec<Path> {
    let mut out = Vec::with_capacity(paths.len());
    let mut cur = start;
    // walls before infill, and outer walls of a depth first
    let rank = |r: Role| match r {
        Role::InnerWall => 0,
        Role::OuterWall => 1,
        Role::GapFill => 2,
        Role::Solid => 3,
        Role::Sparse => 4,
    };
    // loops and open paths of a role are ordered apart (gap fill has both)
    paths.sort_by_key(|p| (rank(p.role), !p.closed));
    let mut groups: Vec<Vec<Path>> = Vec::new();
    for p in paths {
        match groups.last_mut() {
            Some(g) if rank(g[0].role) == rank(p.role) && g[0].closed == p.closed => g.push(p),
            _ => groups.push(vec![p]),
        }
    }
    for g in groups {
        if g[0].closed {
            order_loops(g, &mut cur, seam, last_seam, &mut out);
        } else {
            order_lines(g, &mut cur, &mut out);
        }
    }
    out
}

/// Loops nearest-neighbour by their bounds, each started at its seam.
pub(super) fn order_loops(
    mut g: Vec<Path>,
    cur: &mut DVec2,
    seam: Seam,
    last_seam: &mut Option<DVec2>,
    out: &mut Vec<Path>,
) {
    let boxes: Vec<crate::geom::poly::BBox> = g
        .iter()
        .map(|p| crate::geom::poly::BBox::from_points(p.pts.iter()))
        .collect();
    // boxes bucketed on a grid by every cell they cover: the nearest box
    // is found by searching rings of cells outwards, and by a scan of all
    // that are left only when none is within a few rings
    const CELL: f64 = 2.0;
    const RINGS: i64 = 6;
    let cell_of = |v: f64| (v / CELL).floor() as i64;
    let mut entries = Vec::new();
    for (k, b) in boxes.iter().enumerate() {
        for x in cell_of(b.min.x)..=cell_of(b.max.x) {
            for y in cell_of(b.min.y)..=cell_of(b.max.y) {
                entries.push(((x, y), k));
            }
        }
    }
    let mut grid = Cells::new(&entries);
    let mut used = vec![false; g.len()];
    for _ in 0..g.len() {
        let dist = |k: usize| {
            let b = &boxes[k];
            let c = cur.clamp(b.min, b.max);
            c.distance_squared(*cur)
        };
        // the nearest, the lowest index among equals (a point inside
        // nested loops' boxes is at distance 0 from all of them); past a
        // few rings, a scan of all that are left
        let (mut best, sure) = nearest(
            &grid,
            CELL,
            *cur,
            RINGS,
            |k: usize| (!used[k]).then(|| dist(k)),
            |k, bk| k < bk,
        );
        if !sure {
            for k in (0..g.len()).filter(|&k| !used[k]) {
                let d = dist(k);
                if best.is_none_or(|(bd, bk)| d < bd || (d == bd && k < bk)) {
                    best = Some((d, k));
                }
            }
        }
        let Some((_, k)) = best else { break };
        used[k] = true;
        let b = &boxes[k];
        for x in cell_of(b.min.x)..=cell_of(b.max.x) {
            for y in cell_of(b.min.y)..=cell_of(b.max.y) {
                grid.remove(x, y, k);
            }
        }
        let mut p = std::mem::replace(
            &mut g[k],
            Path::uniform(Role::OuterWall, Vec::new(), 0.0, true),
        );
        let target = match seam {
            Seam::Nearest => *cur,
            Seam::Aligned => last_seam.unwrap_or(*cur),
            Seam::Rear => DVec2::new(boxes[k].center().x, boxes[k].max.y + 1e6),
        };
        let j = p
            .pts
            .iter()
            .enumerate()
            .map(|(j, q)| (j, q.distance_squared(target)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(0, |x| x.0);
        p.pts.rotate_left(j);
        p.widths.rotate_left(j);
        *last_seam = Some(p.pts[0]);
        let first = p.pts[0];
        p.pts.push(first);
        p.widths.push(p.widths[0]);
        *cur = first;
        out.push(p);
    }
}

/// Lines nearest-neighbour by either end, through a grid of their ends.
pub(super) fn order_lines(g: Vec<Path>, cur: &mut DVec2, out: &mut Vec<Path>) {
    const CELL: f64 = 2.0;
    let key = |q: DVec2| ((q.x / CELL).floor() as i64, (q.y / CELL).floor() as i64);
    let mut entries = Vec::with_capacity(2 * g.len());
    for (i, p) in g.iter().enumerate() {
        entries.push((key(p.pts[0]), (i, false)));
        entries.push((key(p.pts[p.pts.len() - 1]), (i, true)));
    }
    // (a printed line leaves the grid, so every entry found is unprinted)
    let mut grid = Cells::new(&entries);
    let mut g: Vec<Option<Path>> = g.into_iter().map(Some).collect();
    let mut remaining = g.len();
    while remaining > 0 {
        // the nearest end, the first found among equals
        let (best, _) = nearest(
            &grid,
            CELL,
            *cur,
            100_000,
            |(i, end): (usize, bool)| {
                let p = g[i].as_ref()?;
                let q = if end { p.pts[p.pts.len() - 1] } else { p.pts[0] };
                Some(q.distance_squared(*cur))
            },
            |_, _| false,
        );
        let Some((_, (i, end))) = best else { break };
        let Some(mut p) = g[i].take() else { break };
        remaining -= 1;
        let (a, b) = (key(p.pts[0]), key(p.pts[p.pts.len() - 1]));
        grid.remove(a.0, a.1, (i, false));
        grid.remove(b.0, b.1, (i, true));
        if end {
            p.pts.reverse();
            p.widths.reverse();
        }
        *cur = p.pts[p.pts.len() - 1];
        out.push(p);
    }
}
