//! How well a layer's beads fill its region: over-fill, voids and volume.
//!
//! A bead's footprint is its path widened by its spacing width (the width
//! it fills in Slic3r's flow model, `w − h·(1 − π/4)` for an extrusion
//! width w), with round ends and joins; a segment whose ends differ in
//! width is as wide as their mean all along, as its E prints it. Then, for
//! the layer's region R:
//!
//! - **over-fill**: the footprint area laid on other beads, Σ area(Fᵢ) −
//!   area(∪ Fᵢ), each path's own footprint counted once;
//! - **voids**: the part of R that no footprint covers;
//! - **outside**: footprint area outside R;
//! - **volume**: the plastic deposited over area(R) × h.
//!
//! The same measure serves tessera's own paths and G-code read back from
//! any slicer ([`Bead`]), so the two can be compared on the same mesh.

use glam::DVec2;

use crate::geom::clip::{self, Join};
use crate::geom::poly::{Polygon, Ring};
use crate::units::IPoint;

/// One bead to measure: its points and the spacing width at each, mm.
#[derive(Clone, Debug, PartialEq)]
pub struct Bead {
    pub pts: Vec<DVec2>,
    pub feet: Vec<f64>,
}

/// The measures of one layer, areas in mm², volume as a ratio.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Fit {
    pub region: f64,
    /// Σ of the beads' footprints.
    pub beads: f64,
    pub overfill: f64,
    pub voids: f64,
    pub outside: f64,
    /// mm³ deposited (Σ length × spacing width × h, times any flow over 1).
    pub deposited: f64,
    /// mm³ the region would hold, area × h.
    pub capacity: f64,
}

impl Fit {
    /// The sum of several layers' measures.
    pub fn add(&mut self, o: &Fit) {
        self.region += o.region;
        self.beads += o.beads;
        self.overfill += o.overfill;
        self.voids += o.voids;
        self.outside += o.outside;
        self.deposited += o.deposited;
        self.capacity += o.capacity;
    }
    /// Over-fill as a fraction of the region.
    pub fn overfill_ratio(&self) -> f64 {
        ratio(self.overfill, self.region)
    }
    pub fn void_ratio(&self) -> f64 {
        ratio(self.voids, self.region)
    }
    /// Deposited over capacity.
    pub fn volume_ratio(&self) -> f64 {
        ratio(self.deposited, self.capacity)
    }
}

fn ratio(a: f64, b: f64) -> f64 {
    if b > 0.0 { a / b } else { 0.0 }
}

/// A disc-swept footprint of a segment whose half widths are `ra` and `rb`
/// at its ends: the hull of the two end circles (a capsule when equal).
fn capsule(a: DVec2, ra: f64, b: DVec2, rb: f64) -> Ring {
    const N: usize = 24;
    let mut pts = Vec::with_capacity(2 * N);
    for (c, r) in [(a, ra), (b, rb)] {
        for k in 0..N {
            let t = k as f64 * std::f64::consts::TAU / N as f64;
            // circumscribed, so the polygon holds the whole circle's width
            let rr = r / (std::f64::consts::PI / N as f64).cos();
            pts.push(c + DVec2::from_angle(t) * rr);
        }
    }
    let hull = crate::geom::outline::convex_hull(pts);
    hull.iter().map(|p| IPoint::from_mm(*p)).collect()
}

/// The footprint of one bead, as rings (union them for its area).
pub fn footprint(b: &Bead) -> Vec<Ring> {
    let n = b.pts.len();
    if n < 2 {
        return Vec::new();
    }
    let uniform = b.feet.iter().all(|f| (f - b.feet[0]).abs() < 1e-9);
    if uniform {
        return clip::stroke(&b.pts, false, b.feet[0], Join::Round);
    }
    // each segment as the G-code prints it: at the mean of its ends'
    // widths all along
    (1..n)
        .filter(|&k| b.pts[k] != b.pts[k - 1])
        .map(|k| {
            let r = (b.feet[k - 1] + b.feet[k]) * 0.25;
            capsule(b.pts[k - 1], r, b.pts[k], r)
        })
        .collect()
}

