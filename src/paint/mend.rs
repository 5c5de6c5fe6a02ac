//! Mending the motif region so the design meets the print limits by
//! construction (`[paint] round`): after the union, concave corners are
//! rounded and narrow openings filled by a morphological closing with a
//! disc, convex corners rounded by an opening where the outline needs it,
//! narrow openings widened instead when the pattern asks, and islands too
//! small to anchor dropped.
//!
//! A closing by a disc of radius ρ leaves every concave corner an arc of
//! radius ≥ ρ and fills every opening narrower than 2ρ; an opening by ρ
//! does the same for convex corners and parts narrower than 2ρ. Each can
//! make the other's kind of cusp where its arcs meet, so they alternate,
//! measured after each round by the check's own measures
//! ([`crate::geom::measure`]), until the outline meets the radius and no
//! opening is narrower than the gap, or a few rounds have passed.

use crate::geom::clip;
use crate::geom::measure::{RADIUS_SLACK, narrow_parts, tight_bends};
use crate::geom::poly::Polygon;
use crate::pattern::Pattern;
use crate::pattern::sections::{DEFAULT_ISLAND, Openings, Round, VaryParam};

/// Rounds of closing and opening at the most.
const ROUNDS: usize = 4;

/// The most of its area an opening may take from a region: rounding
/// corners takes slivers; more means whole parts were narrower than the
/// disc.
const MAX_LOSS: f64 = 0.05;

/// The discs are a little larger than the limits, so the arcs they leave
/// (flattened, on the µm grid) still read as meeting them.
const MARGIN: f64 = 1.02;

/// One step of a mend, in the order done: what the SCAD export repeats.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// A closing by a disc of this radius, mm.
    Close(f64),
    /// An opening by a disc of this radius, mm.
    Open(f64),
    /// Narrow openings cut back to this width, mm.
    Widen(f64),
    /// Islands under this area dropped, mm², and how many.
    Drop(f64, usize),
}

/// The limits a region is mended to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// The radius r, mm.
    pub radius: f64,
    /// The gap g, mm.
    pub gap: f64,
    /// The thickness t, mm: a round is kept only if it leaves no more
    /// thin parts than it found.
    pub thickness: f64,
    /// The smallest island, mm².
    pub island: f64,
    pub openings: Openings,
}

impl Limits {
    /// The pattern's `[paint] round` with its print limits, or `None` when
    /// rounding is off.
    pub fn of(p: &Pattern) -> Option<Limits> {
        let radius = match p.paint.round? {
            Round::Auto(_) => p.print.min_radius,
            Round::Mm(r) => r,
        };
        // a tile the variations scale down shrinks its radii, gaps and
        // parts with it: the motif is mended for the smallest
        let s: f64 = p
            .tiling
            .vary
            .iter()
            .filter(|v| v.param == VaryParam::Scale)
            .map(|v| v.range[0].min(v.range[1]))
            .filter(|s| *s > 0.0)
            .product::<f64>()
            .min(1.0);
        Some(Limits {
            radius: radius / s,
            gap: p.print.min_gap / s,
            thickness: p.print.min_thickness / s,
            island: p.print.min_island_area.unwrap_or(DEFAULT_ISLAND) / (s * s),
            openings: p.paint.openings,
        })
    }
}

/// Outlines bending tighter than `r` (within the check's slack).
fn bends_below(polys: &[Polygon], r: f64) -> usize {
    polys
        .iter()
        .flat_map(|p| p.rings())
        .map(|ring| tight_bends(ring, r).len())
        .sum()
}

/// Holes with a part narrower than `g`.
fn narrow_holes(polys: &[Polygon], g: f64) -> Vec<Polygon> {
    polys
        .iter()
        .flat_map(|p| &p.holes)
        .map(|h| Polygon {
            outer: h.iter().rev().copied().collect(),
            holes: Vec::new(),
        })
        .filter(|h| !narrow_parts(std::slice::from_ref(h), g).is_empty())
        .collect()
}

fn closing(polys: &[Polygon], rho: f64) -> Vec<Polygon> {
    clip::offset_polygons(&clip::offset_polygons(polys, rho), -rho)
}

fn opening(polys: &[Polygon], rho: f64) -> Vec<Polygon> {
    clip::offset_polygons(&clip::offset_polygons(polys, -rho), rho)
}

/// Every narrow part of the openings cut back to `width`: the parts of a
/// hole that a disc of that width does not reach, grown by half of it,
/// come out of the material.
fn widen(polys: &[Polygon], width: f64) -> Vec<Polygon> {
    let narrow = narrow_holes(polys, width);
    if narrow.is_empty() {
        return polys.to_vec();
    }
    let reached = opening(&narrow, width * 0.5);
    let thin = clip::difference(&narrow, &reached);
    clip::difference(polys, &clip::offset_polygons(&thin, width * 0.5))
}

/// The openings still narrower than the gap after a round: none after a
/// closing by half the gap, by construction, so only widened openings are
/// measured.
fn narrow_left(polys: &[Polygon], l: &Limits) -> usize {
    match l.openings {
        Openings::Fill => 0,
        Openings::Widen => narrow_holes(polys, l.gap).len(),
    }
}

