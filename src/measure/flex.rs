//! How much the print stiffens the fabric: a bending estimate by
//! direction from the design's height map, by plain beam theory.
//!
//! - Bare fabric bends with its own rigidity per unit width, D_f (µN·m).
//! - Where the print stands h mm high, the plastic adds its plate
//!   rigidity E h³ / 12 (E in MPa: N·mm per unit width, 1 N·mm = 1000
//!   µN·m): D = D_f + 1000 E h³ / 12. The fabric is taken as bending
//!   about its own axis and the plastic about its own (no bonded-laminate
//!   shift of the neutral axis, which would stiffen the print further).
//! - Bending in a direction θ: the height map is cut into strips along θ,
//!   one a cell wide. A strip bends like springs in series, so 1/D_strip
//!   is the mean of 1/D along it; strips side by side act in parallel, so
//!   D_θ is the mean of D_strip. The ratio D_θ / D_f says how many times
//!   stiffer than bare fabric the print is when bent that way.
//! - Free fold lines: of the straight lines in a direction, one every
//!   [`FOLD_STEP`] mm across the fabric, the share that cross no print.
//! - Lock-up: with the print on the inside of a bend, neighbouring tiles
//!   touch when the gap between them has closed, at a radius of about
//!   pitch × h / gap along each lattice axis; there is no hinge along an
//!   axis that no free fold line crosses.
//!
//! Only the fabric's own area counts: cells of the height map outside it
//! (a circle's corners, a garment piece's surround) are left out.

use glam::DVec2;
use rayon::prelude::*;
use serde::Serialize;

use super::height_map::HeightMap;

/// Directions searched for the softest and the stiffest, degrees apart.
pub const DIRECTION_STEP: f64 = 5.0;

/// mm between two fold lines tried.
pub const FOLD_STEP: f64 = 0.5;

/// The directions reported one by one, degrees from the fabric's x axis.
pub const REPORTED: [f64; 4] = [0.0, 45.0, 90.0, 135.0];

/// The bending estimate of a design.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Flex {
    /// The bare fabric's bending rigidity, µN·m.
    pub fabric_rigidity: f64,
    /// The print's modulus, MPa.
    pub modulus: f64,
    /// D_θ / D_f at 0°, 45°, 90° and 135° ([`REPORTED`]).
    pub ratios: [f64; 4],
    /// D_θ / D_f every [`DIRECTION_STEP`] from 0° to 175°.
    pub by_direction: Vec<[f64; 2]>,
    /// The direction it bends most easily, and its ratio.
    pub softest: [f64; 2],
    /// The direction it bends least easily, and its ratio.
    pub stiffest: [f64; 2],
    /// The share of fold lines that cross no print, at 0°, 45°, 90° and
    /// 135°.
    pub free_fold: [f64; 4],
    /// The radius, mm, at which the tiles lock up when bent print-side in
    /// along the lattice's x and y axes; None where no gap runs across
    /// (no hinge).
    pub lockup_radius: [Option<f64>; 2],
}

/// What the estimate knows of the tiling: its pitch along each lattice
/// axis, the gap and the print's height (mm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hinges {
    pub pitch: [f64; 2],
    pub gap: f64,
    pub height: f64,
}

/// The rigidity per unit width of fabric under `h` mm of print, µN·m.
pub fn rigidity(fabric: f64, modulus: f64, h: f64) -> f64 {
    fabric + 1000.0 * modulus * h.max(0.0).powi(3) / 12.0
}

