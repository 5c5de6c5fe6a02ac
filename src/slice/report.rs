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

use crate::geom::cover;
use crate::geom::poly::Polygon;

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

/// Measure beads laid `h` mm high over `region`; `flow` scales the
/// deposited volume (a fabric layer's extra flow).
///
/// Each segment's footprint is the disc of its spacing width swept along
/// it ([`cover::Sweep`]), and a bead's is the union of its segments', so
/// its round joins and ends are exact and its own overlaps count once.
pub fn fit(region: &[Polygon], beads: &[Bead], h: f64, flow: f64) -> Fit {
    let region_area: f64 = region.iter().map(Polygon::area_mm2).sum();
    let mut sweeps = Vec::new();
    let mut deposited = 0.0;
    for (g, b) in beads.iter().enumerate() {
        let mut own = 0.0;
        for k in 1..b.pts.len() {
            let f = (b.feet[k - 1] + b.feet[k]) * 0.5;
            own += b.pts[k].distance(b.pts[k - 1]) * f * h * flow;
            sweeps.push(cover::Sweep {
                a: b.pts[k - 1],
                b: b.pts[k],
                r: f * 0.5,
                group: g as u32,
            });
        }
        deposited += own;
    }
    let c = cover::cover(&sweeps, region);
    Fit {
        region: region_area,
        beads: c.own,
        overfill: (c.own - c.union).max(0.0),
        voids: (c.region - c.inside).max(0.0),
        outside: (c.union - c.inside).max(0.0),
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
    use crate::geom::poly::{rect_mm, ring_from_mm};

    #[test]
    fn two_beads_side_by_side_tile_a_strip() {
        // a 10 × 0.8 mm strip, two beads 0.4 wide along y = 0.2 and 0.6,
        // from x = 0.2 to 9.8: each of the 4 round ends leaves the corners
        // of its 0.2 × 0.4 end empty, 4 × (0.08 − π·0.2²/2) = 0.0687 mm²,
        // and nothing overlaps
        let r = vec![rect_mm(0.0, 0.0, 10.0, 0.8)];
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
    fn a_bead_printed_either_way_from_any_start_is_measured_as_one() {
        let sq = [(0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (0.0, 3.0)];
        let closed = |start: usize, rev: bool| {
            let mut pts: Vec<DVec2> = (0..4)
                .map(|k| {
                    let (x, y) = sq[(start + k) % 4];
                    DVec2::new(x, y)
                })
                .collect();
            if rev {
                pts.reverse();
            }
            pts.push(pts[0]);
            let feet = pts.iter().map(|p| 0.4 + 0.01 * p.x).collect();
            Bead { pts, feet }
        };
        let mut want = closed(0, false);
        canonical(&mut want);
        for start in 0..4 {
            for rev in [false, true] {
                let mut b = closed(start, rev);
                canonical(&mut b);
                assert_eq!(b, want, "from corner {start}, reversed {rev}");
            }
        }
        let open = |rev: bool| {
            let mut b = Bead {
                pts: vec![DVec2::new(5.0, 1.0), DVec2::new(1.0, 1.0)],
                feet: vec![0.3, 0.5],
            };
            if rev {
                b.pts.reverse();
                b.feet.reverse();
            }
            canonical(&mut b);
            b
        };
        assert_eq!(open(false), open(true));
        assert_eq!(open(true).pts[0], DVec2::new(1.0, 1.0));
        assert_eq!(open(true).feet[0], 0.5);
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

/// Each layer's measures from a plan ([`Tally`]).
pub fn plan_fits(plan: &super::plan::Plan) -> Vec<Fit> {
    let mut t = Tally::default();
    t.add(&plan.layers);
    t.rows.iter().map(|r| r.fit).collect()
}

/// What the report keeps of a layer: its measures and counts, not its
/// paths, so that a print can be measured a batch of layers at a time
/// as it is written.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    pub z: f64,
    pub on_fabric: bool,
    pub left_out: f64,
    pub specks: super::toolpath::Specks,
    pub travels: super::plan::Travels,
    pub fit: Fit,
}

/// The report's rows, layer by layer, added a batch at a time
/// ([`Tally::add`]).
///
/// Layers that lay the same beads over the same region at the same
/// height (a relief's straight sides, the shells many layers share) are
/// measured once: their areas are the same, and their plastic differs
/// only by their flow. Layers are known to be the same by a 128-bit
/// fingerprint of their region, height and beads, the beads taken in an
/// order and form of their own, not the order they print
/// in.
#[derive(Debug, Default)]
pub struct Tally {
    pub rows: Vec<Row>,
    seen: std::collections::HashMap<u128, Fit>,
}

impl Tally {
    /// Measure the next layers of the print, in parallel.
    pub fn add(&mut self, layers: &[super::plan::PlannedLayer]) {
        use rayon::prelude::*;
        let prints: Vec<(u128, Vec<Bead>)> = layers
            .par_iter()
            .map(|l| {
                let mut b = beads_of(l.steps.iter().map(|s| &s.path), l.height);
                b.iter_mut().for_each(canonical);
                b.sort_by(|x, y| {
                    bead_order(x)
                        .partial_cmp(&bead_order(y))
                        .unwrap_or(std::cmp::Ordering::Equal)
                });
                (fingerprint(l, &b), b)
            })
            .collect();
        // the first layer of each new fingerprint, measured
        let mut fresh: Vec<usize> = Vec::new();
        let mut pending: std::collections::HashSet<u128> = Default::default();
        for (i, (k, _)) in prints.iter().enumerate() {
            if !self.seen.contains_key(k) && pending.insert(*k) {
                fresh.push(i);
            }
        }
        let measured: Vec<(u128, Fit)> = fresh
            .par_iter()
            .map(|&i| {
                let l = &layers[i];
                (prints[i].0, fit(&l.region, &prints[i].1, l.height, 1.0))
            })
            .collect();
        self.seen.extend(measured);
        for (l, (k, _)) in layers.iter().zip(&prints) {
            let f = self.seen[k];
            let mut t = super::plan::Travels::default();
            for s in &l.steps {
                t.add(&s.travel);
            }
            self.rows.push(Row {
                z: l.z,
                on_fabric: l.on_fabric,
                left_out: l.left_out,
                specks: l.specks,
                travels: t,
                fit: Fit {
                    deposited: f.deposited * l.flow,
                    ..f
                },
            });
        }
    }
}

/// A 128-bit fingerprint of a layer's region, height and beads (two
/// SipHashes with different keys).
fn fingerprint(l: &super::plan::PlannedLayer, beads: &[Bead]) -> u128 {
    use std::hash::{Hash, Hasher};
    let mut hs = [
        std::hash::DefaultHasher::new(),
        std::hash::DefaultHasher::new(),
    ];
    0x9e37_79b9_7f4a_7c15_u64.hash(&mut hs[1]);
    for h in &mut hs {
        l.height.to_bits().hash(h);
        l.region.len().hash(h);
        for p in l.region.iter() {
            p.outer.hash(h);
            p.holes.hash(h);
        }
        beads.len().hash(h);
        for b in beads {
            b.pts.len().hash(h);
            for (p, f) in b.pts.iter().zip(&b.feet) {
                (p.x.to_bits(), p.y.to_bits(), f.to_bits()).hash(h);
            }
        }
    }
    (u128::from(hs[0].finish()) << 64) | u128::from(hs[1].finish())
}

/// A bead put in a form of its own, whichever way it prints: an open one
/// run from its smaller end, a closed one started at its smallest point
/// and run counter-clockwise. Its footprint is the same.
fn canonical(b: &mut Bead) {
    let n = b.pts.len();
    if n < 3 || b.pts[0] != b.pts[n - 1] {
        if n >= 2 && (b.pts[n - 1].x, b.pts[n - 1].y) < (b.pts[0].x, b.pts[0].y) {
            b.pts.reverse();
            b.feet.reverse();
        }
        return;
    }
    b.pts.pop();
    b.feet.pop();
    let m = n - 1;
    let area2: f64 = (0..m).map(|i| b.pts[i].perp_dot(b.pts[(i + 1) % m])).sum();
    if area2 < 0.0 {
        b.pts.reverse();
        b.feet.reverse();
    }
    let at = (0..m)
        .min_by(|&i, &k| {
            (b.pts[i].x, b.pts[i].y)
                .partial_cmp(&(b.pts[k].x, b.pts[k].y))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(0);
    b.pts.rotate_left(at);
    b.feet.rotate_left(at);
    b.pts.push(b.pts[0]);
    b.feet.push(b.feet[0]);
}

/// A bead's place in the order [`Tally`] measures beads in.
fn bead_order(b: &Bead) -> (f64, f64, usize) {
    let p = b.pts.first().copied().unwrap_or_default();
    (p.x, p.y, b.pts.len())
}

/// The sum of the layers above the first layer onto the fabric (which is
/// fed more on purpose), from [`plan_fits`].
pub fn above_fabric(plan: &super::plan::Plan, fits: &[Fit]) -> Fit {
    let on: Vec<bool> = plan.layers.iter().map(|l| l.on_fabric).collect();
    let mut above = Fit::default();
    for i in above_fabric_layers(&plan.pauses, &on) {
        above.add(&fits[i]);
    }
    above
}

/// The layers the totals above the fabric add up: those after the first
/// layer on the fabric (which is fed more on purpose), none on the fabric.
fn above_fabric_layers<'a>(
    pauses: &[super::plan::Pause],
    on_fabric: &'a [bool],
) -> impl Iterator<Item = usize> + 'a {
    let first = pauses.first().map_or(0, |p| p.after_layer + 1);
    (first + 1..on_fabric.len()).filter(|&i| !on_fabric[i])
}

/// The report `tessera slice --report` prints, from the rows of a
/// [`Tally`] and the plan's pauses and resolution: a row per layer and
/// the total of the layers above the fabric (the first layer onto the
/// fabric is over-fed on purpose, by the material's fabric flow, and is
/// shown apart).
pub fn table(
    t: &Tally,
    pauses: &[super::plan::Pause],
    r: &super::simplify::Resolution,
    m: &crate::profile::Material,
) -> String {
    use std::fmt::Write as _;
    let rows = &t.rows;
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
    for (i, l) in rows.iter().enumerate() {
        row(&mut s, &(i + 1).to_string(), Some(l.z), &l.fit, l.left_out);
    }
    let on: Vec<bool> = rows.iter().map(|l| l.on_fabric).collect();
    let first_after = pauses.first().map(|p| p.after_layer + 1);
    let mut above = Fit::default();
    let mut left_above = 0.0;
    for i in above_fabric_layers(pauses, &on) {
        above.add(&rows[i].fit);
        left_above += rows[i].left_out;
    }
    if let Some(k) = first_after.filter(|&k| k < rows.len()) {
        let _ = writeln!(
            s,
            "on the fabric (layer {}, fed × {} on purpose):",
            k + 1,
            m.fabric_layer_flow
        );
        row(&mut s, "", None, &rows[k].fit, rows[k].left_out);
    }
    let _ = writeln!(s, "above the fabric, in total:");
    row(&mut s, "", None, &above, left_above);
    s.push_str(&resolution_lines(rows, r));
    s
}

/// How the G-code was simplified, the specks dropped and how the nozzle
/// travels: the last lines of the report.
fn resolution_lines(rows: &[Row], r: &super::simplify::Resolution) -> String {
    let num = crate::pattern::validate::num;
    let mut sp = super::toolpath::Specks::default();
    let mut t = super::plan::Travels::default();
    for l in rows {
        sp.add(l.specks);
        t.merge(&l.travels);
    }
    let most = rows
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
            if de > 0.0 && l > crate::geom::tol::SAME_MM {
                if (nz - layer_z).abs() > crate::geom::tol::NO_LENGTH_MM || layers.is_empty() {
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
            } else if l > crate::geom::tol::SAME_MM || de < 0.0 {
                flush(&mut layers, &mut cur);
            }
        }
        Event::Pause | Event::Text(_) => {}
    });
    flush(&mut layers, &mut cur);
    layers
}
