//! Safe repairs for imported meshes: merge near-coincident vertices, drop
//! degenerate and duplicate faces, make the winding consistent and
//! outward. A sliver (a face of no area whose third corner lies on its
//! long edge, as CGAL's exports leave them) is dropped with the face
//! across its long edge split at that corner, so no T-junction opens a
//! hole. Holes and non-manifold edges are reported, not patched.

use std::collections::VecDeque;

use crate::geom::grid::cell_of;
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
    /// Faces split at a dropped sliver's middle corner.
    pub split_faces: usize,
}

impl Repairs {
    pub fn any(&self) -> bool {
        self.merged_vertices
            + self.dropped_degenerate
            + self.dropped_duplicates
            + self.flipped_faces
            + self.split_faces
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
        )?;
        if self.split_faces > 0 {
            write!(f, ", split {} faces at slivers' corners", self.split_faces)?;
        }
        Ok(())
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
            cell_of(p.x, MERGE_DISTANCE),
            cell_of(p.y, MERGE_DISTANCE),
            cell_of(p.z, MERGE_DISTANCE),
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
    // slivers: (the long edge's ends, the corner on it)
    let mut slivers: Vec<(u32, u32, u32)> = Vec::new();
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
            if let Some(s) = sliver(&t, &kept) {
                slivers.push(s);
            }
            continue;
        }
        if !seen.insert(super::check::oriented_key(&t)) {
            r.dropped_duplicates += 1;
            continue;
        }
        tris.push(t);
    }
    r.split_faces = split_at_slivers(&mut tris, &slivers);
    m.vertices = kept;
    m.triangles = tris;
    r.flipped_faces = orient(m);
    r
}

/// A face of three distinct corners and no area whose middle corner lies
/// inside its long edge: the long edge's ends and that corner.
fn sliver(t: &[u32; 3], p: &[glam::DVec3]) -> Option<(u32, u32, u32)> {
    if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
        return None;
    }
    (0..3).find_map(|k| {
        let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        let (pa, pb, pc) = (p[a as usize], p[b as usize], p[c as usize]);
        let ab = pb - pa;
        let u = (pc - pa).dot(ab) / ab.length_squared();
        (u > 0.0 && u < 1.0 && (pa + ab * u).distance(pc) < MERGE_DISTANCE).then_some((a, b, c))
    })
}

/// Each face that has a sliver's long edge a–b split in two at the
/// sliver's corner c (a–c and c–b), so the faces across the sliver's two
/// short edges meet it edge to edge. Slivers in a row along one edge
/// split the pieces in turn. Returns how many faces were split.
fn split_at_slivers(tris: &mut Vec<[u32; 3]>, slivers: &[(u32, u32, u32)]) -> usize {
    if slivers.is_empty() {
        return 0;
    }
    let key = |u: u32, v: u32| (u.min(v), u.max(v));
    let mut by_edge: HashMap<(u32, u32), Vec<usize>> = HashMap::default();
    for (i, t) in tris.iter().enumerate() {
        for k in 0..3 {
            by_edge
                .entry(key(t[k], t[(k + 1) % 3]))
                .or_default()
                .push(i);
        }
    }
    let mut split = 0;
    // a fan of slivers from one corner opens its long edges one by one:
    // each split makes the next sliver's long edge, so go round until
    // none is left that a split can take
    let mut left: Vec<(u32, u32, u32)> = slivers.to_vec();
    loop {
        let before = left.len();
        left.retain(|&(a, b, c)| !split_one(tris, &mut by_edge, a, b, c));
        split += before - left.len();
        if left.len() == before {
            break;
        }
    }
    split
}

/// [`split_at_slivers`] for one sliver: the one face with the edge a–b
/// (a second means the edge is not open) split at c. Whether it was.
fn split_one(
    tris: &mut Vec<[u32; 3]>,
    by_edge: &mut HashMap<(u32, u32), Vec<usize>>,
    a: u32,
    b: u32,
    c: u32,
) -> bool {
    let key = |u: u32, v: u32| (u.min(v), u.max(v));
    let i = match by_edge.get(&key(a, b)) {
        Some(l) if l.len() == 1 => l[0],
        _ => return false,
    };
    let t = tris[i];
    let Some(k) = (0..3).find(|&k| key(t[k], t[(k + 1) % 3]) == key(a, b)) else {
        return false;
    };
    let (u, v, w) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
    // u → c → v keeps the face's winding
    let first = [u, c, w];
    let second = [c, v, w];
    let j = tris.len();
    tris[i] = first;
    tris.push(second);
    by_edge.remove(&key(u, v));
    for (e, f) in [((u, c), i), ((c, v), j), ((c, w), i), ((c, w), j)] {
        by_edge.entry(key(e.0, e.1)).or_default().push(f);
    }
    if let Some(l) = by_edge.get_mut(&key(v, w)) {
        for x in l.iter_mut().filter(|x| **x == i) {
            *x = j;
        }
    }
    true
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

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn a_sliver_at_a_t_junction_is_dropped_and_its_neighbour_split() {
        // a tetrahedron whose face ABD is two faces meeting at M, the
        // middle of AB, with a sliver A–B–M closing the T-junction, as
        // CGAL writes them: dropped alone, it leaves AB, AM and MB open
        let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        let mesh = || Mesh {
            vertices: vec![
                p(0.0, 0.0, 0.0),
                p(1.0, 0.0, 0.0),
                p(0.0, 1.0, 0.0),
                p(0.0, 0.0, 1.0),
                p(0.5, 0.0, 0.0),
            ],
            // A B C D M = 0 1 2 3 4
            triangles: vec![
                [0, 2, 1],
                [0, 3, 2],
                [1, 2, 3],
                [0, 4, 3],
                [4, 1, 3],
                [0, 1, 4],
            ],
        };
        let mut m = mesh();
        let r = repair(&mut m);
        assert_eq!((r.dropped_degenerate, r.split_faces), (1, 1));
        let c = super::super::check::check(&m);
        assert!(c.watertight, "{c}");
        assert_eq!(m.triangles.len(), 6);
        // with the sliver only dropped, the mesh is open
        let mut open = mesh();
        open.triangles.pop();
        let c = super::super::check::check(&open);
        assert!(!c.watertight);
    }
}
