//! Aperiodic tilings (section 2.1's other kind): a patch of tiles grown
//! by substitution until it covers the fabric, then trimmed as a lattice
//! is.
//!
//! - [`penrose`]: Penrose's P3, thick and thin rhombs, from Robinson
//!   triangles halved again and again;
//! - [`hat`]: the hat monotile and its mirror image, from the H, T, P, F
//!   metatiles of Smith, Myers, Kaplan and Goodman-Strauss (2023).
//!
//! Each tile is a *prototype* (its outline at edge 1 in its own frame,
//! the motif's centre at the origin) moved by a rigid motion: a turn, a
//! mirror for reflected hats, and a place. The motif is laid in that
//! frame, so it turns with its tile.

pub mod hat;
pub mod penrose;

use glam::{DAffine2, DVec2};

use crate::geom::clip;
use crate::geom::poly::{BBox, Polygon};
use crate::pattern::sections::{TileLabel, TilingKind};
use crate::units::IPoint;

/// One tile of a patch: its label and its frame, in mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    pub label: TileLabel,
    /// Where the motif's centre goes.
    pub at: DVec2,
    /// Degrees, anticlockwise, after any mirror.
    pub turn: f64,
    /// Mirrored across the frame's y axis first (reflected hats).
    pub mirrored: bool,
    /// An isohedral tile's aspect (0 for any other).
    pub aspect: usize,
}

impl Piece {
    /// The map from the prototype's frame, at `edge` mm, to the fabric.
    pub fn frame(&self, edge: f64) -> DAffine2 {
        super::placing(self.at, self.turn, edge, self.mirrored)
    }

    /// The tile's outline on the fabric at `edge` mm, anticlockwise.
    pub fn outline(&self, edge: f64) -> Vec<DVec2> {
        self.outline_of(prototype(self.label), edge)
    }

    /// The outline of `proto`, a prototype at edge 1, as this tile at
    /// `edge` mm, anticlockwise.
    pub fn outline_of(&self, proto: &[DVec2], edge: f64) -> Vec<DVec2> {
        let m = self.frame(edge);
        let mut v: Vec<DVec2> = proto.iter().map(|p| m.transform_point2(*p)).collect();
        if self.mirrored {
            v.reverse();
        }
        v
    }

    /// A piece from a similarity `m` of the prototype's frame (at any
    /// scale): its place, turn and mirror.
    pub(crate) fn from_map(label: TileLabel, m: &DAffine2) -> Piece {
        let l = m.matrix2;
        let mirrored = l.determinant() < 0.0;
        // undo the mirror: R(θ)·S·diag(−1, 1)·diag(−1, 1) = R(θ)·S
        let x = if mirrored { -l.x_axis } else { l.x_axis };
        Piece {
            label,
            at: m.translation,
            turn: x.y.atan2(x.x).to_degrees(),
            mirrored,
            aspect: 0,
        }
    }
}

/// A prototype's outline at edge 1, anticlockwise, the motif's centre at
/// the origin.
pub fn prototype(label: TileLabel) -> &'static [DVec2] {
    match label {
        TileLabel::Thick => penrose::THICK.get_or_init(|| penrose::rhomb(36.0)),
        TileLabel::Thin => penrose::THIN.get_or_init(|| penrose::rhomb(18.0)),
        TileLabel::Hat | TileLabel::HatReflected => hat::prototype(),
        // an isohedral tile's prototype is its type's, not a label's
        TileLabel::Tile => &[],
    }
}

/// Each label of an aperiodic kind with its prototype.
pub fn prototypes(kind: TilingKind) -> Vec<(TileLabel, &'static [DVec2])> {
    kind.labels().iter().map(|l| (*l, prototype(*l))).collect()
}

/// A prototype's area at edge 1, mm².
pub fn area(label: TileLabel) -> f64 {
    crate::geom::outline::signed_area(prototype(label)).abs()
}

/// The mean area of a tile at edge 1, weighted by how often each label
/// comes in a large patch: thick to thin as φ to 1; hats to reflected
/// hats as one to one, in area.
pub fn mean_area(kind: TilingKind) -> f64 {
    let phi = penrose::PHI;
    match kind {
        TilingKind::Penrose => (phi * area(TileLabel::Thick) + area(TileLabel::Thin)) / (phi + 1.0),
        _ => area(TileLabel::Hat),
    }
}

