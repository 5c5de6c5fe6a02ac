//! Triangle meshes: the relief stage's output and the slicer's input.
//!
//! - [`check`]: watertightness, manifold edges, orientation, degenerate faces;
//! - [`repair`]: what is safe to fix in an imported mesh;
//! - [`io`]: STL (binary and ASCII) and OBJ, out and in;
//! - [`section`]: the region a plane z = h cuts out of a closed mesh;
//! - [`shapes`]: the test regions of the slicer's fidelity measures.

pub mod check;
pub mod io;
pub mod repair;
pub mod section;
pub mod shapes;

use glam::DVec3;
use serde::Serialize;

/// An indexed triangle mesh in mm. Triangles wind counter-clockwise seen
/// from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

/// A box's 12 triangles, outward, over its corners numbered by bits (x
/// is bit 0, y bit 1, z bit 2: corner 0 at the low end, 7 at the high).
pub const BOX_FACES: [[u32; 3]; 12] = [
    [0, 2, 1],
    [1, 2, 3],
    [4, 5, 6],
    [5, 7, 6],
    [0, 1, 4],
    [1, 5, 4],
    [2, 6, 3],
    [3, 6, 7],
    [0, 4, 2],
    [2, 4, 6],
    [1, 3, 5],
    [3, 7, 5],
];

/// A builder that shares vertices at equal positions (to 0.1 µm) and with
/// equal tags, so faces built separately meet edge to edge. Tags keep
/// apart what only touches: two pieces meeting at a point stay two
/// manifold pieces instead of one pinched, non-manifold one.
///
/// Builders may work apart, in parallel, and be joined in order
/// ([`Builder::append`]): the mesh is the one a single builder would
/// have made.
#[derive(Default)]
pub struct Builder {
    pub mesh: Mesh,
    index: crate::geom::hash::FastMap<[i64; 4], u32>,
    /// Vertices appended without a look-up, not yet in `index`: their
    /// tags were new, so none of them could be an earlier vertex.
    unindexed: Vec<([i64; 4], u32)>,
    /// Every tag of the vertices, once a builder has been appended.
    tags: Option<crate::geom::hash::FastSet<u64>>,
}

/// A builder's faces and each vertex's key, ready to be appended.
pub struct Built {
    mesh: Mesh,
    keys: Vec<[i64; 4]>,
    /// The vertices' tags, each once.
    tags: Vec<u64>,
}

impl Builder {
    pub fn vertex(&mut self, p: DVec3) -> u32 {
        self.tagged(p, 0)
    }

    pub fn tagged(&mut self, p: DVec3, tag: u64) -> u32 {
        let key = [
            (p.x * 1e4).round() as i64,
            (p.y * 1e4).round() as i64,
            (p.z * 1e4).round() as i64,
            tag as i64,
        ];
        self.keyed(key, p)
    }

    fn keyed(&mut self, key: [i64; 4], p: DVec3) -> u32 {
        if !self.unindexed.is_empty() {
            self.index.extend(self.unindexed.drain(..));
        }
        *self.index.entry(key).or_insert_with(|| {
            if let Some(t) = &mut self.tags {
                t.insert(key[3] as u64);
            }
            self.mesh.vertices.push(p);
            (self.mesh.vertices.len() - 1) as u32
        })
    }

    /// The faces built and each vertex's key, for [`Builder::append`].
    pub fn built(self) -> Built {
        let mut keys = vec![[0i64; 4]; self.mesh.vertices.len()];
        for (key, &i) in &self.index {
            keys[i as usize] = *key;
        }
        let mut tags: Vec<u64> = keys.iter().map(|k| k[3] as u64).collect();
        tags.sort_unstable();
        tags.dedup();
        Built {
            mesh: self.mesh,
            keys,
            tags,
        }
    }

    /// The faces another builder built added after these, its vertices
    /// shared with these where they are equal: the mesh this builder
    /// would have made had it built those faces itself, in the same order.
    /// A builder whose tags are all new shares no vertex, and is added
    /// without a look-up for each.
    pub fn append(&mut self, other: Built) {
        let tags = self
            .tags
            .get_or_insert_with(|| self.index.keys().map(|k| k[3] as u64).collect());
        let fresh = other.tags.iter().all(|t| !tags.contains(t));
        tags.extend(other.tags.iter().copied());
        let to: Vec<u32> = if fresh {
            let at = self.mesh.vertices.len() as u32;
            self.mesh.vertices.extend(&other.mesh.vertices);
            self.unindexed.extend(
                other
                    .keys
                    .iter()
                    .enumerate()
                    .map(|(i, k)| (*k, at + i as u32)),
            );
            (at..at + other.keys.len() as u32).collect()
        } else {
            // (its vertices are numbered as it first met them, the order
            // this builder meets them in)
            other
                .keys
                .iter()
                .zip(&other.mesh.vertices)
                .map(|(key, p)| self.keyed(*key, *p))
                .collect()
        };
        self.mesh.triangles.extend(
            other
                .mesh
                .triangles
                .iter()
                .map(|t| [to[t[0] as usize], to[t[1] as usize], to[t[2] as usize]]),
        );
    }

    /// Add a triangle unless two of its corners are the same vertex.
    pub fn triangle(&mut self, a: u32, b: u32, c: u32) {
        if a != b && b != c && a != c {
            self.mesh.triangles.push([a, b, c]);
        }
    }

    /// The quad a-b-c-d (counter-clockwise from outside) as two triangles.
    pub fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.triangle(a, b, c);
        self.triangle(a, c, d);
    }

    pub fn finish(self) -> Mesh {
        self.mesh
    }
}

