//! Isohedral tilings (`tiling.kind = "isohedral"`): every tile is a copy
//! of one prototile, and every tile sits in the tiling as every other
//! does. Kaplan's classification numbers them IH1 to IH93; 81 of them are
//! tilings a designer can draw (the rest need a tile with a symmetry of
//! its own). The tables (each type's tile corners, edge kinds, aspects and
//! translations, as affine functions of its free parameters) come from
//! the `tactile` crate, a port of Kaplan's Tactile.
//!
//! A type's tile has straight edges between its corners until `curve`
//! bends them. Each edge is bent as its kind allows, so that neighbours
//! still fit:
//!
//! - J: any curve (an arch leaning to one end);
//! - U: a curve symmetric about the edge's middle (two equal arches);
//! - S: a curve symmetric under a half turn about its middle (a wave);
//! - I: straight (symmetric both ways, so it cannot bend).
//!
//! The prototype is the tile at edge 1 (the mean length between its
//! corners is 1), its centre, the point deepest inside it, at the origin.
//! The motif's own origin goes to each tile's centre, turned and mirrored
//! with the tile's aspect: a motif drawn about (0, 0) sits in the middle
//! of every tile, and the `tile` primitive lies on its tile exactly.

use glam::{DAffine2, DMat2, DVec2};

use super::poly::BBox;

/// What an edge's symmetry lets it be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    J,
    U,
    S,
    I,
}

impl EdgeKind {
    pub fn name(self) -> &'static str {
        match self {
            EdgeKind::J => "J",
            EdgeKind::U => "U",
            EdgeKind::S => "S",
            EdgeKind::I => "I",
        }
    }
}

/// Tactile's numbers of the 81 types that can be drawn, in order.
pub fn types() -> &'static [usize] {
    &tactile::data::TILING_TYPES
}

/// The edge of the tiles a `tile` primitive paints when `edge` is not
/// set, mm.
pub const TILE_EDGE: f64 = 12.0;

/// The largest `curve`: how far an edge bends, as a share of its length.
pub const MAX_CURVE: f64 = 0.4;

/// The largest size of a type's parameter (Tactile's own lie within 0
/// to 1; the tile soon crosses itself beyond).
pub const MAX_PARAMETER: f64 = 4.0;

/// Points along each bent edge (or each half of a U or S edge).
const STEPS: usize = 8;

/// One isohedral type with its parameters and bend, at edge 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Prototile {
    /// Tactile's number, IH1 to IH93.
    pub ty: usize,
    pub parameters: Vec<f64>,
    /// The outline, anticlockwise, the centre at the origin.
    pub outline: Vec<DVec2>,
    /// The tile's corners (its outline's vertices between edges) in the
    /// order the outline passes them.
    pub corners: Vec<DVec2>,
    /// Each edge's kind, from corner k to corner k + 1.
    pub edges: Vec<EdgeKind>,
    /// Each aspect's map from the prototype to the plane.
    pub aspects: Vec<DAffine2>,
    /// The translations that repeat the aspects.
    pub t1: DVec2,
    pub t2: DVec2,
}

fn affine(m: &[f64; 9]) -> DAffine2 {
    // glam's column order: x axis, y axis, translation
    DAffine2::from_cols(
        DVec2::new(m[0], m[1]),
        DVec2::new(m[3], m[4]),
        DVec2::new(m[6], m[7]),
    )
}

fn edge_kind(s: tactile::EdgeShape) -> EdgeKind {
    match s {
        tactile::EdgeShape::J => EdgeKind::J,
        tactile::EdgeShape::U => EdgeKind::U,
        tactile::EdgeShape::S => EdgeKind::S,
        tactile::EdgeShape::I => EdgeKind::I,
    }
}

/// The bent edge (or half edge) in its own frame, from (0, 0) to (1, 0).
fn canonical(kind: EdgeKind, curve: f64) -> Vec<DVec2> {
    if kind == EdgeKind::I || curve == 0.0 {
        return vec![DVec2::ZERO, DVec2::X];
    }
    (0..=STEPS)
        .map(|i| {
            let x = i as f64 / STEPS as f64;
            let arch = (std::f64::consts::PI * x).sin();
            // a J edge leans towards its start; the halves of U and S
            // edges are arches that their symmetry repeats
            let y = match kind {
                EdgeKind::J => curve * arch * (1.4 - x),
                _ => curve * arch,
            };
            DVec2::new(x, y)
        })
        .collect()
}

