//! The checks that look at one tile's geometry alone run once per
//! distinct tile: tiles that are copies of one another, moved, or turned
//! and mirrored as a symmetry lays them, share the findings, placed on
//! each copy.

use glam::DVec2;

use super::Violation;
use crate::design::Built;
use crate::geom::congruent::{Motion, Shape, motions_onto};
use crate::geom::poly::{Polygon, same_within};

/// Runs `local` once per group of copies (`tile_groups`) and places what
/// it finds in every member of the group.
pub fn each_distinct(
    b: &Built,
    region: &[Polygon],
    local: impl Fn(&[Polygon]) -> Vec<Violation>,
) -> Vec<Violation> {
    let mut v = Vec::new();
    for (rep, members) in &tile_groups(b) {
        let polys: Vec<Polygon> = match rep {
            Some(t) => b.layout.tiles[*t].polygons.clone(),
            None => region.to_vec(),
        };
        for found in local(&polys) {
            let at = DVec2::from(found.at);
            for (tile, m) in members {
                let there = m.apply(at);
                v.push(Violation {
                    at: [there.x, there.y],
                    tile: tile.or_else(|| tile_at(b, at)),
                    ..found.clone()
                });
            }
        }
    }
    v
}

/// The tile a point lies in: the first whose bounds hold it.
pub fn tile_at(b: &Built, p: DVec2) -> Option<usize> {
    let bb = |i: usize| &b.layout.tiles[i].bbox;
    (0..b.layout.tiles.len()).find(|i| {
        let t = bb(*i);
        p.x >= t.min.x - crate::geom::tol::NO_LENGTH_MM
            && p.x <= t.max.x + crate::geom::tol::NO_LENGTH_MM
            && p.y >= t.min.y - crate::geom::tol::NO_LENGTH_MM
            && p.y <= t.max.y + crate::geom::tol::NO_LENGTH_MM
    })
}

/// A tile's place from its group's first: the translation by `d`.
fn moved(d: DVec2) -> Motion {
    Motion {
        from: DVec2::ZERO,
        to: d,
        turn: DVec2::X,
        mirror: false,
    }
}

/// Tiles that are copies of one another, grouped: each group's
/// representative (a tile index, or `None` for the merged region when
/// tiles touch) and every member with the motion that takes the
/// representative onto it. Tiles of one turn and mirror are moved copies
/// of the first of them; that first is a turned (or mirrored) copy of an
/// earlier group's representative where every one of its polygons is
/// ([`turned_copy`]), else a group of its own.
#[allow(clippy::type_complexity)]
fn tile_groups(b: &Built) -> Vec<(Option<usize>, Vec<(Option<usize>, Motion)>)> {
    if b.layout.is_merged() {
        return vec![(None, vec![(None, moved(DVec2::ZERO))])];
    }
    let tiles = &b.layout.tiles;
    let mut groups: Vec<(Option<usize>, Vec<(Option<usize>, Motion)>)> = Vec::new();
    // each turn and mirror's group, the motion onto its first tile, and
    // that tile's centre
    let mut index: crate::geom::hash::FastMap<(u64, u64, bool), (usize, Motion, DVec2)> =
        Default::default();
    for (i, t) in tiles.iter().enumerate() {
        if t.clipped {
            groups.push((Some(i), vec![(Some(i), moved(DVec2::ZERO))]));
            continue;
        }
        let key = (
            t.rotation.rem_euclid(360.0).to_bits(),
            t.scale.to_bits(),
            t.mirrored,
        );
        let (g, first, c) = *index.entry(key).or_insert_with(|| {
            let earlier = groups.iter().enumerate().find_map(|(g, (rep, _))| {
                let r = &tiles[(*rep)?];
                (!r.clipped && r.scale == t.scale)
                    .then(|| turned_copy(&r.polygons, &t.polygons))
                    .flatten()
                    .map(|m| (g, m))
            });
            match earlier {
                Some((g, m)) => (g, m, t.center),
                None => {
                    groups.push((Some(i), Vec::new()));
                    (groups.len() - 1, moved(DVec2::ZERO), t.center)
                }
            }
        });
        let m = Motion {
            to: first.to + (t.center - c),
            ..first
        };
        groups[g].1.push((Some(i), m));
    }
    groups
}

/// The motion that takes each of `rep`'s polygons onto one of `tile`'s,
/// if there is one: among those that take its largest onto theirs.
fn turned_copy(rep: &[Polygon], tile: &[Polygon]) -> Option<Motion> {
    let eps = crate::geom::clip::SAME_UM;
    let largest = |v: &[Polygon]| {
        v.iter()
            .max_by(|a, b| a.area_mm2().total_cmp(&b.area_mm2()))
            .cloned()
    };
    if rep.len() != tile.len() {
        return None;
    }
    let (q, p) = (largest(rep)?, largest(tile)?);
    let (qs, ps) = (Shape::of(&q), Shape::of(&p));
    motions_onto(&q, &qs, &p, &ps, eps).find(|m| {
        let mut taken = vec![false; tile.len()];
        rep.iter().all(|r| {
            let r = m.polygon(r);
            let k = (0..tile.len()).find(|&k| !taken[k] && same_within(&r, &tile[k], eps));
            k.map(|k| taken[k] = true).is_some()
        })
    })
}
