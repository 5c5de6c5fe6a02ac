//! Is a mesh a closed, consistently oriented 2-manifold?

use serde::Serialize;

use super::Mesh;

/// What the check found. A watertight mesh has every count at zero and a
/// positive volume.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Report {
    /// Edges used by one face only (holes in the surface).
    pub open_edges: usize,
    /// Edges used by more than two faces.
    pub non_manifold_edges: usize,
    /// Edges whose two faces run the same way along them (a flipped face).
    pub misoriented_edges: usize,
    /// Faces with (near) zero area or a repeated corner.
    pub degenerate_faces: usize,
    /// Faces with the same three corners as another.
    pub duplicate_faces: usize,
    /// Connected pieces.
    pub components: usize,
    /// True when the faces point inward (negative volume).
    pub inside_out: bool,
    pub watertight: bool,
    /// Every edge is run as often one way as the other, and the volume is
    /// positive: the surface closes around its volume even where bodies
    /// touch (an edge or a face shared by two bodies), so every section
    /// closes. What slicing needs; a watertight mesh is closed.
    pub closed: bool,
    /// The middle of the first edge (in index order) that is not run as
    /// often both ways, where the surface is open, mm.
    pub open_at: Option<[f64; 3]>,
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.watertight {
            return write!(
                f,
                "watertight 2-manifold, outward normals, {} component(s)",
                self.components
            );
        }
        let mut parts = Vec::new();
        for (n, what) in [
            (self.open_edges, "open edges"),
            (self.non_manifold_edges, "non-manifold edges"),
            (self.misoriented_edges, "flipped-face edges"),
            (self.degenerate_faces, "degenerate faces"),
            (self.duplicate_faces, "duplicate faces"),
        ] {
            if n > 0 {
                parts.push(format!("{n} {what}"));
            }
        }
        if self.inside_out {
            parts.push("normals point inward".into());
        }
        // bodies that touch at an edge or a face: not a 2-manifold, but
        // every section closes, so it slices
        if self.closed {
            let touching = std::mem::take(&mut parts)
                .into_iter()
                .map(|p| {
                    if self.non_manifold_edges > 0 && p.ends_with("non-manifold edges") {
                        let n = self.non_manifold_edges;
                        format!(
                            "bodies touching at {n} edge{}",
                            if n == 1 { "" } else { "s" }
                        )
                    } else {
                        p
                    }
                })
                .collect::<Vec<_>>();
            return write!(
                f,
                "closed, sliceable: {}, {} component(s)",
                touching.join(", "),
                self.components
            );
        }
        // every verdict has its reason
        if parts.is_empty() {
            parts.push(if self.components == 0 {
                "no faces".into()
            } else {
                "it encloses no volume".into()
            });
        }
        write!(f, "NOT watertight: {}", parts.join(", "))
    }
}