/// Type `ty`'s tables at Tactile's parameters, and those parameters
/// (all six slots; the type uses the first `num_params`).
fn table(ty: usize) -> Option<(tactile::IsohedralTiling, [f64; 6])> {
    let index = types().iter().position(|&t| t == ty)?;
    let t = tactile::IsohedralTiling::new(tactile::get_tiling_type(index));
    let mut p = [0.0; 6];
    t.parameters(&mut p);
    Some((t, p))
}

/// The free parameters a type has, and Tactile's defaults for them.
pub fn defaults(ty: usize) -> Option<Vec<f64>> {
    let (t, p) = table(ty)?;
    Some(p[..t.num_params()].to_vec())
}

impl Prototile {
    /// Type `ty` with `parameters` (its defaults when `None`) and its
    /// edges bent by `curve`. Errors say what is wrong, in words.
    pub fn new(ty: usize, parameters: Option<&[f64]>, curve: f64) -> Result<Prototile, String> {
        let Some((mut t, mut p)) = table(ty) else {
            return Err(format!("IH{ty} is not one of the 81 isohedral types"));
        };
        let n = t.num_params();
        if let Some(given) = parameters {
            if given.len() != n {
                return Err(format!(
                    "IH{ty} has {n} parameter{}, and {} {} given",
                    if n == 1 { "" } else { "s" },
                    given.len(),
                    if given.len() == 1 { "was" } else { "were" }
                ));
            }
            p[..n].copy_from_slice(given);
            t.set_parameters(&p);
        }
        // the outline through Tactile's parts: whole J and I edges, and
        // each half of a U or S edge, each run the way its tile needs
        let mut raw: Vec<DVec2> = Vec::new();
        let mut starts: Vec<usize> = Vec::new();
        for part in t.parts() {
            if !part.second() {
                starts.push(raw.len());
            }
            let m = affine(&part.transform().to_cols_array());
            let mut c: Vec<DVec2> = canonical(edge_kind(part.shape()), curve)
                .iter()
                .map(|q| m.transform_point2(*q))
                .collect();
            if part.reversed() {
                c.reverse();
            }
            // each part starts where the last one ended
            c.pop();
            raw.extend(c);
        }
        let mut edges: Vec<EdgeKind> = t.shapes().map(|s| edge_kind(s.shape())).collect();
        let mut corners: Vec<DVec2> = starts.iter().map(|&i| raw[i]).collect();
        let area = super::outline::signed_area(&raw);
        if !area.is_finite() || area.abs() < super::tol::SAME {
            return Err(format!("IH{ty}'s tile has no area at these parameters"));
        }
        let mut aspects: Vec<DAffine2> = (0..t.num_aspects())
            .map(|k| affine(&t.aspect_transform(k).to_cols_array()))
            .collect();
        if area < 0.0 {
            // anticlockwise, so that its holes and walls face the right way
            raw.reverse();
            corners.reverse();
            corners.rotate_right(1);
            edges.reverse();
        }
        if !simple(&raw) {
            return Err(format!("IH{ty}'s tile crosses itself at these parameters"));
        }
        let unit = (0..corners.len())
            .map(|k| (corners[(k + 1) % corners.len()] - corners[k]).length())
            .sum::<f64>()
            / corners.len() as f64;
        let centre = super::outline::deepest_point(&raw, 24);
        let to_unit = |q: DVec2| (q - centre) / unit;
        // an aspect at edge 1, about the centre: x ↦ A(c + x u)/u
        for a in &mut aspects {
            let lin = a.matrix2;
            *a = DAffine2 {
                matrix2: lin,
                translation: (lin * centre + a.translation) / unit,
            };
        }
        Ok(Prototile {
            ty,
            parameters: p[..n].to_vec(),
            outline: raw.into_iter().map(to_unit).collect(),
            corners: corners.into_iter().map(to_unit).collect(),
            edges,
            aspects,
            t1: DVec2::new(t.t1().x, t.t1().y) / unit,
            t2: DVec2::new(t.t2().x, t.t2().y) / unit,
        })
    }

    /// The tile's area at edge 1.
    pub fn area(&self) -> f64 {
        super::outline::signed_area(&self.outline).abs()
    }

    /// How far the outline reaches from the centre, at edge 1.
    pub fn radius(&self) -> f64 {
        self.outline.iter().map(|q| q.length()).fold(0.0, f64::max)
    }

