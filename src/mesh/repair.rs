//! Safe repairs for imported meshes: merge near-coincident vertices, drop
//! degenerate and duplicate faces, make the winding consistent and
//! outward. Holes and non-manifold edges are reported, not patched.

use std::collections::VecDeque;

use crate::geom::hash::{FastMap as HashMap, FastSet};

use serde::Serialize;

use super::Mesh;
use super::check::MIN_FACE_AREA;

/// What [`repair`] changed.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Repairs {
    pub merged_vertices: usize,
    pub dropped_degenerate: usize,
    pub dropped_duplicates: usize,
    pub flipped_faces: usize,
}

impl Repairs {
    pub fn any(&self) -> bool {
        self.merged_vertices
            + self.dropped_degenerate
            + self.dropped_duplicates
            + self.flipped_faces
            > 0
    }
}

impl std::fmt::Display for Repairs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "merged {} near-coincident vertices, dropped {} degenerate and {} duplicate faces, flipped {} faces",
            self.merged_vertices,
            self.dropped_degenerate,
            self.dropped_duplicates,
            self.flipped_faces
        )
    }
}

/// Vertices closer than this (mm) are merged.
pub const MERGE_DISTANCE: f64 = 1e-4;

/// A grid cell and its 26 neighbours, the cell itself first.
const NEIGHBOURS: [[i64; 3]; 27] = {
    let mut out = [[0i64; 3]; 27];
    let mut k = 1;
    let mut i = 0;
    while i < 27 {
        let d = [i as i64 / 9 - 1, (i as i64 / 3) % 3 - 1, i as i64 % 3 - 1];
        if !(d[0] == 0 && d[1] == 0 && d[2] == 0) {
            out[k] = d;
            k += 1;
        }
        i += 1;
    }
    out
};

pub fn repair(m: &mut Mesh) -> Repairs {
    let mut r = Repairs::default();
    // merge on a grid of MERGE_DISTANCE, looking at neighbouring cells too
    let cell = |p: glam::DVec3| -> [i64; 3] {
        [
            (p.x / MERGE_DISTANCE).floor() as i64,
            (p.y / MERGE_DISTANCE).floor() as i64,
            (p.z / MERGE_DISTANCE).floor() as i64,
        ]
    };
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::default();
    let mut remap: Vec<u32> = Vec::with_capacity(m.vertices.len());
    let mut kept: Vec<glam::DVec3> = Vec::new();
    for p in &m.vertices {
        let c = cell(*p);
        // its own cell first, where a twin nearly always is
        let found = NEIGHBOURS.iter().find_map(|d| {
            let list = grid.get(&[c[0] + d[0], c[1] + d[1], c[2] + d[2]])?;
            list.iter()
                .copied()
                .find(|&k| kept[k as usize].distance(*p) < MERGE_DISTANCE)
        });
        let id = match found {
            Some(k) => {
                r.merged_vertices += 1;
                k
            }
            None => {
                kept.push(*p);
                let k = (kept.len() - 1) as u32;
                grid.entry(c).or_default().push(k);
                k
            }
        };
        remap.push(id);
    }
    let mut seen = FastSet::default();
    let mut tris = Vec::with_capacity(m.triangles.len());
    for t in &m.triangles {
        let t = [
            remap[t[0] as usize],
            remap[t[1] as usize],
            remap[t[2] as usize],
        ];
        let (a, b, c) = (
            kept[t[0] as usize],
            kept[t[1] as usize],
            kept[t[2] as usize],
        );
        if t[0] == t[1]
            || t[1] == t[2]
            || t[0] == t[2]
            || (b - a).cross(c - a).length() * 0.5 < MIN_FACE_AREA
        {
            r.dropped_degenerate += 1;
            continue;
        }
        if !seen.insert(super::check::oriented_key(&t)) {
            r.dropped_duplicates += 1;
            continue;
        }
        tris.push(t);
    }
    m.vertices = kept;
    m.triangles = tris;
    r.flipped_faces = orient(m);
    r
}

/// Make neighbouring faces agree (walking across edges shared by exactly
/// two faces), then turn each closed component outward. Returns the number
/// of faces flipped.
pub fn orient(m: &mut Mesh) -> usize {
    let n = m.triangles.len();
    // each edge's face count and its first two faces (only an edge of two
    // faces is walked across)
    let mut by_edge: HashMap<(u32, u32), (u32, [usize; 2])> = HashMap::default();
    by_edge.reserve(n * 3 / 2);
    for (i, t) in m.triangles.iter().enumerate() {
        for (u, v) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            let e = by_edge.entry((u.min(v), u.max(v))).or_insert((0, [0; 2]));
            if e.0 < 2 {
                e.1[e.0 as usize] = i;
            }
            e.0 += 1;
        }
    }
    let has = |t: &[u32; 3], u: u32, v: u32| {
        (t[0] == u && t[1] == v) || (t[1] == u && t[2] == v) || (t[2] == u && t[0] == v)
    };
    let mut done = vec![false; n];
    let mut flipped = 0;
    for start in 0..n {
        if done[start] {
            continue;
        }
        let mut comp = vec![start];
        done[start] = true;
        let mut q = VecDeque::from([start]);
        while let Some(i) = q.pop_front() {
            let t = m.triangles[i];
            for (u, v) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                let (count, list) = by_edge[&(u.min(v), u.max(v))];
                if count != 2 {
                    continue;
                }
                let j = if list[0] == i { list[1] } else { list[0] };
                if done[j] {
                    continue;
                }
                // a consistent neighbour runs the shared edge the other way
                if has(&m.triangles[j], u, v) {
                    m.triangles[j].swap(1, 2);
                    flipped += 1;
                }
                done[j] = true;
                comp.push(j);
                q.push_back(j);
            }
        }
        // only a piece that closes on itself has an inside to face away
        // from: the faces where two bodies touch (edges of more than two
        // faces) are pieces of their own and keep their winding
        let mut directed: FastSet<(u32, u32)> = FastSet::default();
        for &i in &comp {
            let t = m.triangles[i];
            directed.extend([(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]);
        }
        if !directed.iter().all(|&(u, v)| directed.contains(&(v, u))) {
            continue;
        }
        let vol: f64 = comp
            .iter()
            .map(|&i| {
                let [a, b, c] = m.triangle(&m.triangles[i]);
                a.dot(b.cross(c))
            })
            .sum();
        if vol < 0.0 {
            for &i in &comp {
                m.triangles[i].swap(1, 2);
            }
            flipped += comp.len();
        }
    }
    flipped
}
