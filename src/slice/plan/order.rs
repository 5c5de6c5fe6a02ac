//! The order a layer's paths print in: object by object (a tile at a
//! time, where the printer labels objects), island by island within
//! each, and within an island its walls, gap fill and infill, nearest
//! first, each loop started at its seam ([`super::seam`]).
//!
//! Which island and object each path is in does not depend on where the
//! nozzle is, and is worked out for many layers at once ([`group`]); the
//! walk from the nozzle, which starts where the island before ended,
//! goes one island after another ([`order_grouped`]). (Making every
//! island of a layer ready for its walk in parallel was tried: on two
//! cores, busy with the G-code text too, it held more memory and was
//! slower.)

use glam::DVec2;

use super::super::Seam;
use super::super::toolpath::{Path, Role};
use super::copies::{Walks, Went};
use super::seam;
use super::{Object, Regioned, end_of};
use crate::geom::grid::{Boxes, Cells, cell_of, nearest};
use crate::geom::poly::{BBox, Polygon};

/// A layer's paths put in their islands, and its islands in their
/// objects ([`group`]).
pub(super) struct Grouped {
    /// Each island's paths, then those of no island.
    groups: Vec<Vec<Path>>,
    /// Each object's islands (0 for none, k + 1 for object k).
    by_object: Vec<Vec<usize>>,
}

/// Put a layer's paths in their islands and its islands in their
/// objects, by its region made ready; `known`, the islands of the first
/// of them, as they were looked up before (those of its run's shell,
/// [`Regioned::shell_islands`]).
pub(super) fn group(paths: Vec<Path>, ready: &Regioned, known: &[Option<usize>]) -> Grouped {
    let (owner, region) = (&ready.owner, &ready.region);
    let stray = region.len();
    let mut groups: Vec<Vec<Path>> = vec![Vec::new(); region.len() + 1];
    let known = &known[..known.len().min(paths.len())];
    let rest = ready.parts.islands(&paths[known.len()..], region);
    let island = known.iter().copied().chain(rest);
    for (p, j) in paths.into_iter().zip(island) {
        groups[j.unwrap_or(stray)].push(p);
    }
    // each object's islands (0 for none, k + 1 for object k)
    let mut by_object: Vec<Vec<usize>> = vec![Vec::new(); ready.objects + 1];
    for (j, g) in groups.iter().enumerate() {
        if !g.is_empty() {
            let o = owner.get(j).copied().flatten();
            by_object[o.map_or(0, |k| k as usize + 1)].push(j);
        }
    }
    Grouped { groups, by_object }
}

/// A layer's paths ([`group`]ed) in print order, island by island: each
/// part of the layer's region (an island) whole, its walls, gap fill and infill
/// ([`Island::walk`]), then the nearest island left. Where there are labelled
/// objects, first the islands that belong to none (a base plate), then
/// the objects nearest first, each one's islands together. Paths that no
/// island holds are an island of their own. Returns the paths with each
/// one's object and island.
pub(super) fn order_grouped(
    grouped: Grouped,
    objects: &[Object],
    region: &[Polygon],
    start: DVec2,
    seam: Seam,
    last_seam: &mut Option<DVec2>,
) -> Ordered {
    let Grouped {
        mut groups,
        mut by_object,
    } = grouped;
    let stray = region.len();
    let mut out = Ordered::default();
    let mut walks = Walks::default();
    let mut cur = start;
    // the objects with islands on the layer, by their centres (nearest
    // first, the first of equals)
    let left: Vec<usize> = (1..by_object.len())
        .filter(|&g| !by_object[g].is_empty())
        .collect();
    let mut centres = Boxes::new(
        left.iter()
            .map(|&g| BBox::from_points(std::iter::once(&objects[g - 1].centre)))
            .collect(),
    );
    let mut next = (!by_object[0].is_empty()).then_some(0);
    loop {
        let o = match next.take() {
            Some(o) => o,
            None => match centres.take_nearest(cur) {
                Some(k) => left[k],
                None => break,
            },
        };
        let label = (o > 0).then(|| (o - 1) as u32);
        let isles = std::mem::take(&mut by_object[o]);
        let mut boxes = Boxes::new(
            isles
                .iter()
                .map(|&j| match region.get(j) {
                    Some(part) => part.bbox(),
                    None => BBox::from_points(groups[j].iter().flat_map(|p| p.pts.iter())),
                })
                .collect(),
        );
        while let Some(k) = boxes.take_nearest(cur) {
            let j = isles[k];
            let from = out.paths.len();
            walks.walk(
                std::mem::take(&mut groups[j]),
                cur,
                seam,
                last_seam,
                &mut out.paths,
                |paths, last_seam, out, went| {
                    let mut at = cur;
                    Island::new(paths).walk(&mut at, seam, last_seam, out, went);
                },
            );
            cur = end_of(&out.paths[from..], cur, DVec2::ZERO);
            let n = out.paths.len() - from;
            out.objects.extend(std::iter::repeat_n(label, n));
            out.islands
                .extend(std::iter::repeat_n((j < stray).then_some(j), n));
        }
    }
    out
}

