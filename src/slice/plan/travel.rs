//! How the nozzle travels between two paths of a layer. A travel inside
//! one island goes straight where it can, else around inside the island's
//! printed area (PrusaSlicer's "avoid crossing perimeters", Cura's
//! combing), near the island's outline; a travel that leaves an island
//! retracts, so no string is drawn over the fabric, and hops only where
//! its straight line would cross printed beads, as nothing shorter than
//! the detour limit keeps it off them.

use glam::DVec2;

use crate::geom::grid::{Crossing, EdgeGrid};
use crate::geom::poly::Polygon;

/// How a travel goes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Travel {
    /// Points passed on the way, model coordinates (a detour inside an
    /// island); empty for a straight travel.
    pub via: Vec<DVec2>,
    pub retract: bool,
    /// Lifted by the material's `z_hop` on the way.
    pub hop: bool,
}

/// A layer's outlines for its travels: each ring's edges on a grid
/// ([`EdgeGrid`]), with the island (the part of the region) each ring
/// bounds. They hold nothing of the region, so that the layers of a run,
/// which share their region, share them too.
pub(crate) struct Outlines {
    edges: EdgeGrid,
    /// The part of each ring.
    part: Vec<usize>,
    /// Whether each ring is its part's outer ring (one whose first point
    /// is the outer ring's).
    outer: Vec<bool>,
}

/// How far inside the outline a detour runs, as a fraction of the bead
/// width: about on the outer wall's centre line.
const INSET: f64 = 0.5;

impl Outlines {
    pub(crate) fn new(region: &[Polygon], cell: f64) -> Outlines {
        let mut rings = Vec::new();
        let mut part = Vec::new();
        let mut outer = Vec::new();
        for (j, p) in region.iter().enumerate() {
            let first = p.outer.first().map(|q| q.to_mm());
            for r in p.rings() {
                let ring: Vec<DVec2> = r.iter().map(|q| q.to_mm()).collect();
                outer.push(first.is_some() && first == ring.first().copied());
                rings.push(ring);
                part.push(j);
            }
        }
        Outlines {
            edges: EdgeGrid::new(rings, cell),
            part,
            outer,
        }
    }

    /// Whether the segment a–b crosses any outline.
    pub(crate) fn crosses(&self, a: DVec2, b: DVec2) -> bool {
        self.edges.crosses(a, b)
    }

    /// The travel from `a` (the end of a path in island `from`) to `b`
    /// (the start of one in island `to`), beads `width` wide: straight,
    /// or around inside the island when that is at most `max_detour`
    /// long; else retracted, and hopped when the straight line crosses
    /// printed beads (any island but the two ends' own, or either of them
    /// more than once on the way out and in).
    pub(crate) fn travel(
        &self,
        a: DVec2,
        b: DVec2,
        from: Option<usize>,
        to: Option<usize>,
        width: f64,
        max_detour: f64,
    ) -> Travel {
        let cross = self.edges.crossings(a, b);
        if cross.is_empty() {
            // inside one island, or over bare fabric from one to another
            return Travel {
                retract: from != to || from.is_none(),
                ..Travel::default()
            };
        }
        if from.is_some()
            && from == to
            && let Some(via) = self.detour(a, b, &cross, width * INSET, max_detour)
        {
            return Travel {
                via,
                ..Travel::default()
            };
        }
        // out of `from` once and into `to` once, over bare fabric
        let part = |c: &Crossing| Some(self.part[c.ring]);
        let bare = from != to
            && cross.len() <= 2
            && cross
                .first()
                .is_none_or(|c| part(c) == from || part(c) == to)
            && cross
                .last()
                .is_none_or(|c| part(c) == to || part(c) == from)
            && (cross.len() < 2 || part(&cross[0]) != part(&cross[1]));
        Travel {
            via: Vec::new(),
            retract: true,
            hop: !bare,
        }
    }

    /// A route from `a` to `b` inside the island, `inset` inside its
    /// outline where it follows it: every stretch of the straight line
    /// that leaves the island (across a hole, or a bay of the outline) is
    /// replaced by the shorter way around that ring. None when the
    /// crossings do not pair up, when a leg of the route would cross an
    /// outline, or when the route is longer than `max_detour`. The route
    /// then goes straight from each point to the farthest one it sees.
    fn detour(
        &self,
        a: DVec2,
        b: DVec2,
        cross: &[Crossing],
        inset: f64,
        max_detour: f64,
    ) -> Option<Vec<DVec2>> {
        if !cross.len().is_multiple_of(2) {
            return None;
        }
        let mut via = Vec::new();
        for pair in cross.chunks(2) {
            let (p, q) = (pair[0], pair[1]);
            if p.ring != q.ring {
                return None;
            }
            via.extend(self.around(p, q, inset));
        }
        let mut pts = vec![a];
        pts.extend(via);
        pts.push(b);
        if pts.windows(2).any(|w| self.crosses(w[0], w[1])) {
            return None;
        }
        // each point passed straight on to the farthest it sees
        let mut kept = Vec::new();
        let mut i = 0;
        let mut length = 0.0;
        while i + 1 < pts.len() {
            let mut j = i + 1;
            while j + 1 < pts.len() && !self.crosses(pts[i], pts[j + 1]) {
                j += 1;
            }
            length += pts[i].distance(pts[j]);
            if j + 1 < pts.len() {
                kept.push(pts[j]);
            }
            i = j;
        }
        (length <= max_detour).then_some(kept)
    }