/// A face's corners turned so the lowest index comes first, keeping the
/// winding: equal for the same face the same way round only.
pub fn oriented_key(t: &[u32; 3]) -> [u32; 3] {
    let k = (0..3).min_by_key(|&i| t[i]).unwrap_or(0);
    [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
}

/// Faces smaller than this (mm²) count as degenerate.
pub const MIN_FACE_AREA: f64 = 1e-10;

pub fn check(m: &Mesh) -> Report {
    let mut r = Report::default();
    // directed edge counts
    let mut edges: crate::geom::hash::FastMap<(u32, u32), u32> = Default::default();
    edges.reserve(m.triangles.len() * 3);
    let mut seen: crate::geom::hash::FastMap<[u32; 3], ()> = Default::default();
    for t in &m.triangles {
        let [a, b, c] = m.triangle(t);
        if t[0] == t[1]
            || t[1] == t[2]
            || t[0] == t[2]
            || (b - a).cross(c - a).length() * 0.5 < MIN_FACE_AREA
        {
            r.degenerate_faces += 1;
        }
        // the same face the same way round (a face and its opposite twin,
        // where two bodies touch, are not duplicates)
        if seen.insert(oriented_key(t), ()).is_some() {
            r.duplicate_faces += 1;
        }
        for (u, v) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *edges.entry((u, v)).or_insert(0) += 1;
        }
    }
    let mut unbalanced: Option<(u32, u32)> = None;
    for (&(u, v), &n) in &edges {
        if u > v && edges.contains_key(&(v, u)) {
            continue; // counted from the other side
        }
        let back = edges.get(&(v, u)).copied().unwrap_or(0);
        if n != back {
            let e = (u.min(v), u.max(v));
            unbalanced = Some(unbalanced.map_or(e, |x| x.min(e)));
        }
        let total = n + back;
        match total {
            1 => r.open_edges += 1,
            2 if n == 1 && back == 1 => {}
            2 => r.misoriented_edges += 1,
            _ => r.non_manifold_edges += 1,
        }
    }
    r.components = components(m);
    r.inside_out = m.volume() < 0.0;
    r.watertight = r.open_edges == 0
        && r.non_manifold_edges == 0
        && r.misoriented_edges == 0
        && r.degenerate_faces == 0
        && r.duplicate_faces == 0
        && !r.inside_out
        && !m.triangles.is_empty();
    r.closed = unbalanced.is_none() && !r.inside_out && !m.triangles.is_empty();
    r.open_at = unbalanced.map(|(u, v)| {
        let c = (m.vertices[u as usize] + m.vertices[v as usize]) * 0.5;
        [c.x, c.y, c.z]
    });
    r
}

/// Connected components through shared vertices.
pub fn components(m: &Mesh) -> usize {
    let mut sets = crate::geom::sets::Sets::new(m.vertices.len());
    for t in &m.triangles {
        sets.join(t[0], t[1]);
        sets.join(t[1], t[2]);
    }
    let mut used = vec![false; m.vertices.len()];
    for t in &m.triangles {
        for &v in t {
            used[v as usize] = true;
        }
    }
    let mut roots = crate::geom::hash::FastSet::default();
    for v in 0..m.vertices.len() as u32 {
        if used[v as usize] {
            roots.insert(sets.root(v));
        }
    }
    roots.len()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use glam::DVec3;

    /// A unit cube, outward.
    pub fn cube() -> Mesh {
        let v = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        let triangles = vec![
            [0, 2, 1],
            [1, 2, 3], // bottom z=0
            [4, 5, 6],
            [5, 7, 6], // top z=1
            [0, 1, 4],
            [1, 5, 4], // y=0
            [2, 6, 3],
            [3, 6, 7], // y=1
            [0, 4, 2],
            [2, 4, 6], // x=0
            [1, 3, 5],
            [3, 7, 5], // x=1
        ];
        Mesh {
            vertices: v,
            triangles,
        }
    }

    #[test]
    fn cube_is_watertight() {
        let m = cube();
        let r = check(&m);
        assert!(r.watertight, "{r:?}");
        assert!((m.volume() - 1.0).abs() < 1e-12);
        assert!((m.area() - 6.0).abs() < 1e-12);
        assert_eq!(r.components, 1);
    }

    #[test]
    fn broken_cubes_are_caught() {
        let mut open = cube();
        open.triangles.pop();
        let r = check(&open);
        assert_eq!(r.open_edges, 3);
        assert!(!r.watertight);
        let mut flipped = cube();
        flipped.triangles[0].swap(1, 2);
        let r = check(&flipped);
        assert_eq!(r.misoriented_edges, 3);
        let mut inverted = cube();
        for t in &mut inverted.triangles {
            t.swap(1, 2);
        }
        let r = check(&inverted);
        assert!(r.inside_out && !r.watertight);
        let mut dup = cube();
        dup.triangles.push([4, 5, 6]);
        let r = check(&dup);
        assert_eq!(r.duplicate_faces, 1);
        assert!(r.non_manifold_edges > 0);
    }
}