/// The estimate over the height map `hm`, its cells on the fabric where
/// `on` says (all when empty), for a fabric of rigidity `fabric` (µN·m)
/// under a print of modulus `modulus` (MPa).
pub fn flex(hm: &HeightMap, on: &[bool], fabric: f64, modulus: f64, hinges: Hinges) -> Flex {
    let inv: Vec<f64> =
        hm.z.iter()
            .map(|z| 1.0 / rigidity(fabric, modulus, *z))
            .collect();
    let printed: Vec<bool> =
        hm.z.iter()
            .map(|z| *z > crate::geom::tol::SAME_MM)
            .collect();
    let on = |c: usize| on.is_empty() || on[c];
    let n = (180.0 / DIRECTION_STEP).round() as usize;
    let by_direction: Vec<[f64; 2]> = (0..n)
        .into_par_iter()
        .map(|k| {
            let deg = k as f64 * DIRECTION_STEP;
            let mut strips = (0.0, 0usize);
            lines(hm, deg, hm.spacing, |cells| {
                let (mut s, mut m) = (0.0, 0usize);
                for c in cells.iter().copied().filter(|c| on(*c)) {
                    s += inv[c];
                    m += 1;
                }
                if m > 0 {
                    strips.0 += m as f64 / s;
                    strips.1 += 1;
                }
            });
            let d = if strips.1 > 0 {
                strips.0 / strips.1 as f64
            } else {
                fabric
            };
            [deg, d / fabric]
        })
        .collect();
    let ratio_at = |deg: f64| {
        by_direction
            .iter()
            .find(|d| (d[0] - deg).abs() < crate::geom::tol::SAME)
            .map_or(1.0, |d| d[1])
    };
    let softest = by_direction
        .iter()
        .copied()
        .min_by(|a, b| a[1].total_cmp(&b[1]))
        .unwrap_or([0.0, 1.0]);
    let stiffest = by_direction
        .iter()
        .copied()
        .max_by(|a, b| a[1].total_cmp(&b[1]))
        .unwrap_or([0.0, 1.0]);
    let free_fold = REPORTED.map(|deg| {
        let (mut free, mut all) = (0usize, 0usize);
        lines(hm, deg, FOLD_STEP, |cells| {
            let mut crossing = cells.iter().copied().filter(|c| on(*c)).peekable();
            if crossing.peek().is_none() {
                return;
            }
            all += 1;
            if !crossing.any(|c| printed[c]) {
                free += 1;
            }
        });
        if all > 0 {
            free as f64 / all as f64
        } else {
            0.0
        }
    });
    // bending along x closes the gaps between columns, which run along y:
    // a hinge there is a free fold line at 90°; along y, one at 0°
    let lockup = |axis: usize, free: f64| {
        (hinges.gap > 0.0 && free > 0.0 && hinges.height > 0.0)
            .then(|| hinges.pitch[axis] * hinges.height / hinges.gap)
    };
    Flex {
        fabric_rigidity: fabric,
        modulus,
        ratios: REPORTED.map(ratio_at),
        by_direction,
        softest,
        stiffest,
        free_fold,
        lockup_radius: [lockup(0, free_fold[2]), lockup(1, free_fold[0])],
    }
}

impl Flex {
    /// The ratio against direction as a small polar plot in braille,
    /// `cols` × `rows` cells: the curve's distance from the centre grows
    /// with the logarithm of the ratio (1 + ln r, against the stiffest's),
    /// so a soft direction still shows beside a stiff one; the x axis of
    /// the fabric runs to the right.
    pub fn polar(&self, cols: usize, rows: usize) -> Vec<String> {
        let (w, h) = (cols * 2, rows * 4);
        let mut dots = vec![false; w * h];
        let top = 1.0 + self.stiffest[1].max(1.0).ln();
        let r_at = |deg: f64| {
            // the samples every DIRECTION_STEP, round the half turn
            let n = self.by_direction.len().max(1);
            let x = deg.rem_euclid(180.0) / DIRECTION_STEP;
            let (k, f) = (x.floor() as usize % n, x.fract());
            let (a, b) = (self.by_direction[k][1], self.by_direction[(k + 1) % n][1]);
            (1.0 + (a + (b - a) * f).max(1.0).ln()) / top
        };
        if self.by_direction.is_empty() {
            return vec![" ".repeat(cols); rows];
        }
        let c = DVec2::new(w as f64 - 1.0, h as f64 - 1.0) * 0.5;
        let scale = c.x.min(c.y);
        for k in 0..720 {
            let deg = k as f64 * 0.5;
            let p = c + DVec2::from_angle(deg.to_radians())
                * (r_at(deg) * scale)
                * DVec2::new(1.0, -1.0);
            let (x, y) = (p.x.round() as usize, p.y.round() as usize);
            if x < w && y < h {
                dots[y * w + x] = true;
            }
        }
        // the centre
        dots[c.y.round() as usize * w + c.x.round() as usize] = true;
        const BIT: [[u32; 4]; 2] = [[0x01, 0x02, 0x04, 0x40], [0x08, 0x10, 0x20, 0x80]];
        (0..rows)
            .map(|r| {
                (0..cols)
                    .map(|col| {
                        let mut bits = 0;
                        for (dx, column) in BIT.iter().enumerate() {
                            for (dy, bit) in column.iter().enumerate() {
                                if dots[(r * 4 + dy) * w + col * 2 + dx] {
                                    bits |= bit;
                                }
                            }
                        }
                        char::from_u32(0x2800 + bits).unwrap_or(' ')
                    })
                    .collect()
            })
            .collect()
    }
}