    /// The shorter way along a ring from crossing `p` to crossing `q`,
    /// each point moved `inset` into the island.
    fn around(&self, p: Crossing, q: Crossing, inset: f64) -> Vec<DVec2> {
        let r = self.edges.ring(p.ring);
        let n = r.len();
        let inward = self.inward_sign(p.ring);
        let normal = |i: usize| {
            let e = r[(i + 1) % n] - r[i];
            e.perp().normalize_or_zero() * inward
        };
        // a vertex moved in along the bisector of its two edges' normals
        let vertex_in = |i: usize| {
            let (m0, m1) = (normal((i + n - 1) % n), normal(i));
            let m = (m0 + m1).normalize_or_zero();
            let c = m.dot(m1).max(0.5);
            r[i] + m * (inset / c)
        };
        let forward: Vec<usize> = {
            let mut v = Vec::new();
            let mut i = (p.edge + 1) % n;
            while v.len() <= n && i != (q.edge + 1) % n {
                v.push(i);
                i = (i + 1) % n;
            }
            v
        };
        let backward: Vec<usize> = {
            let mut v = Vec::new();
            let mut i = p.edge;
            while v.len() <= n && i != q.edge {
                v.push(i);
                i = (i + n - 1) % n;
            }
            v
        };
        let length = |idx: &[usize]| {
            let mut pts = vec![p.at];
            pts.extend(idx.iter().map(|&i| r[i]));
            pts.push(q.at);
            super::polyline_length(&pts)
        };
        let way = if p.edge == q.edge {
            Vec::new()
        } else if length(&forward) <= length(&backward) {
            forward
        } else {
            backward
        };
        let mut out = vec![p.at + normal(p.edge) * inset];
        out.extend(way.into_iter().map(vertex_in));
        out.push(q.at + normal(q.edge) * inset);
        out
    }

    /// +1 when the island lies left of the ring's direction, −1 when right.
    fn inward_sign(&self, ring: usize) -> f64 {
        let r = self.edges.ring(ring);
        let area2: f64 = (0..r.len())
            .map(|i| r[i].perp_dot(r[(i + 1) % r.len()]))
            .sum();
        match (self.outer[ring], area2 > 0.0) {
            (true, true) | (false, false) => 1.0,
            _ => -1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::poly::ring_from_mm;

    /// A ring island: a 20 mm square with a 12 mm square hole.
    fn ring_island() -> Vec<Polygon> {
        let sq = |c: f64, h: f64| {
            ring_from_mm(&[
                DVec2::new(c - h, c - h),
                DVec2::new(c + h, c - h),
                DVec2::new(c + h, c + h),
                DVec2::new(c - h, c + h),
            ])
        };
        let mut hole = sq(10.0, 6.0);
        hole.reverse();
        vec![Polygon {
            outer: sq(10.0, 10.0),
            holes: vec![hole],
        }]
    }

    #[test]
    fn a_travel_across_a_ring_goes_around_inside_it_and_does_not_hop() {
        let region = ring_island();
        let o = Outlines::new(&region, 2.0);
        // from the left side of the ring to the right, across the hole
        let (a, b) = (DVec2::new(2.0, 10.0), DVec2::new(18.0, 10.0));
        let t = o.travel(a, b, Some(0), Some(0), 0.45, 40.0);
        assert!(!t.retract && !t.hop, "{t:?}");
        assert!(!t.via.is_empty());
        // every leg stays inside the ring: between the hole and the outer
        let mut at = a;
        for &w in t.via.iter().chain(std::iter::once(&b)) {
            assert!(!o.crosses(at, w), "{at} → {w}");
            at = w;
        }
        for w in &t.via {
            let inside = region[0].contains(crate::units::IPoint::from_mm(*w));
            assert!(inside, "{w}");
        }
        // past the hole's two near corners, each seen straight from its
        // end: 2 · √(2.2² + 6.2²) + 12.4 = 25.56 mm, the corners pulled
        // 0.225 mm · √2 into the ring (around the whole hole is 48 mm)
        assert_eq!(t.via.len(), 2, "{:?}", t.via);
        let length: f64 = std::iter::once(a)
            .chain(t.via.iter().copied())
            .chain(std::iter::once(b))
            .collect::<Vec<_>>()
            .windows(2)
            .map(|w| w[0].distance(w[1]))
            .sum();
        assert!((24.0..26.0).contains(&length), "{length}");
        // with no detour allowed, the same travel retracts and hops
        let t = o.travel(a, b, Some(0), Some(0), 0.45, 0.0);
        assert!(t.retract && t.hop);
    }

    #[test]
    fn a_travel_to_another_island_over_bare_fabric_retracts_but_does_not_hop() {
        let sq = |x: f64| crate::geom::poly::rect_mm(x, 0.0, 4.0, 4.0);
        let region = vec![sq(0.0), sq(10.0), sq(20.0)];
        let o = Outlines::new(&region, 2.0);
        let t = o.travel(
            DVec2::new(2.0, 2.0),
            DVec2::new(12.0, 2.0),
            Some(0),
            Some(1),
            0.45,
            40.0,
        );
        assert!(t.retract && !t.hop && t.via.is_empty(), "{t:?}");
        // across the middle island to the far one: over printed beads
        let t = o.travel(
            DVec2::new(2.0, 2.0),
            DVec2::new(22.0, 2.0),
            Some(0),
            Some(2),
            0.45,
            40.0,
        );
        assert!(t.retract && t.hop, "{t:?}");
        // inside one island: nothing
        let t = o.travel(
            DVec2::new(1.0, 1.0),
            DVec2::new(3.0, 3.0),
            Some(0),
            Some(0),
            0.45,
            40.0,
        );
        assert_eq!(t, Travel::default());
    }
}