/// The region mended to the limits, and the steps that made it: the best
/// of a few rounds (the first that meets them, else the one that misses
/// them least).
pub fn mend(polys: &[Polygon], l: &Limits) -> (Vec<Polygon>, Vec<Step>) {
    let r = l.radius * MARGIN;
    // a closing by half the gap fills what is narrower than it; widening
    // leaves openings of at least twice the radius, so their round ends
    // meet it too
    let fill = match l.openings {
        Openings::Fill => (l.gap * 0.5 * MARGIN).max(r),
        Openings::Widen => r,
    };
    let mut x = polys.to_vec();
    let mut steps = Vec::new();
    if l.openings == Openings::Widen {
        let w = l.gap.max(2.0 * l.radius) * MARGIN;
        x = widen(&x, w);
        steps.push(Step::Widen(w));
    }
    let mut best: Option<(usize, Vec<Polygon>, Vec<Step>)> = None;
    for _ in 0..ROUNDS {
        x = closing(&x, fill);
        steps.push(Step::Close(fill));
        let mut bends = bends_below(&x, l.radius);
        if bends > 0 {
            // the convex corners: by a disc a little larger than the
            // radius, or, where that thins the part or takes whole parts
            // away, a hair under it (so a stroke exactly twice as wide
            // survives); kept only where it rounds more than it thins,
            // takes no part away and no more than the corners' slivers
            let thin = |p: &[Polygon]| narrow_parts(p, l.thickness).len();
            let area = |p: &[Polygon]| p.iter().map(Polygon::area_mm2).sum::<f64>();
            let (thins, kept) = (thin(&x), area(&x));
            for d in [r, l.radius * RADIUS_SLACK.max(0.99)] {
                let o = opening(&x, d);
                let after = bends_below(&o, l.radius);
                if after < bends
                    && thin(&o) <= thins
                    && o.len() >= x.len()
                    && area(&o) >= kept * (1.0 - MAX_LOSS)
                {
                    x = o;
                    bends = after;
                    steps.push(Step::Open(d));
                    break;
                }
            }
        }
        let n = x.len();
        x.retain(|p| p.area_mm2() >= l.island);
        if x.len() < n {
            steps.push(Step::Drop(l.island, n - x.len()));
            bends = bends_below(&x, l.radius);
        }
        let m = bends + narrow_left(&x, l);
        if best.as_ref().is_none_or(|(b, _, _)| m < *b) {
            best = Some((m, x.clone(), steps.clone()));
        }
        if m == 0 {
            break;
        }
    }
    best.map(|(_, x, s)| (x, s)).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::shapes::rect;
    use glam::DVec2;

    fn limits(openings: Openings) -> Limits {
        Limits {
            radius: 1.0,
            gap: 1.0,
            thickness: 2.0,
            island: 4.0,
            openings,
        }
    }

    fn area(p: &[Polygon]) -> f64 {
        p.iter().map(Polygon::area_mm2).sum()
    }

    #[test]
    fn a_crossing_of_two_bands_gets_arcs_of_the_radius_in_its_corners() {
        // two 2 mm strokes (round caps) crossing at right angles: four
        // concave corners of 90°, each filled by a closing with an arc of
        // r·1.02 = 1.02 mm, which adds (1 - π/4)·1.02² ≈ 0.2233 mm² each;
        // the caps are round already (re-flattened by the closing, an
        // opening a hair under r may touch them up)
        let band =
            |a: DVec2, b: DVec2| clip::nest(clip::stroke(&[a, b], false, 2.0, clip::Join::Round));
        let cross = clip::union_polygons(
            &[
                band(DVec2::new(-10.0, 0.0), DVec2::new(10.0, 0.0)),
                band(DVec2::new(0.0, -10.0), DVec2::new(0.0, 10.0)),
            ]
            .concat(),
        );
        assert!(bends_below(&cross, 1.0) > 0);
        let (m, steps) = mend(&cross, &limits(Openings::Fill));
        assert_eq!(bends_below(&m, 1.0), 0);
        assert_eq!(steps[0], Step::Close(1.02));
        let added = area(&m) - area(&cross);
        let want = 4.0 * (1.0 - std::f64::consts::FRAC_PI_4) * 1.02 * 1.02;
        assert!((added - want).abs() < 0.05, "{added} against {want}");
    }

    #[test]
    fn an_opening_under_the_gap_fills_or_widens() {
        // a 10 × 10 mm plate with a 0.5 × 6 mm slot
        let mut plate = rect(0.0, 0.0, 10.0, 10.0);
        let slot = rect(4.75, 2.0, 0.5, 6.0);
        plate.holes.push(slot.outer.iter().rev().copied().collect());
        let (filled, steps) = mend(std::slice::from_ref(&plate), &limits(Openings::Fill));
        assert!(filled.iter().all(|p| p.holes.is_empty()));
        // the slot filled, and the plate's four square corners rounded by
        // an opening of 1.02 mm: 100 - 4·(1 - π/4)·1.02² mm²
        assert_eq!(steps, vec![Step::Close(1.02), Step::Open(1.02)]);
        let want = 100.0 - 4.0 * (1.0 - std::f64::consts::FRAC_PI_4) * 1.02 * 1.02;
        assert!((area(&filled) - want).abs() < 0.02, "{}", area(&filled));
        // widened: to 2r (the larger of g and 2r) and a little more, so
        // it is no longer narrower than 2 mm anywhere
        let (wide, steps) = mend(std::slice::from_ref(&plate), &limits(Openings::Widen));
        assert!(matches!(steps[0], Step::Widen(w) if (w - 2.04).abs() < 1e-9));
        assert_eq!(wide.iter().map(|p| p.holes.len()).sum::<usize>(), 1);
        assert!(narrow_holes(&wide, 2.0).is_empty());
        assert!(area(&wide) < 100.0 - 6.0 * 2.0 * 0.9);
    }

    #[test]
    fn islands_under_the_area_are_dropped() {
        let region = [rect(0.0, 0.0, 10.0, 10.0), rect(20.0, 0.0, 1.5, 2.0)];
        let (m, steps) = mend(&region, &limits(Openings::Fill));
        assert_eq!(m.len(), 1);
        assert!(steps.contains(&Step::Drop(4.0, 1)));
    }
}
