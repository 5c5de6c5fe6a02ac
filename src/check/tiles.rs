//! The checks that look at one tile's geometry alone run once per
//! distinct tile: tiles that are translated copies of one another share
//! the findings, moved to each copy.

use glam::DVec2;

use super::Violation;
use crate::design::Built;
use crate::geom::poly::Polygon;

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
            for (tile, d) in members {
                v.push(Violation {
                    at: [at.x + d.x, at.y + d.y],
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

/// Tiles that are translated copies of one another, grouped: each group's
/// representative (a tile index, or `None` for the merged region when
/// tiles touch) and every member with its offset from it.
#[allow(clippy::type_complexity)]
fn tile_groups(b: &Built) -> Vec<(Option<usize>, Vec<(Option<usize>, DVec2)>)> {
    if b.layout.is_merged() {
        return vec![(None, vec![(None, DVec2::ZERO)])];
    }
    let mut groups: Vec<(Option<usize>, Vec<(Option<usize>, DVec2)>)> = Vec::new();
    let mut index: crate::geom::hash::FastMap<(u64, u64, bool), usize> = Default::default();
    for (i, t) in b.layout.tiles.iter().enumerate() {
        if t.clipped {
            groups.push((Some(i), vec![(Some(i), DVec2::ZERO)]));
            continue;
        }
        let key = (
            t.rotation.rem_euclid(360.0).to_bits(),
            t.scale.to_bits(),
            t.mirrored,
        );
        match index.get(&key) {
            Some(&g) => {
                let rep = groups[g].0.unwrap_or(i);
                let d = t.center - b.layout.tiles[rep].center;
                groups[g].1.push((Some(i), d));
            }
            None => {
                index.insert(key, groups.len());
                groups.push((Some(i), vec![(Some(i), DVec2::ZERO)]));
            }
        }
    }
    groups
}