/// Summary numbers of a mesh.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshStats {
    pub triangles: usize,
    pub vertices: usize,
    /// mm³ (signed: negative when the faces point inward).
    pub volume: f64,
    /// mm².
    pub area: f64,
    /// [min x, min y, min z, max x, max y, max z] in mm.
    pub bbox: [f64; 6],
    pub check: check::Report,
}

impl Mesh {
    pub fn triangle(&self, t: &[u32; 3]) -> [DVec3; 3] {
        [
            self.vertices[t[0] as usize],
            self.vertices[t[1] as usize],
            self.vertices[t[2] as usize],
        ]
    }

    /// Enclosed volume by the divergence theorem.
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.triangle(t);
                a.dot(b.cross(c))
            })
            .sum::<f64>()
            / 6.0
    }

    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.triangle(t);
                (b - a).cross(c - a).length() * 0.5
            })
            .sum()
    }

    pub fn bbox(&self) -> (DVec3, DVec3) {
        if self.vertices.is_empty() {
            return (DVec3::ZERO, DVec3::ZERO);
        }
        self.vertices.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        )
    }

    pub fn stats(&self) -> MeshStats {
        let (lo, hi) = self.bbox();
        let r6 = |v: f64| (v * 1e6).round() / 1e6;
        MeshStats {
            triangles: self.triangles.len(),
            vertices: self.vertices.len(),
            volume: r6(self.volume()),
            area: r6(self.area()),
            bbox: [lo.x, lo.y, lo.z, hi.x, hi.y, hi.z].map(r6),
            check: check::check(self),
        }
    }
}

impl std::fmt::Display for MeshStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let b = &self.bbox;
        writeln!(
            f,
            "triangles        {} ({} vertices)",
            self.triangles, self.vertices
        )?;
        writeln!(f, "volume           {:.3} mm³", self.volume)?;
        writeln!(f, "surface area     {:.3} mm²", self.area)?;
        writeln!(
            f,
            "bounding box     {:.3} × {:.3} × {:.3} mm, from ({:.3}, {:.3}, {:.3}) to ({:.3}, {:.3}, {:.3})",
            b[3] - b[0],
            b[4] - b[1],
            b[5] - b[2],
            b[0],
            b[1],
            b[2],
            b[3],
            b[4],
            b[5]
        )?;
        write!(f, "manifold check   {}", self.check)
    }
}

/// A straight prism: `polys` (outer counter-clockwise, holes clockwise)
/// from z = 0 up to `height`, closed and outward. For test meshes and
/// fixtures: rings, wedges, bands.
pub fn prism(polys: &[crate::geom::Polygon], height: f64) -> Mesh {
    let mut b = Builder::default();
    for p in polys {
        let (pts, tris) = crate::geom::triangulate::triangulate(p);
        for t in &tris {
            let v = |k: usize, z: f64| DVec3::new(pts[k].x, pts[k].y, z);
            let (a, bb, c) = (
                b.vertex(v(t[0], 0.0)),
                b.vertex(v(t[1], 0.0)),
                b.vertex(v(t[2], 0.0)),
            );
            b.triangle(a, c, bb);
            let (a, bb, c) = (
                b.vertex(v(t[0], height)),
                b.vertex(v(t[1], height)),
                b.vertex(v(t[2], height)),
            );
            b.triangle(a, bb, c);
        }
        for r in p.rings() {
            for i in 0..r.len() {
                let (p0, p1) = (r[i].to_mm(), r[(i + 1) % r.len()].to_mm());
                let a0 = b.vertex(DVec3::new(p0.x, p0.y, 0.0));
                let b0 = b.vertex(DVec3::new(p1.x, p1.y, 0.0));
                let b1 = b.vertex(DVec3::new(p1.x, p1.y, height));
                let a1 = b.vertex(DVec3::new(p0.x, p0.y, height));
                b.quad(a0, b0, b1, a1);
            }
        }
    }
    b.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit box standing at height `z0`, its corners tagged `tag`.
    fn add_box(b: &mut Builder, z0: f64, tag: u64) {
        let corners: Vec<u32> = (0..8)
            .map(|c| {
                let p = DVec3::new((c & 1) as f64, ((c >> 1) & 1) as f64, z0 + (c >> 2) as f64);
                b.tagged(p, tag)
            })
            .collect();
        for t in BOX_FACES {
            b.triangle(
                corners[t[0] as usize],
                corners[t[1] as usize],
                corners[t[2] as usize],
            );
        }
    }

    #[test]
    fn builders_appended_in_order_make_the_mesh_one_builder_makes() {
        // the second box on the first: with the first's tag it shares the
        // four corners where they meet, with a tag of its own none
        for (tag, vertices) in [(7, 12), (8, 16)] {
            let mut one = Builder::default();
            add_box(&mut one, 0.0, 7);
            add_box(&mut one, 1.0, tag);
            let mut joined = Builder::default();
            for (z0, t) in [(0.0, 7), (1.0, tag)] {
                let mut part = Builder::default();
                add_box(&mut part, z0, t);
                joined.append(part.built());
            }
            // a vertex added after the appends is found among theirs
            let corner = DVec3::new(1.0, 1.0, 1.0);
            assert_eq!(joined.tagged(corner, 7), one.tagged(corner, 7), "tag {tag}");
            let (joined, one) = (joined.finish(), one.finish());
            assert_eq!(one.vertices.len(), vertices, "tag {tag}");
            assert_eq!(joined, one, "tag {tag}");
        }
    }
}