/// A layer's paths in print order, with each one's labelled object and
/// its island (the part of the layer's region it lies in; none for a
/// path no part holds).
#[derive(Default)]
pub(super) struct Ordered {
    pub paths: Vec<Path>,
    pub objects: Vec<Option<u32>>,
    pub islands: Vec<Option<usize>>,
}

/// Order paths nearest-neighbour from `start`, choosing each loop's seam
/// and each line's direction ([`Island::walk`]).
#[cfg(test)]
fn order(paths: Vec<Path>, start: DVec2, seam: Seam, last_seam: &mut Option<DVec2>) -> Vec<Path> {
    let mut out = Vec::with_capacity(paths.len());
    let mut cur = start;
    Island::new(paths).walk(&mut cur, seam, last_seam, &mut out, &mut Vec::new());
    out
}

/// A path of an island, with its index among the island's paths.
type Kept = (u32, Path);

/// An island's paths made ready for the walk from the nozzle: its wall
/// loops edge by edge (each outer wall with the inner walls nearest it),
/// then the rest role by role, with the grids of their nearest searches.
struct Island {
    /// Each edge's inner walls, then its outer wall (none for the inner
    /// walls no outer wall is near).
    walls: Vec<Option<(Loops, Option<Loops>)>>,
    /// Where each edge's walls lie.
    wall_boxes: Boxes,
    /// Gap fill, skin and infill (and any open wall, before them): each
    /// role's loops, then its lines.
    rest: Vec<Run>,
}

impl Island {
    fn new(paths: Vec<Path>) -> Island {
        let (walls, mut paths): (Vec<Kept>, Vec<Kept>) = (0u32..)
            .zip(paths)
            .partition(|(_, p)| p.closed && p.role.is_wall());
        let edges = wall_edges(walls);
        let wall_boxes = Boxes::new(
            edges
                .iter()
                .map(|g| BBox::from_points(g.iter().flat_map(|(_, p)| p.pts.iter())))
                .collect(),
        );
        let walls = edges
            .into_iter()
            .map(|mut g| {
                let outer = (g[g.len() - 1].1.role == Role::OuterWall)
                    .then(|| g.pop())
                    .flatten();
                Some((Loops::new(g), outer.map(|o| Loops::new(vec![o]))))
            })
            .collect();
        let rank = |r: Role| match r {
            Role::InnerWall => 0,
            Role::OuterWall => 1,
            Role::GapFill => 2,
            Role::Solid => 3,
            Role::Sparse => 4,
        };
        // loops and open paths of a role are ordered apart (gap fill has both)
        paths.sort_by_key(|(_, p)| (rank(p.role), !p.closed));
        let mut runs: Vec<Vec<Kept>> = Vec::new();
        for p in paths {
            match runs.last_mut() {
                Some(g) if rank(g[0].1.role) == rank(p.1.role) && g[0].1.closed == p.1.closed => {
                    g.push(p)
                }
                _ => runs.push(vec![p]),
            }
        }
        let rest = runs
            .into_iter()
            .map(|g| {
                if g[0].1.closed {
                    Run::Loops(Loops::new(g))
                } else {
                    Run::Lines(Lines::new(g))
                }
            })
            .collect();
        Island {
            walls,
            wall_boxes,
            rest,
        }
    }