impl std::fmt::Display for Flex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let at = |k: usize| format!("×{:.1} at {}°", self.ratios[k], REPORTED[k]);
        writeln!(
            f,
            "stiffening       {}, {}, {}, {} (bare fabric ×1, {} µN·m)",
            at(0),
            at(1),
            at(2),
            at(3),
            self.fabric_rigidity
        )?;
        writeln!(
            f,
            "softest          {}° (×{:.1}); stiffest {}° (×{:.1})",
            self.softest[0], self.softest[1], self.stiffest[0], self.stiffest[1]
        )?;
        let folds: Vec<String> = (0..4)
            .map(|k| format!("{:.0} % at {}°", self.free_fold[k] * 100.0, REPORTED[k]))
            .collect();
        writeln!(f, "free fold lines  {}", folds.join(", "))?;
        let lock = |r: Option<f64>| r.map_or("no hinge".to_string(), |r| format!("{r:.1} mm"));
        write!(
            f,
            "lock-up radius   {} along x, {} along y",
            lock(self.lockup_radius[0]),
            lock(self.lockup_radius[1])
        )
    }
}

/// Each straight line across the height map in direction `deg` (degrees
/// from x), `step` mm apart: the cells it passes, sampled every half
/// cell along it (a cell once), to `each`.
fn lines(hm: &HeightMap, deg: f64, step: f64, mut each: impl FnMut(&[usize])) {
    let sp = hm.spacing;
    let size = DVec2::new(hm.nx as f64, hm.ny as f64) * sp;
    let u = DVec2::from_angle(deg.to_radians());
    let n = u.perp();
    let corners = [
        DVec2::ZERO,
        DVec2::new(size.x, 0.0),
        size,
        DVec2::new(0.0, size.y),
    ];
    let span = |d: DVec2| {
        corners
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
                (a.min(c.dot(d)), b.max(c.dot(d)))
            })
    };
    let (n0, n1) = span(n);
    let (t0, t1) = span(u);
    let count = ((n1 - n0) / step).floor() as usize;
    let along = ((t1 - t0) / (sp * 0.5)).ceil() as usize;
    let mut cells: Vec<usize> = Vec::with_capacity(along);
    for k in 0..count.max(1) {
        let off = n0 + (k as f64 + 0.5) * step;
        cells.clear();
        for s in 0..along {
            let p = n * off + u * (t0 + (s as f64 + 0.5) * sp * 0.5);
            if p.x < 0.0 || p.y < 0.0 || p.x >= size.x || p.y >= size.y {
                continue;
            }
            let (i, j) = ((p.x / sp) as usize, (p.y / sp) as usize);
            let c = j.min(hm.ny - 1) * hm.nx + i.min(hm.nx - 1);
            if cells.last() != Some(&c) {
                cells.push(c);
            }
        }
        if !cells.is_empty() {
            each(&cells);
        }
    }
}