/// Measure beads laid `h` mm high over `region`; `flow` scales the
/// deposited volume (a fabric layer's extra flow).
pub fn fit(region: &[Polygon], beads: &[Bead], h: f64, flow: f64) -> Fit {
    let region_area: f64 = region.iter().map(Polygon::area_mm2).sum();
    let mut all: Vec<Ring> = Vec::new();
    let mut sum = 0.0;
    let mut deposited = 0.0;
    for b in beads {
        let rings = footprint(b);
        let own = clip::union_rings(&rings);
        sum += own.iter().map(Polygon::area_mm2).sum::<f64>();
        for p in own {
            all.push(p.outer);
            all.extend(p.holes);
        }
        for k in 1..b.pts.len() {
            let f = (b.feet[k - 1] + b.feet[k]) * 0.5;
            deposited += b.pts[k].distance(b.pts[k - 1]) * f * h * flow;
        }
    }
    let union = clip::union_rings(&all);
    let union_area: f64 = union.iter().map(Polygon::area_mm2).sum();
    let inside: f64 = clip::intersect(&union, region)
        .iter()
        .map(Polygon::area_mm2)
        .sum();
    Fit {
        region: region_area,
        beads: sum,
        overfill: (sum - union_area).max(0.0),
        voids: (region_area - inside).max(0.0),
        outside: (union_area - inside).max(0.0),
        deposited,
        capacity: region_area * h,
    }
}

/// tessera's paths as beads, for a layer `h` mm high.
pub fn beads_of<'a>(
    paths: impl IntoIterator<Item = &'a super::toolpath::Path>,
    h: f64,
) -> Vec<Bead> {
    let round = super::flow::rounding(h);
    paths
        .into_iter()
        .map(|p| {
            let mut pts = p.pts.clone();
            let mut feet: Vec<f64> = p.widths.iter().map(|w| w - round).collect();
            if p.closed && pts.len() > 2 && pts[0] != pts[pts.len() - 1] {
                pts.push(pts[0]);
                feet.push(feet[0]);
            }
            Bead { pts, feet }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::poly::ring_from_mm;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
        Polygon {
            outer: ring_from_mm(&[
                DVec2::new(x0, y0),
                DVec2::new(x1, y0),
                DVec2::new(x1, y1),
                DVec2::new(x0, y1),
            ]),
            holes: Vec::new(),
        }
    }

    #[test]
    fn two_beads_side_by_side_tile_a_strip() {
        // a 10 × 0.8 mm strip, two beads 0.4 wide along y = 0.2 and 0.6,
        // from x = 0.2 to 9.8: each of the 4 round ends leaves the corners
        // of its 0.2 × 0.4 end empty, 4 × (0.08 − π·0.2²/2) = 0.0687 mm²,
        // and nothing overlaps
        let r = vec![rect(0.0, 0.0, 10.0, 0.8)];
        let b = |y: f64| Bead {
            pts: vec![DVec2::new(0.2, y), DVec2::new(9.8, y)],
            feet: vec![0.4, 0.4],
        };
        let f = fit(&r, &[b(0.2), b(0.6)], 0.2, 1.0);
        assert!((f.region - 8.0).abs() < 1e-6);
        assert!(f.overfill < 2e-3, "{f:?}");
        assert!((f.voids - 0.0687).abs() < 2e-3, "{f:?}");
        assert!(f.outside < 2e-3, "{f:?}");
        // 2 × 9.6 × 0.4 × 0.2 = 1.536 mm³ against 8 × 0.2 = 1.6
        assert!((f.deposited - 1.536).abs() < 1e-9);
        // a third bead on top of the first: it all counts as over-fill
        let g = fit(&r, &[b(0.2), b(0.6), b(0.2)], 0.2, 1.0);
        assert!(
            (g.overfill - (9.6 * 0.4 + std::f64::consts::PI * 0.04)).abs() < 0.01,
            "{g:?}"
        );
    }

    #[test]
    fn a_tapering_bead_fills_a_wedge() {
        // a trapezoid 10 mm long, 0.2 mm wide at x = 0 and 1.0 at x = 10,
        // filled by one bead along its axis from 0.2 to 1.0 wide: no
        // over-fill; outside are the round ends, π·(0.1² + 0.5²)/2 = 0.408
        // mm², and the steps of 50 segments each at its mean width (each
        // side a sawtooth of 0.2 × 0.004 mm: 50 × 2 × 0.0004 = 0.04 mm²,
        // the void the same)
        let poly = Polygon {
            outer: ring_from_mm(&[
                DVec2::new(0.0, -0.1),
                DVec2::new(10.0, -0.5),
                DVec2::new(10.0, 0.5),
                DVec2::new(0.0, 0.1),
            ]),
            holes: Vec::new(),
        };
        let n = 50;
        let pts: Vec<DVec2> = (0..=n)
            .map(|k| DVec2::new(10.0 * k as f64 / n as f64, 0.0))
            .collect();
        let feet: Vec<f64> = pts.iter().map(|p| 0.2 + 0.08 * p.x).collect();
        let f = fit(&[poly], &[Bead { pts, feet }], 0.2, 1.0);
        assert!(f.void_ratio() < 0.01, "{f:?}");
        assert!((f.outside - 0.448).abs() < 0.04, "{f:?}");
        assert!(f.overfill < 1e-3, "{f:?}");
    }
}

/// Each layer's measures from a plan (layers in parallel).
pub fn plan_fits(plan: &super::plan::Plan) -> Vec<Fit> {
    use rayon::prelude::*;
    plan.layers
        .par_iter()
        .map(|l| {
            let beads = beads_of(l.steps.iter().map(|s| &s.path), l.height);
            fit(&l.region, &beads, l.height, l.flow)
        })
        .collect()
}

/// The sum of the layers above the first layer onto the fabric (which is
/// fed more on purpose), from [`plan_fits`].
pub fn above_fabric(plan: &super::plan::Plan, fits: &[Fit]) -> Fit {
    let mut above = Fit::default();
    for i in above_fabric_layers(plan) {
        above.add(&fits[i]);
    }
    above
}

/// The layers the totals above the fabric add up: those after the first
/// layer on the fabric (which is fed more on purpose), none on the fabric.
fn above_fabric_layers(plan: &super::plan::Plan) -> impl Iterator<Item = usize> + '_ {
    let first = plan.pauses.first().map_or(0, |p| p.after_layer + 1);
    (first + 1..plan.layers.len()).filter(|&i| !plan.layers[i].on_fabric)
}