    /// The island's paths nearest-neighbour from `cur`, each loop started
    /// at its seam and each line run in the direction it is nearest,
    /// appended to `out`, and how each went to `went`: edge by edge, the
    /// inner walls and then the outer wall, before the nearest edge left;
    /// then the rest.
    fn walk(
        mut self,
        cur: &mut DVec2,
        seam: Seam,
        last_seam: &mut Option<DVec2>,
        out: &mut Vec<Path>,
        went: &mut Vec<Went>,
    ) {
        while let Some(k) = self.wall_boxes.take_nearest(*cur) {
            let Some((inner, outer)) = self.walls[k].take() else {
                continue;
            };
            inner.walk(cur, seam, last_seam, out, went);
            if let Some(o) = outer {
                o.walk(cur, seam, last_seam, out, went);
            }
        }
        for run in self.rest {
            match run {
                // the seams of loops inside the part (skins, gap fill) are
                // not seen: each starts nearest the nozzle, and leaves the
                // walls' seam rule alone
                Run::Loops(g) => g.walk(cur, Seam::Nearest, &mut None, out, went),
                Run::Lines(g) => g.walk(cur, out, went),
            }
        }
    }
}

/// Wall loops by edge: each inner wall goes with the outer wall nearest
/// it (by most of a few of its points), after the other inner walls of
/// that edge, and the outer wall last; so the nozzle goes round a hole's
/// walls once, not once for every depth. Inner walls no outer wall is
/// near are an edge of their own, the last.
fn wall_edges(walls: Vec<Kept>) -> Vec<Vec<Kept>> {
    /// Grid cell of the outer walls' points, mm, and how many rings of
    /// cells an inner wall's point looks out for its outer wall.
    const CELL: f64 = 1.0;
    const RINGS: i64 = 4;
    /// Points of an inner wall that vote for its outer wall.
    const VOTES: usize = 8;
    let (outers, inners): (Vec<Kept>, Vec<Kept>) = walls
        .into_iter()
        .partition(|(_, p)| p.role == Role::OuterWall);
    let key = |q: DVec2| (cell_of(q.x, CELL), cell_of(q.y, CELL));
    let entries: Vec<((i64, i64), (usize, usize))> = outers
        .iter()
        .enumerate()
        .flat_map(|(k, (_, p))| {
            p.pts
                .iter()
                .enumerate()
                .map(move |(i, q)| (key(*q), (k, i)))
        })
        .collect();
    let grid = Cells::new(&entries);
    let mut groups: Vec<Vec<Kept>> = vec![Vec::new(); outers.len() + 1];
    let strays = outers.len();
    for (id, p) in inners {
        let step = p.pts.len().div_ceil(VOTES).max(1);
        if outers.len() == 1 {
            // one outer wall has every vote that finds any: the first
            // point with an outer wall's point in the cells searched
            let finds = |q: &DVec2| {
                let (cx, cy) = key(*q);
                (cx - RINGS..=cx + RINGS)
                    .any(|x| (cy - RINGS..=cy + RINGS).any(|y| !grid.get(x, y).is_empty()))
            };
            let owner = if p.pts.iter().step_by(step).any(finds) {
                0
            } else {
                strays
            };
            groups[owner].push((id, p));
            continue;
        }
        let mut votes: Vec<usize> = p
            .pts
            .iter()
            .step_by(step)
            .filter_map(|q| {
                let (best, _) = nearest(
                    &grid,
                    CELL,
                    *q,
                    RINGS,
                    |(k, i): (usize, usize)| Some(outers[k].1.pts[i].distance_squared(*q)),
                    |_, _| false,
                );
                best.map(|(_, (k, _))| k)
            })
            .collect();
        votes.sort_unstable();
        // the outer wall most of its points are nearest, the first among
        // equals
        let owner = votes
            .chunk_by(|a, b| a == b)
            .max_by(|a, b| a.len().cmp(&b.len()).then(b[0].cmp(&a[0])))
            .map_or(strays, |c| c[0]);
        groups[owner].push((id, p));
    }
    for (g, o) in groups.iter_mut().zip(outers) {
        g.push(o);
    }
    groups.retain(|g| !g.is_empty());
    groups
}