    /// The tiles at `edge` mm whose centres lie within the tile's reach
    /// of `cover`, the tiling's origin at `centre`: every tile that meets
    /// it, as its aspect and the rigid motion from the prototype's frame
    /// (in mm) to the plane. In a fixed order: by row, column and aspect.
    pub fn frames(&self, edge: f64, centre: DVec2, cover: &BBox) -> Vec<(usize, DAffine2)> {
        let r = self.radius() * edge;
        let lo = cover.min - DVec2::splat(r);
        let hi = cover.max + DVec2::splat(r);
        let basis = DMat2::from_cols(self.t1 * edge, self.t2 * edge);
        let inv = basis.inverse();
        // every aspect's centre, then the lattice steps that bring one
        // into the box
        let offsets: Vec<DVec2> = self.aspects.iter().map(|a| a.translation * edge).collect();
        let mut ilo = DVec2::splat(f64::INFINITY);
        let mut ihi = DVec2::splat(f64::NEG_INFINITY);
        for o in &offsets {
            for c in [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)] {
                let f = inv * (c - centre - *o);
                ilo = ilo.min(f);
                ihi = ihi.max(f);
            }
        }
        let (ilo, ihi) = (ilo.floor(), ihi.ceil());
        let mut out = Vec::new();
        for j in ilo.y as i64..=ihi.y as i64 {
            for i in ilo.x as i64..=ihi.x as i64 {
                let step = basis * DVec2::new(i as f64, j as f64);
                for (k, a) in self.aspects.iter().enumerate() {
                    let at = centre + offsets[k] + step;
                    if at.x < lo.x || at.y < lo.y || at.x > hi.x || at.y > hi.y {
                        continue;
                    }
                    let m = DAffine2 {
                        matrix2: a.matrix2,
                        translation: at,
                    };
                    out.push((k, m));
                }
            }
        }
        out
    }
}

/// Whether a ring crosses itself nowhere (no two edges that are not
/// neighbours meet). Quadratic, for a prototile's few dozen points.
fn simple(ring: &[DVec2]) -> bool {
    let n = ring.len();
    let cross = |a: DVec2, b: DVec2, c: DVec2, d: DVec2| {
        let o = |p: DVec2, q: DVec2, r: DVec2| (q - p).perp_dot(r - p);
        let (d1, d2) = (o(a, b, c), o(a, b, d));
        let (d3, d4) = (o(c, d, a), o(c, d, b));
        d1 * d2 <= 0.0 && d3 * d4 <= 0.0
    };
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            if cross(ring[i], ring[(i + 1) % n], ring[j], ring[(j + 1) % n]) {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_type_builds_with_its_defaults_and_its_aspects_are_rigid() {
        assert_eq!(types().len(), 81);
        for &ty in types() {
            for curve in [0.0, 0.15] {
                let p = match Prototile::new(ty, None, curve) {
                    Ok(p) => p,
                    // a short edge bent far enough can cross the tile's
                    // own outline; straight edges never do at the defaults
                    Err(e) if curve > 0.0 && e.contains("crosses itself") => continue,
                    Err(e) => panic!("{e}"),
                };
                assert!(
                    crate::geom::outline::signed_area(&p.outline) > 0.0,
                    "IH{ty}"
                );
                for a in &p.aspects {
                    let m = a.matrix2;
                    let d = m.transpose() * m;
                    assert!(
                        (d - DMat2::IDENTITY).abs_diff_eq(DMat2::ZERO, 1e-9),
                        "IH{ty}"
                    );
                }
                // the aspects fill a cell of the lattice: their areas add
                // up to the cell's
                let cell = p.t1.perp_dot(p.t2).abs();
                let tiles = p.area() * p.aspects.len() as f64;
                assert!((cell - tiles).abs() < 1e-6 * cell, "IH{ty}: {cell} {tiles}");
                // the mean side is 1
                let n = p.corners.len();
                let mean = (0..n)
                    .map(|k| (p.corners[(k + 1) % n] - p.corners[k]).length())
                    .sum::<f64>()
                    / n as f64;
                assert!((mean - 1.0).abs() < 1e-9, "IH{ty}");
            }
        }
    }

    /// IH1 with a corner pulled across the tile (its third parameter at
    /// −2, against Tactile's 0.143).
    const PULLED: (usize, [f64; 4]) = (1, [0.12239750492, 0.5, -2.0, 0.625]);

    #[test]
    fn wrong_types_and_parameter_counts_are_refused() {
        assert!(Prototile::new(19, None, 0.0).is_err());
        assert!(Prototile::new(94, None, 0.0).is_err());
        let e = Prototile::new(41, Some(&[0.2]), 0.0).unwrap_err();
        assert!(e.contains("2 parameters"), "{e}");
        // a corner pulled through the opposite side
        let e = Prototile::new(PULLED.0, Some(&PULLED.1), 0.0).unwrap_err();
        assert!(e.contains("crosses itself"), "{e}");
        // edges bent too far
        let e = Prototile::new(41, None, 1.5).unwrap_err();
        assert!(e.contains("crosses itself"), "{e}");
    }
}