/// The report `tessera slice --report` prints: a row per layer and the
/// total of the layers above the fabric (the first layer onto the fabric
/// is over-fed on purpose, by the material's fabric flow, and is shown
/// apart).
pub fn table(plan: &super::plan::Plan, m: &crate::profile::Material) -> String {
    use std::fmt::Write as _;
    let fits = plan_fits(plan);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "layer       z  region mm²  beads mm²  over-fill   voids  volume  left out mm²"
    );
    let row = |s: &mut String, name: &str, z: Option<f64>, f: &Fit, left: f64| {
        let _ = writeln!(
            s,
            "{name:>5} {:>7} {:>11.1} {:>10.1} {:>9.1} % {:>5.1} % {:>7.3} {:>13.2}",
            z.map_or(String::new(), |z| format!("{z:.2}")),
            f.region,
            f.beads,
            f.overfill_ratio() * 100.0,
            f.void_ratio() * 100.0,
            f.volume_ratio(),
            left
        );
    };
    // numbered from 1, as every screen numbers layers (the G-code's
    // ;LAYER: counts from 0)
    for (i, (l, f)) in plan.layers.iter().zip(&fits).enumerate() {
        row(&mut s, &(i + 1).to_string(), Some(l.z), f, l.left_out);
    }
    let first_after = plan.pauses.first().map(|p| p.after_layer + 1);
    let above = above_fabric(plan, &fits);
    if let Some(k) = first_after.filter(|&k| k < fits.len()) {
        let _ = writeln!(
            s,
            "on the fabric (layer {}, fed × {} on purpose):",
            k + 1,
            m.fabric_layer_flow
        );
        row(&mut s, "", None, &fits[k], plan.layers[k].left_out);
    }
    let _ = writeln!(s, "above the fabric, in total:");
    let left_above: f64 = above_fabric_layers(plan)
        .map(|i| plan.layers[i].left_out)
        .sum();
    row(&mut s, "", None, &above, left_above);
    s.push_str(&resolution_lines(plan));
    s
}