/// One role's paths of an island: loops, or open lines.
enum Run {
    Loops(Loops),
    Lines(Lines),
}

/// Loops taken nearest-neighbour by their bounds, each started at its
/// seam.
struct Loops {
    paths: Vec<Path>,
    /// Each one's index among the island's paths.
    ids: Vec<u32>,
    boxes: Boxes,
}

impl Loops {
    fn new(kept: Vec<Kept>) -> Loops {
        let (ids, paths): (Vec<u32>, Vec<Path>) = kept.into_iter().unzip();
        let boxes = Boxes::new(
            paths
                .iter()
                .map(|p| BBox::from_points(p.pts.iter()))
                .collect(),
        );
        Loops { paths, ids, boxes }
    }

    fn walk(
        mut self,
        cur: &mut DVec2,
        seam: Seam,
        last_seam: &mut Option<DVec2>,
        out: &mut Vec<Path>,
        went: &mut Vec<Went>,
    ) {
        while let Some(k) = self.boxes.take_nearest(*cur) {
            let mut p = std::mem::replace(
                &mut self.paths[k],
                Path::uniform(Role::OuterWall, Vec::new(), 0.0, true),
            );
            let to = seam::target(seam, *cur, *last_seam, self.boxes.get(k));
            let j = seam::start_at(&mut p, to);
            went.push(Went {
                k: self.ids[k],
                how: j as u32,
            });
            let first = p.pts[0];
            *last_seam = Some(first);
            *cur = first;
            out.push(p);
        }
    }
}

/// Lines taken nearest-neighbour by either end, through a grid of their
/// ends.
struct Lines {
    paths: Vec<Option<Path>>,
    /// Each one's index among the island's paths.
    ids: Vec<u32>,
    /// Each line's ends (true for the last point); a printed line leaves
    /// the grid, so every entry found is unprinted.
    grid: Cells<(usize, bool)>,
}

/// The cell of [`Lines`]' grid, mm.
const LINE_CELL: f64 = 2.0;

fn line_key(q: DVec2) -> (i64, i64) {
    (cell_of(q.x, LINE_CELL), cell_of(q.y, LINE_CELL))
}

impl Lines {
    fn new(kept: Vec<Kept>) -> Lines {
        let (ids, paths): (Vec<u32>, Vec<Path>) = kept.into_iter().unzip();
        let mut entries = Vec::with_capacity(2 * paths.len());
        for (i, p) in paths.iter().enumerate() {
            entries.push((line_key(p.pts[0]), (i, false)));
            entries.push((line_key(p.pts[p.pts.len() - 1]), (i, true)));
        }
        Lines {
            grid: Cells::new(&entries),
            paths: paths.into_iter().map(Some).collect(),
            ids,
        }
    }