/// The patch of `kind` at `edge` mm, centred on `centre`, whose tiles
/// cover `cover`: every tile that meets it (and some more about it).
pub fn patch(kind: TilingKind, edge: f64, centre: DVec2, cover: &BBox) -> Vec<Piece> {
    match kind {
        TilingKind::Penrose => penrose::patch(edge, centre, cover),
        TilingKind::Hat => hat::patch(edge, centre, cover),
        TilingKind::Lattice | TilingKind::Isohedral => Vec::new(),
    }
}

/// How far from `centre` the farthest corner of `cover` lies: the radius
/// a patch grown about it must reach.
fn reach(centre: DVec2, cover: &BBox) -> f64 {
    cover
        .corners()
        .iter()
        .map(|c| (*c - centre).length())
        .fold(0.0, f64::max)
}

/// The shortest edge, to 0.01 mm, at which the motif's outline about
/// its tile's centre (mm) as each label's tiles hold it, `shape(label)`,
/// grown by half the gap fits inside that label's prototype (`protos`, at
/// edge 1): so the motifs of neighbouring tiles stay the gap apart.
pub fn fitting_edge(
    protos: &[(TileLabel, &[DVec2])],
    shape: &dyn Fn(TileLabel) -> Vec<DVec2>,
    gap: f64,
) -> f64 {
    let each: Vec<(&[DVec2], Vec<DVec2>, Vec<Polygon>)> = protos
        .iter()
        .map(|(l, proto)| {
            let s = shape(*l);
            let grown = clip::nest(clip::offset_polygon(&s, gap * 0.5));
            (*proto, s, grown)
        })
        .collect();
    let fits = |e: f64| {
        each.iter().all(|(proto, _, grown)| {
            let tile = Polygon {
                outer: proto.iter().map(|p| IPoint::from_mm(*p * e)).collect(),
                holes: Vec::new(),
            };
            clip::area_outside(grown, std::slice::from_ref(&tile)) <= crate::geom::tol::NO_AREA_MM2
        })
    };
    let reach = each
        .iter()
        .flat_map(|(_, s, _)| s.iter().map(|p| p.length()))
        .fold(0.0, f64::max)
        + gap;
    let (mut lo, mut hi) = (0.0f64, reach.max(0.1));
    let mut tries = 0;
    while !fits(hi) && tries < 40 {
        lo = hi;
        hi *= 2.0;
        tries += 1;
    }
    while hi - lo > 0.005 {
        let mid = 0.5 * (lo + hi);
        if fits(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (hi * 100.0).ceil() / 100.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_piece_maps_its_prototype_as_its_frame_says() {
        for mirrored in [false, true] {
            let m = DAffine2::from_translation(DVec2::new(3.0, -2.0))
                * DAffine2::from_angle(0.7)
                * DAffine2::from_scale(DVec2::new(if mirrored { -2.0 } else { 2.0 }, 2.0));
            let p = Piece::from_map(TileLabel::Hat, &m);
            assert_eq!(p.mirrored, mirrored);
            assert!((p.turn - 0.7f64.to_degrees()).abs() < 1e-9);
            let f = p.frame(2.0);
            for q in [DVec2::new(1.0, 0.5), DVec2::new(-2.0, 3.0)] {
                assert!((f.transform_point2(q) - m.transform_point2(q)).length() < 1e-9);
            }
        }
    }

    #[test]
    fn the_fitting_edge_holds_a_disc_in_the_thin_rhomb() {
        // a thin rhomb of edge e holds a disc of radius e·sin 36°/2 about
        // its centre, the thick one e·sin 72°/2: so a 1 mm disc grown by
        // half a 1 mm gap needs e = 2 · 1.5 / sin 36° in the thin one
        let disc: Vec<DVec2> = (0..256)
            .map(|k| DVec2::from_angle(k as f64 * std::f64::consts::TAU / 256.0))
            .collect();
        let e = fitting_edge(&prototypes(TilingKind::Penrose), &|_| disc.clone(), 1.0);
        let hand = 3.0 / 36f64.to_radians().sin();
        assert!((e - hand).abs() < 0.03, "{e} against {hand}");
        // a disc half as wide in the thin rhombs: the thick one decides,
        // 2 · 1.5 / sin 72° against the thin one's 2 · 1 / sin 36°
        let smaller = |l: TileLabel| {
            let f = if l == TileLabel::Thin { 0.5 } else { 1.0 };
            disc.iter().map(|p| *p * f).collect()
        };
        let e = fitting_edge(&prototypes(TilingKind::Penrose), &smaller, 1.0);
        let hand = (3.0 / 72f64.to_radians().sin()).max(2.0 / 36f64.to_radians().sin());
        assert!((e - hand).abs() < 0.03, "{e} against {hand}");
    }
}