/// How the G-code was simplified, the specks dropped and how the nozzle
/// travels: the last lines of the report.
fn resolution_lines(plan: &super::plan::Plan) -> String {
    let r = &plan.resolution;
    let num = crate::pattern::validate::num;
    let sp = plan.specks();
    let t = plan.travels();
    let most = plan
        .layers
        .iter()
        .enumerate()
        .max_by_key(|(i, l)| (l.specks.count, std::cmp::Reverse(*i)))
        .filter(|(_, l)| l.specks.count > 0)
        .map_or(String::new(), |(i, l)| {
            format!("; the most on layer {} ({})", i + 1, l.specks.count)
        });
    let mut s = format!(
        "paths simplified to within {} mm of the beads' path and {} mm of their width ({} mm² a move), moves under {} mm merged\n",
        num(r.deviation),
        num(r.width),
        num(r.area),
        num(r.min_move),
    );
    s += &format!(
        "specks: {} gap-fill strands dropped, {:.2} mm², under {} mm long or {} mm³{most}\n",
        sp.count,
        sp.area,
        num(r.min_strand),
        num(r.min_strand_volume),
    );
    s += &format!(
        "paths: {}; the travels to them: {} around inside an island, {} retracted, {} hopped\n",
        t.count, t.detours, t.retracted, t.hopped,
    );
    s
}

/// One layer of beads read back from G-code: its nozzle height, its
/// layer height and its beads (on the bed).
#[derive(Clone, Debug, Default)]
pub struct GcodeLayer {
    pub z: f64,
    pub height: f64,
    pub beads: Vec<Bead>,
}

/// The beads of any slicer's G-code, each move's spacing width worked
/// back from its E (Slic3r's flow model: E × filament area = length × h ×
/// spacing). Layers start at `;LAYER_CHANGE` or `;LAYER:` comments, or
/// at a new Z of an extrusion; `;HEIGHT:` gives the layer height where
/// present, else the rise from the layer below. Absolute and relative E,
/// and `G92 E`, are followed, and arcs as chords
/// ([`super::read::follow`]); retractions and travels end a bead.
pub fn read_gcode_beads(src: &str, filament_diameter: f64) -> Vec<GcodeLayer> {
    use super::read::{Event, follow};
    let fil = super::flow::filament_area(filament_diameter);
    let mut layers: Vec<GcodeLayer> = Vec::new();
    let mut height: Option<f64> = None;
    let mut cur: Option<Bead> = None;
    let mut layer_z = f64::NAN;
    let flush = |layers: &mut Vec<GcodeLayer>, cur: &mut Option<Bead>| {
        if let Some(b) = cur.take()
            && b.pts.len() >= 2
            && let Some(l) = layers.last_mut()
        {
            l.beads.push(b);
        }
    };
    follow(src, |ev| match ev {
        Event::Comment(c) => {
            if let Some(v) = c.strip_prefix("HEIGHT:") {
                height = v.trim().parse().ok();
            }
        }
        Event::Move { from, to, de } => {
            let (a, b, nz) = (from.truncate(), to.truncate(), to.z);
            let l = a.distance(b);
            if de > 0.0 && l > 1e-9 {
                if (nz - layer_z).abs() > 1e-6 || layers.is_empty() {
                    flush(&mut layers, &mut cur);
                    let below = layers.last().map_or(0.0, |l| l.z);
                    layer_z = nz;
                    layers.push(GcodeLayer {
                        z: nz,
                        height: height.unwrap_or(nz - below),
                        beads: Vec::new(),
                    });
                }
                let h = layers.last().map_or(0.2, |l| l.height).max(1e-3);
                let foot = de * fil / (l * h);
                let bead = cur.get_or_insert_with(|| Bead {
                    pts: Vec::new(),
                    feet: Vec::new(),
                });
                // every move at its own width: its start repeated (a
                // segment of no length between moves of two widths)
                bead.pts.push(a);
                bead.feet.push(foot);
                bead.pts.push(b);
                bead.feet.push(foot);
            } else if l > 1e-9 || de < 0.0 {
                flush(&mut layers, &mut cur);
            }
        }
        Event::Pause | Event::Text(_) => {}
    });
    flush(&mut layers, &mut cur);
    layers
}