    fn walk(mut self, cur: &mut DVec2, out: &mut Vec<Path>, went: &mut Vec<Went>) {
        let g = &mut self.paths;
        let mut remaining = g.len();
        while remaining > 0 {
            // the nearest end, the first found among equals
            let (best, _) = nearest(
                &self.grid,
                LINE_CELL,
                *cur,
                100_000,
                |(i, end): (usize, bool)| {
                    let p = g[i].as_ref()?;
                    let q = if end {
                        p.pts[p.pts.len() - 1]
                    } else {
                        p.pts[0]
                    };
                    Some(q.distance_squared(*cur))
                },
                |_, _| false,
            );
            let Some((_, (i, end))) = best else { break };
            let Some(mut p) = g[i].take() else { break };
            remaining -= 1;
            let (a, b) = (line_key(p.pts[0]), line_key(p.pts[p.pts.len() - 1]));
            self.grid.remove(a.0, a.1, (i, false));
            self.grid.remove(b.0, b.1, (i, true));
            if end {
                p.pts.reverse();
                p.widths.reverse();
            }
            went.push(Went {
                k: self.ids[i],
                how: u32::from(end),
            });
            *cur = p.pts[p.pts.len() - 1];
            out.push(p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A region made ready, with no objects.
    fn ready(region: &[Polygon]) -> Regioned {
        Regioned::new(&std::sync::Arc::new(region.to_vec()), &[])
    }

    fn square(x: f64) -> Polygon {
        crate::geom::poly::rect_mm(x, 0.0, 5.0, 5.0)
    }

    fn square_loop(x: f64, inset: f64, role: Role) -> Path {
        let (a, b) = (x + inset, x + 5.0 - inset);
        Path::uniform(
            role,
            vec![
                DVec2::new(a, inset),
                DVec2::new(b, inset),
                DVec2::new(b, 5.0 - inset),
                DVec2::new(a, 5.0 - inset),
            ],
            0.45,
            true,
        )
    }

    #[test]
    fn a_shell_s_islands_are_looked_up_once_a_run_and_group_as_a_lookup_does() {
        let region = vec![square(0.0), square(8.0), square(30.0)];
        let shell = vec![
            square_loop(0.0, 0.2, Role::OuterWall),
            square_loop(8.0, 0.2, Role::OuterWall),
            // off every part: no island
            square_loop(16.0, 0.2, Role::OuterWall),
            square_loop(30.0, 0.6, Role::InnerWall),
        ];
        let ready = ready(&region);
        let once = ready.shell_islands(3, &shell);
        let looked_up = ready.parts.islands(&shell, &region);
        assert_eq!(once.get(), Some(&looked_up));
        assert_eq!(looked_up, [Some(0), Some(1), None, Some(2)]);
        // the run's second layer takes the same lookup; another run its own
        assert!(std::sync::Arc::ptr_eq(
            &once,
            &ready.shell_islands(3, &shell)
        ));
        assert!(!std::sync::Arc::ptr_eq(
            &once,
            &ready.shell_islands(4, &shell[..2])
        ));
        // a layer's paths: the shell's, then its own infill
        let mut paths = shell.clone();
        paths.push(square_loop(8.0, 1.0, Role::Sparse));
        paths.push(square_loop(0.0, 1.0, Role::Sparse));
        let (a, b) = (
            group(paths.clone(), &ready, &looked_up),
            group(paths, &ready, &[]),
        );
        assert_eq!(a.groups, b.groups);
        assert_eq!(a.by_object, b.by_object);
        assert_eq!(a.groups[1].len(), 2);
        assert_eq!(a.groups[3].len(), 1);
    }

    #[test]
    fn two_islands_print_one_after_the_other_not_interleaved() {
        // two 5 mm squares 3 mm apart, each with an outer and an inner
        // wall loop and a line of gap fill, handed over role by role
        let region = vec![square(0.0), square(8.0)];
        let gap = |x: f64| {
            Path::uniform(
                Role::GapFill,
                vec![DVec2::new(x + 2.0, 2.5), DVec2::new(x + 3.0, 2.5)],
                0.3,
                false,
            )
        };
        let paths = || {
            vec![
                square_loop(0.0, 0.2, Role::OuterWall),
                square_loop(8.0, 0.2, Role::OuterWall),
                square_loop(0.0, 0.6, Role::InnerWall),
                square_loop(8.0, 0.6, Role::InnerWall),
                gap(0.0),
                gap(8.0),
            ]
        };
        let mut seam = None;
        let ordered = order_grouped(
            group(paths(), &ready(&region), &[]),
            &[],
            &region,
            DVec2::new(-1.0, 0.0),
            Seam::Nearest,
            &mut seam,
        );
        let ordered = ordered.paths;
        let island: Vec<usize> = ordered
            .iter()
            .map(|p| usize::from(p.pts[0].x > 6.5))
            .collect();
        // the near island whole, then the far one: inner wall, outer
        // wall, gap fill in each
        assert_eq!(island, [0, 0, 0, 1, 1, 1], "{island:?}");
        let roles: Vec<Role> = ordered.iter().map(|p| p.role).collect();
        assert_eq!(
            roles,
            [
                Role::InnerWall,
                Role::OuterWall,
                Role::GapFill,
                Role::InnerWall,
                Role::OuterWall,
                Role::GapFill
            ]
        );
        // the layer as one island (no region to part it) goes round each
        // square's walls, then back for the gap fill: the islands above
        // rule that out
        let mut seam = None;
        let whole = order_grouped(
            group(paths(), &ready(&[]), &[]),
            &[],
            &[],
            DVec2::new(-1.0, 0.0),
            Seam::Nearest,
            &mut seam,
        );
        let tours: Vec<usize> = whole
            .paths
            .iter()
            .map(|p| usize::from(p.pts[0].x > 6.5))
            .collect();
        assert_eq!(tours, [0, 0, 1, 1, 1, 0]);
    }

    #[test]
    fn each_edge_has_its_walls_inside_out_before_the_next_edge() {
        // one island, a 20 mm square with two square holes, each edge
        // with an outer wall and two inner walls, handed over depth by
        // depth
        let ring = |x: f64, y: f64, s: f64, role: Role| {
            Path::uniform(
                role,
                vec![
                    DVec2::new(x, y),
                    DVec2::new(x + s, y),
                    DVec2::new(x + s, y + s),
                    DVec2::new(x, y + s),
                ],
                0.45,
                true,
            )
        };
        // a hole's walls lie outside it: the outer wall 0.2 mm out, the
        // inner ones 0.6 and 1.0 mm out
        let hole = |x: f64, k: f64, role: Role| ring(x - k, 8.0 - k, 4.0 + 2.0 * k, role);
        let mut paths = Vec::new();
        for (k, role) in [
            (0.2, Role::OuterWall),
            (0.6, Role::InnerWall),
            (1.0, Role::InnerWall),
        ] {
            paths.push(ring(k, k, 20.0 - 2.0 * k, role));
            paths.push(hole(3.0, k, role));
            paths.push(hole(13.0, k, role));
        }
        let mut seam = None;
        let ordered = order(paths, DVec2::new(-1.0, -1.0), Seam::Nearest, &mut seam);
        // which edge each loop follows (0 the square's, 1 and 2 the
        // holes'), and its depth
        let edge: Vec<(usize, Role)> = ordered
            .iter()
            .map(|p| {
                let b = crate::geom::poly::BBox::from_points(p.pts.iter());
                let e = if b.size().x > 10.0 {
                    0
                } else if b.min.x < 8.0 {
                    1
                } else {
                    2
                };
                (e, p.role)
            })
            .collect();
        let edges: Vec<usize> = edge.iter().map(|e| e.0).collect();
        let mut runs = edges.clone();
        runs.dedup();
        // each edge once: its three loops together
        assert_eq!(runs.len(), 3, "{edges:?}");
        // and inside out: the inner walls, then the outer one
        for e in edge.chunks(3) {
            let roles: Vec<Role> = e.iter().map(|x| x.1).collect();
            assert_eq!(
                roles,
                [Role::InnerWall, Role::InnerWall, Role::OuterWall],
                "{edge:?}"
            );
        }
    }

    /// An island at `x`: a 5 mm square's outer and inner wall loops and
    /// three strands of gap fill inside, the last one bent.
    fn copy_island(x: f64) -> Vec<Path> {
        let line = |pts: &[(f64, f64)]| Path {
            role: Role::GapFill,
            pts: pts.iter().map(|&(u, v)| DVec2::new(x + u, v)).collect(),
            widths: vec![0.3; pts.len()],
            closed: false,
        };
        vec![
            square_loop(x, 0.2, Role::OuterWall),
            square_loop(x, 0.6, Role::InnerWall),
            line(&[(1.3, 1.7), (3.7, 1.8)]),
            line(&[(1.3, 3.3), (3.6, 3.2)]),
            line(&[(1.2, 2.5), (2.5, 2.7), (3.8, 2.4)]),
        ]
    }

    /// The island as walked on its own from `cur`.
    fn fresh(paths: Vec<Path>, cur: DVec2, last_seam: &mut Option<DVec2>) -> Vec<Path> {
        let mut out = Vec::new();
        let mut at = cur;
        Island::new(paths).walk(&mut at, Seam::Aligned, last_seam, &mut out, &mut Vec::new());
        out
    }

    /// The island walked by `walks`, as `order_grouped` walks it.
    fn walked(
        walks: &mut Walks,
        paths: Vec<Path>,
        cur: DVec2,
        last_seam: &mut Option<DVec2>,
        out: &mut Vec<Path>,
    ) {
        walks.walk(
            paths,
            cur,
            Seam::Aligned,
            last_seam,
            out,
            |paths, s, out, went| {
                let mut at = cur;
                Island::new(paths).walk(&mut at, Seam::Aligned, s, out, went);
            },
        );
    }

    #[test]
    fn a_moved_copy_entered_from_the_same_place_is_walked_as_the_first_was() {
        // three copies in a row 10 mm apart, each entered from 1 mm left
        // of its corner, with the last seam 2 mm left of it: the second
        // and the third are entered from the same place in them, and the
        // third takes the second's walk
        let mut walks = Walks::default();
        let (mut out, mut seam) = (Vec::new(), None);
        for k in 0..3 {
            let x = 10.0 * k as f64;
            let cur = DVec2::new(x - 1.0, 0.0);
            if k > 0 {
                seam = Some(DVec2::new(x - 2.0, 0.5));
            }
            let mut fresh_seam = seam;
            let from = out.len();
            walked(&mut walks, copy_island(x), cur, &mut seam, &mut out);
            let want = fresh(copy_island(x), cur, &mut fresh_seam);
            assert_eq!(out[from..], want[..], "copy {k}");
            assert_eq!(seam, fresh_seam, "the last seam after copy {k}");
        }
        // the first two were walked, the third replayed the second
        assert_eq!(walks.walked(), 2);

        // a copy entered from elsewhere is walked
        let cur = DVec2::new(40.0 - 1.0, 3.0);
        let mut s = Some(DVec2::new(38.0, 0.5));
        walked(&mut walks, copy_island(40.0), cur, &mut s, &mut out);
        assert_eq!(walks.walked(), 3);
        // and one that is not a copy (a strand 10 µm off) is walked too,
        // though it is entered as the second was
        let mut odd = copy_island(50.0);
        odd[3].pts[1].y += 0.01;
        let from = out.len();
        let mut s = Some(DVec2::new(48.0, 0.5));
        let want = fresh(odd.clone(), DVec2::new(49.0, 0.0), &mut s.clone());
        walked(&mut walks, odd, DVec2::new(49.0, 0.0), &mut s, &mut out);
        assert_eq!(walks.walked(), 4);
        assert_eq!(out[from..], want[..]);
    }
}