/// Which cells of a height map lie on the fabric (their centres inside
/// `rings`, µm, even-odd: outlines and holes alike), a row at a time.
pub fn on_fabric(hm: &HeightMap, rings: &[&[crate::units::IPoint]]) -> Vec<bool> {
    let mut on = vec![false; hm.nx * hm.ny];
    let mut xs: Vec<f64> = Vec::new();
    for j in 0..hm.ny {
        let y = hm.origin.y + (j as f64 + 0.5) * hm.spacing;
        xs.clear();
        for r in rings {
            for i in 0..r.len() {
                let (a, b) = (r[i].to_mm(), r[(i + 1) % r.len()].to_mm());
                if (a.y <= y) != (b.y <= y) {
                    xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
                }
            }
        }
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            let i0 = ((pair[0] - hm.origin.x) / hm.spacing - 0.5).ceil().max(0.0) as usize;
            let i1 = ((pair[1] - hm.origin.x) / hm.spacing - 0.5).floor();
            if i1 < 0.0 {
                continue;
            }
            for i in i0..=(i1 as usize).min(hm.nx - 1) {
                on[j * hm.nx + i] = true;
            }
        }
    }
    on
}

/// A fabric's bending rigidity, µN·m, from Peirce's cantilever test
/// (ASTM D1388, option A): a strip slid over a table's edge until its
/// tip bends down to 41.5° overhangs `overhang` mm; it weighs `weight`
/// g/m². G = w c³, with c = l / 2 the bending length and w the weight
/// per area: 9.81e-3 W N/m² times (c/100)³ m³ for c in cm is
/// 9.81e-9 W c³ N·m, that is 9.81e-3 W c³ µN·m.
pub fn cantilever(overhang: f64, weight: f64) -> f64 {
    let c = overhang / 2.0 / 10.0;
    9.81e-3 * weight * c.powi(3)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A height map of `nx` × `ny` cells of 0.25 mm, `z` by cell centre.
    fn map(nx: usize, ny: usize, z: impl Fn(f64, f64) -> f64) -> HeightMap {
        let sp = 0.25;
        let z = (0..nx * ny)
            .map(|c| {
                let (i, j) = (c % nx, c / nx);
                z((i as f64 + 0.5) * sp, (j as f64 + 0.5) * sp)
            })
            .collect();
        HeightMap {
            origin: DVec2::ZERO,
            spacing: sp,
            nx,
            ny,
            z,
        }
    }

    const NO_HINGES: Hinges = Hinges {
        pitch: [0.0, 0.0],
        gap: 0.0,
        height: 0.0,
    };

    /// Stripes along x, 1 mm wide every 4 mm (φ = 1/4), 1 mm high, of
    /// PLA (3500 MPa) on a fabric of 20 µN·m: a printed strip holds
    /// D_s = 20 + 1000 · 3500 / 12 = 291 686.7 µN·m.
    /// - Along the stripes (0°) the strips are in parallel:
    ///   D = φ D_s + (1 − φ) D_f = 72 936.7, a ratio of 3646.8.
    /// - Across them (90°) each strip is in series:
    ///   1/D = φ / D_s + (1 − φ) / D_f, D = 26.665, a ratio of 1.3333.
    ///
    /// Swapping the two rules would give 1.33 along and 3647 across.
    #[test]
    fn stripes_are_parallel_along_and_in_series_across() {
        let hm = map(160, 160, |_, y| if y % 4.0 < 1.0 { 1.0 } else { 0.0 });
        let f = flex(&hm, &[], 20.0, 3500.0, NO_HINGES);
        let ds = rigidity(20.0, 3500.0, 1.0);
        assert!((ds - 291_686.666_666).abs() < 1e-3);
        let along = (0.25 * ds + 0.75 * 20.0) / 20.0;
        let across = 1.0 / (0.25 / ds + 0.75 / 20.0) / 20.0;
        assert!((f.ratios[0] / along - 1.0).abs() < 0.005, "{f:?}");
        assert!((f.ratios[2] / across - 1.0).abs() < 0.005, "{f:?}");
        assert_eq!(f.stiffest[0], 0.0);
        assert_eq!(f.softest[0], 90.0);
        // fold lines along the stripes (0°) between them: 3/4 of them;
        // none across
        assert!((f.free_fold[0] - 0.75).abs() < 0.01, "{:?}", f.free_fold);
        assert_eq!(f.free_fold[2], 0.0);
    }

    /// Rigid square tiles (a very large E) of side s = 8, gap g = 2,
    /// pitch p = 10, h = 1, on a 20 µN·m fabric: a strip through a row of
    /// tiles crosses a gap (bare fabric) a fifth of its length, 1/D →
    /// (g/p) / D_f, so D → D_f p / g = 5 D_f; a strip through a gap row
    /// stays at D_f. With φ = s/p = 0.8 of the strips through tiles the
    /// ratio tends to φ p / g + (1 − φ) = 4.2. The lock-up radius is
    /// p h / g = 5 mm.
    #[test]
    fn rigid_tiles_bend_at_their_gaps_alone() {
        let tile = |v: f64| v % 10.0 >= 1.0 && v % 10.0 < 9.0;
        let hm = map(400, 400, |x, y| if tile(x) && tile(y) { 1.0 } else { 0.0 });
        let hinges = Hinges {
            pitch: [10.0, 10.0],
            gap: 2.0,
            height: 1.0,
        };
        let f = flex(&hm, &[], 20.0, 1e9, hinges);
        for r in [f.ratios[0], f.ratios[2]] {
            assert!((r / 4.2 - 1.0).abs() < 0.005, "{f:?}");
        }
        assert_eq!(f.lockup_radius, [Some(5.0), Some(5.0)]);
        // a fifth of the lines along each axis run down a gap
        assert!((f.free_fold[0] - 0.2).abs() < 0.01, "{:?}", f.free_fold);
        assert!((f.free_fold[2] - 0.2).abs() < 0.01, "{:?}", f.free_fold);
    }

    /// Covered completely, 0.6 mm high: every direction has the plate's
    /// own ratio, no line folds free and nothing hinges.
    #[test]
    fn a_design_covered_whole_is_the_plate_and_has_no_hinge() {
        let hm = map(80, 80, |_, _| 0.6);
        let hinges = Hinges {
            pitch: [10.0, 10.0],
            gap: 2.0,
            height: 0.6,
        };
        let f = flex(&hm, &[], 20.0, 3500.0, hinges);
        let plate = rigidity(20.0, 3500.0, 0.6) / 20.0;
        for d in &f.by_direction {
            assert!((d[1] / plate - 1.0).abs() < 1e-9, "{d:?}");
        }
        assert_eq!(f.free_fold, [0.0; 4]);
        assert_eq!(f.lockup_radius, [None, None]);
    }

    /// 150 g/m², overhang 50 mm: c = 2.5 cm, G = 9.81e-3 · 150 · 2.5³ =
    /// 22.99 µN·m.
    #[test]
    fn the_cantilever_gives_the_rigidity() {
        assert!((cantilever(50.0, 150.0) - 22.992_187_5).abs() < 1e-9);
    }

    /// Only the fabric's cells count: a square fabric inside the map,
    /// bare but for a printed surround outside it, is bare fabric.
    #[test]
    fn cells_off_the_fabric_are_left_out() {
        let hm = map(80, 80, |x, y| {
            if (5.0..15.0).contains(&x) && (5.0..15.0).contains(&y) {
                0.0
            } else {
                1.0
            }
        });
        let sq = [
            crate::units::IPoint::new(5000, 5000),
            crate::units::IPoint::new(15000, 5000),
            crate::units::IPoint::new(15000, 15000),
            crate::units::IPoint::new(5000, 15000),
        ];
        let on = on_fabric(&hm, &[&sq]);
        assert_eq!(on.iter().filter(|c| **c).count(), 40 * 40);
        let f = flex(&hm, &on, 20.0, 3500.0, NO_HINGES);
        for r in f.ratios {
            assert!((r - 1.0).abs() < 1e-12, "{f:?}");
        }
        assert_eq!(f.free_fold, [1.0; 4]);
    }
}
