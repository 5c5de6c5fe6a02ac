//! Every fixture against properties worked out from its geometry by hand
//! (not from the program's output): tile count, covered area, bounding box.

use std::f64::consts::PI;

mod common;

use tessera::design::build;
use tessera::measure::stats::{Stats, stats};
use tessera::pattern::load;

fn fixture(name: &str) -> (tessera::design::Built, Stats) {
    let path = common::fixture(name);
    let l = load::load(Some(&path)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let b = build(&l).unwrap_or_else(|e| panic!("{name}: {e}"));
    let s = stats(&b.layout, b.motif.shapes.len());
    (b, s)
}

#[track_caller]
fn near(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: expected {want}, got {got} (tolerance {tol})"
    );
}

/// Vertices are rounded to whole micrometres, which moves each by at most
/// √2/2 µm; the area of a polygon moves by at most its perimeter times that.
fn rounding(perimeter_mm: f64) -> f64 {
    perimeter_mm * 0.000_708
}

/// Area of a regular n-gon inscribed in a circle of radius r.
fn ngon_area(n: f64, r: f64) -> f64 {
    0.5 * n * r * r * (2.0 * PI / n).sin()
}

/// Tiles that fit along a fabric side: n·w + (n-1)·g ≤ side.
fn fit(side: f64, w: f64, g: f64) -> usize {
    ((side + g) / (w + g)).floor() as usize
}

/// Layout bounding box of `count` tiles of w × h with gap g centred on a 150 mm fabric.
fn centred_box(nx: usize, ny: usize, w: f64, h: f64, g: f64) -> [f64; 4] {
    let (lw, lh) = (
        nx as f64 * w + (nx - 1) as f64 * g,
        ny as f64 * h + (ny - 1) as f64 * g,
    );
    [
        75.0 - lw / 2.0,
        75.0 - lh / 2.0,
        75.0 + lw / 2.0,
        75.0 + lh / 2.0,
    ]
}

#[track_caller]
fn boxes(s: &Stats, want: [f64; 4], tol: f64) {
    for (k, (g, w)) in s.bbox.iter().zip(want).enumerate() {
        near(&format!("bbox[{k}]"), *g, w, tol);
    }
}

// ---- Figure 5: swirls of n-gon units, each turned θ and scaled by λ ----

/// The swirl's motif: unit k is a regular n-gon of edge s·λᵏ turned k·θ
/// about the origin, its corners filleted with r on the centre line and
/// stroked with w. Each is an inset n-gon (apothem minus r) grown by
/// r + w/2, so its extent along an axis is the inset polygon's plus r + w/2.
struct Swirl {
    n: usize,
    s: f64,
    count: usize,
    theta: f64,
    lambda: f64,
    r: f64,
    w: f64,
}

impl Swirl {
    fn paper(n: usize, count: usize, theta: f64) -> Swirl {
        Swirl {
            n,
            s: 44.0,
            count,
            theta,
            lambda: 0.85,
            r: 2.5,
            w: 2.0,
        }
    }

    /// [min x, min y, max x, max y] of the motif.
    fn bbox(&self) -> [f64; 4] {
        let nf = self.n as f64;
        let mut b = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
        for k in 0..self.count {
            let s = self.s * self.lambda.powi(k as i32);
            let apothem = s / (2.0 * (PI / nf).tan());
            let inset_r = (apothem - self.r) / (PI / nf).cos();
            for j in 0..self.n {
                let a = -PI / 2.0 - PI / nf
                    + 2.0 * PI * j as f64 / nf
                    + (self.theta * k as f64).to_radians();
                let (x, y) = (inset_r * a.cos(), inset_r * a.sin());
                let grow = self.r + self.w / 2.0;
                b = [
                    b[0].min(x - grow),
                    b[1].min(y - grow),
                    b[2].max(x + grow),
                    b[3].max(y + grow),
                ];
            }
        }
        b
    }

    /// Stroke area of unit k: centre-line length × w, exact for a band
    /// along a smooth convex curve whose inner offset stays smooth (r > w/2).
    fn band_area(&self, k: usize) -> f64 {
        let nf = self.n as f64;
        let s = self.s * self.lambda.powi(k as i32);
        let len = nf * (s - 2.0 * self.r * (PI / nf).tan()) + 2.0 * PI * self.r;
        len * self.w
    }

    /// Unit k's inset n-gon (counter-clockwise), whose points at distance
    /// r are the filleted centre line.
    fn inset(&self, k: usize) -> Vec<(f64, f64)> {
        let nf = self.n as f64;
        let s = self.s * self.lambda.powi(k as i32);
        let inset_r = (s / (2.0 * (PI / nf).tan()) - self.r) / (PI / nf).cos();
        (0..self.n)
            .map(|j| {
                let a = -PI / 2.0 - PI / nf
                    + 2.0 * PI * j as f64 / nf
                    + (self.theta * k as f64).to_radians();
                (inset_r * a.cos(), inset_r * a.sin())
            })
            .collect()
    }

    /// The area of the union of the bands, counted on a grid of `step`
    /// mm apart from the geometry alone (no clipper): a point is in unit
    /// k's band when its distance to the centre line, |d − r| with d its
    /// signed distance to the inset n-gon, is at most w/2.
    fn union_area(&self, step: f64) -> f64 {
        let units: Vec<Vec<(f64, f64)>> = (0..self.count).map(|k| self.inset(k)).collect();
        // each unit's band lies between these radii (its inset n-gon's
        // apothem and circumradius, less and more r + w/2): a quick no
        let reach = self.r + self.w / 2.0;
        let radii: Vec<(f64, f64)> = units
            .iter()
            .map(|u| {
                let out = u[0].0.hypot(u[0].1);
                let apothem = out * (PI / self.n as f64).cos();
                ((apothem - reach).max(0.0), out + reach)
            })
            .collect();
        let signed = |p: (f64, f64), poly: &[(f64, f64)]| {
            let n = poly.len();
            let (mut inside, mut dist) = (f64::MIN, f64::MAX);
            for j in 0..n {
                let (a, b) = (poly[j], poly[(j + 1) % n]);
                let (ex, ey) = (b.0 - a.0, b.1 - a.1);
                let len = ex.hypot(ey);
                // outward normal of a counter-clockwise edge: (ey, −ex)
                inside = inside.max(((p.0 - a.0) * ey - (p.1 - a.1) * ex) / len);
                let t = (((p.0 - a.0) * ex + (p.1 - a.1) * ey) / (len * len)).clamp(0.0, 1.0);
                dist = dist.min((p.0 - a.0 - t * ex).hypot(p.1 - a.1 - t * ey));
            }
            if inside <= 0.0 { inside } else { dist }
        };
        let [x0, y0, x1, y1] = self.bbox();
        let (nx, ny) = (
            ((x1 - x0) / step).ceil() as usize,
            ((y1 - y0) / step).ceil() as usize,
        );
        let mut hits = 0usize;
        for i in 0..nx {
            for j in 0..ny {
                let p = (x0 + (i as f64 + 0.5) * step, y0 + (j as f64 + 0.5) * step);
                let rho = p.0.hypot(p.1);
                if units.iter().zip(&radii).any(|(u, &(lo, hi))| {
                    rho >= lo && rho <= hi && (signed(p, u) - self.r).abs() <= self.w / 2.0
                }) {
                    hits += 1;
                }
            }
        }
        hits as f64 * step * step
    }
}

fn check_swirl(file: &str, sw: Swirl) {
    let (_, st) = fixture(file);
    let [x0, y0, x1, y1] = sw.bbox();
    let (w, h) = (x1 - x0, y1 - y0);
    let (nx, ny) = (fit(150.0, w, 2.0), fit(150.0, h, 2.0));
    assert_eq!(st.tiles, nx * ny, "{file}: tiles");
    assert_eq!(st.motif_shapes, sw.count, "{file}: units");
    // arcs are flattened inside the true curve: at most 0.02 mm (tolerance) + clipper's 2 µm
    boxes(&st, centred_box(nx, ny, w, h, 2.0), 0.05);
    near(&format!("{file}: Δx"), st.lattice_step[0], w + 2.0, 0.05);
    // the union is at most the sum of the bands, at least the largest band
    let bands: f64 = (0..sw.count).map(|k| sw.band_area(k)).sum();
    let per_tile = st.covered_area / st.tiles as f64;
    assert!(
        per_tile <= bands * 1.001,
        "{file}: {per_tile} > sum of bands {bands}"
    );
    assert!(
        per_tile >= sw.band_area(0) * 0.999,
        "{file}: {per_tile} < outer band"
    );
    assert!(per_tile <= w * h, "{file}: more area than the bounding box");
    // and the union itself, counted on a 0.05 mm grid from the geometry:
    // within 0.5 % (every figure 5 fixture agrees to 0.1 %); leaving the
    // innermost unit out takes 2.5 to 8.6 % off the union, so a motif
    // missing a unit fails
    let union = sw.union_area(0.05);
    assert!(
        (per_tile / union - 1.0).abs() < 0.005,
        "{file}: {per_tile:.1} mm² a tile, the bands' union {union:.1} mm²"
    );
    near(
        &format!("{file}: coverage"),
        st.coverage,
        st.covered_area / 22500.0,
        1e-6,
    );
    // and apart from the layout's own area: the tiles times the bands'
    // union counted on the grid, over the 150 × 150 mm fabric
    let counted = st.tiles as f64 * union / 22500.0;
    assert!(
        (st.coverage / counted - 1.0).abs() < 0.005,
        "{file}: coverage {} against {counted} counted",
        st.coverage
    );
}

#[test]
fn fig5a_unit_counts() {
    for n in [6, 8, 10] {
        check_swirl(&format!("fig5a-units-{n}.toml"), Swirl::paper(4, n, 18.0));
    }
}

#[test]
fn fig5b_rotation_angles() {
    for a in [82, 72, 36, 48, 7] {
        check_swirl(
            &format!("fig5b-rotate-{a}.toml"),
            Swirl::paper(4, 8, a as f64),
        );
    }
}

#[test]
fn fig5c_monomers() {
    for (shape, n) in [("triangle", 3), ("square", 4), ("hexagon", 6)] {
        check_swirl(&format!("fig5c-{shape}.toml"), Swirl::paper(n, 8, 18.0));
    }
}

#[test]
fn default_pattern_is_the_swirl_of_figure_5() {
    let l = load::load(None).unwrap();
    let b = build(&l).unwrap();
    let st = stats(&b.layout, b.motif.shapes.len());
    let sw = Swirl::paper(4, 8, 18.0);
    let [x0, _, x1, _] = sw.bbox();
    let w = x1 - x0;
    assert_eq!(st.tiles, fit(150.0, w, 2.0).pow(2));
    assert_eq!(st.tiles, 9);
    assert_eq!(st.clipped_tiles, 0);
}

// ---- one fixture per rule: filled shapes with exact areas ----

#[test]
fn r1_replacement() {
    let (_, s) = fixture("rule-r1-replace.toml");
    // two circles of diameter 10 (64 segments) 15 apart: motif 25 × 10
    assert_eq!(s.tiles, 6);
    near(
        "area",
        s.covered_area,
        6.0 * 2.0 * ngon_area(64.0, 5.0),
        rounding(s.path_length),
    );
    boxes(&s, centred_box(3, 2, 25.0, 10.0, 2.0), 1e-3);
}

#[test]
fn r2_addition() {
    let (_, s) = fixture("rule-r2-add.toml");
    // a 10 mm square with a 4 mm circle at its corner (5, 5): a quarter of
    // the circle lies on the square, three quarters stick out
    let motif = 100.0 + 0.75 * ngon_area(32.0, 2.0);
    assert_eq!(s.tiles, 4);
    near("area", s.covered_area, 4.0 * motif, rounding(s.path_length));
    boxes(&s, centred_box(2, 2, 12.0, 12.0, 2.0), 1e-3);
}

#[test]
fn r3_scaling() {
    let (_, s) = fixture("rule-r3-scale.toml");
    assert_eq!(s.tiles, 16);
    near("area", s.covered_area, 16.0 * 100.0, 1e-6);
    boxes(&s, centred_box(4, 4, 20.0, 5.0, 2.0), 1e-3);
}

#[test]
fn r4_mirroring() {
    let (_, s) = fixture("rule-r4-mirror.toml");
    // the triangle and its image share the edge on the Y axis: one polygon
    assert_eq!(s.tiles, 9);
    assert_eq!(s.polygons, 9);
    near("area", s.covered_area, 9.0 * 100.0, 1e-6);
    boxes(&s, centred_box(3, 3, 20.0, 10.0, 2.0), 1e-3);
}

#[test]
fn r5_repetition() {
    let (_, s) = fixture("rule-r5-repeat.toml");
    assert_eq!(s.tiles, 10);
    assert_eq!(s.polygons, 40);
    near("area", s.covered_area, 10.0 * 400.0, 1e-6);
    boxes(&s, centred_box(2, 5, 46.0, 10.0, 2.0), 1e-3);
}

#[test]
fn r6_rotation() {
    let (_, s) = fixture("rule-r6-rotate.toml");
    let d = 10.0 * 2f64.sqrt();
    assert_eq!(s.tiles, 16);
    near("area", s.covered_area, 1600.0, rounding(s.path_length));
    boxes(&s, centred_box(4, 4, d, d, 2.0), 2e-3);
}

#[test]
fn r7_skewing() {
    let (_, s) = fixture("rule-r7-skew.toml");
    // x' = x + 0.5 y: the square's corners move ±2.5 mm, width 10 + 10·0.5
    assert_eq!(s.tiles, 9);
    near("area", s.covered_area, 900.0, 1e-6);
    boxes(&s, centred_box(3, 3, 15.0, 10.0, 2.0), 1e-3);
}

#[test]
fn r8_screening() {
    let (_, s) = fixture("rule-r8-screen.toml");
    // centroids at 0, 12, 24, 36, 48; Ω spans x 10..40: three are kept
    assert_eq!(s.motif_shapes, 3);
    assert_eq!(s.tiles, 4);
    near("area", s.covered_area, 4.0 * 300.0, 1e-6);
    boxes(&s, centred_box(2, 2, 34.0, 10.0, 2.0), 1e-3);
}

#[test]
fn r9_bend() {
    let (_, s) = fixture("rule-r9-bend.toml");
    // P1, P2 at thirds, 3 mm out: x(t) is linear, y(t) = 3·h·t(1-t), so the
    // bulge adds h·L/2 = 3·10/2 = 15 mm² and reaches 0.75·h = 2.25 mm below
    assert_eq!(s.tiles, 9);
    // chords of the convex bulge lie inside it: at most tolerance (0.02) × its length (< 11) lost
    near(
        "area",
        s.covered_area,
        9.0 * 115.0,
        9.0 * 0.02 * 11.0 + rounding(s.path_length),
    );
    // the flattened bulge may stop 0.02 mm short of its lowest point; three
    // rows, centred, carry that 1.5 times to the layout's edge
    boxes(&s, centred_box(3, 3, 10.0, 12.25, 2.0), 1.5 * 0.02 + 0.001);
}

#[test]
fn r9_curve_element() {
    let (b, s) = fixture("rule-r9-curve.toml");
    assert_eq!(
        b.motif.shapes.len(),
        1,
        "only the curve survives the screen"
    );
    // x(t) = 30t² - 20t³ runs 0..10, y(t) = 30t(1-t) peaks at 7.5; ends are
    // vertical, so round caps add w/2 sideways and below
    let (w, h) = (12.0, 7.5 + 2.0);
    assert_eq!(s.tiles, 4);
    boxes(&s, centred_box(2, 2, w, h, 2.0), 0.03);
}

#[test]
fn noise_variation_is_bounded_and_seeded() {
    let (b, s) = fixture("variation-noise.toml");
    assert_eq!(s.tiles, 25);
    // each tile is a 10 mm square scaled by 0.8..1.0
    let areas: Vec<f64> = b
        .layout
        .tiles
        .iter()
        .map(|t| t.polygons.iter().map(|p| p.area_mm2()).sum())
        .collect();
    for (t, a) in b.layout.tiles.iter().zip(&areas) {
        assert!((0.8..=1.0).contains(&t.scale), "scale {}", t.scale);
        assert!(
            (0.0..=45.0).contains(&t.rotation),
            "rotation {}",
            t.rotation
        );
        near(
            "tile area",
            *a,
            100.0 * t.scale * t.scale,
            rounding(40.0 * t.scale),
        );
        let h = t.height.expect("height field");
        assert!((1.0..=3.0).contains(&h));
    }
    // spacing holds the square at any angle up to 45°: 10·√2 + g
    near("Δx", s.lattice_step[0], 10.0 * 2f64.sqrt() + 2.0, 0.01);
    // not all alike
    let rots: Vec<f64> = b.layout.tiles.iter().map(|t| t.rotation).collect();
    assert!(rots.iter().any(|r| (r - rots[0]).abs() > 1.0));
    // same seed, same layout
    let (b2, _) = fixture("variation-noise.toml");
    assert_eq!(b.layout, b2.layout);
}

/// The picture a fixture's image field reads is the ramp its script
/// writes: column k of 64 is round(255 k / 63) on every row.
#[test]
fn the_gradient_picture_is_the_ramp_its_script_writes() {
    let g = tessera::pattern::picture::Grey::read(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/gradient.png"
    )))
    .unwrap();
    assert_eq!((g.width, g.height), (64, 4));
    for (i, &v) in g.pixels.iter().enumerate() {
        let k = (i % 64) as f64;
        assert_eq!(v as f64, (255.0 * k / 63.0).round(), "pixel {i}");
    }
}

/// The picture stretched over the 72 × 12 mm fabric: tile k's centre at
/// x = 6 + 12k mm is u = x / 72 across, 64u − 0.5 in pixel columns
/// (columns' centres are at k + ½), between columns k0 and k0 + 1 of grey
/// r(k) = round(255 k / 63); the height is 1 + 2 × grey / 255. Tile 0:
/// 4.833 columns, between 16 and 20, grey (16 + 0.833 × 4) / 255 =
/// 0.07582, 1.15163 mm. Tile 5: 58.167, between 235 and 239, 2.84837 mm.
#[test]
fn an_image_field_sets_the_heights_the_picture_says() {
    let (b, s) = fixture("variation-image.toml");
    assert_eq!(s.tiles, 6);
    let mut tiles: Vec<_> = b.layout.tiles.iter().collect();
    tiles.sort_by(|a, b| a.center.x.total_cmp(&b.center.x));
    let want = [
        1.1516339869281045,
        1.4941176470588236,
        1.8287581699346407,
        2.1712418300653598,
        2.5058823529411764,
        2.848366013071895,
    ];
    for (k, (t, w)) in tiles.iter().zip(want).enumerate() {
        near("centre x", t.center.x, 6.0 + 12.0 * k as f64, 1e-9);
        near(
            "height",
            t.height.expect("a height from the picture"),
            w,
            1e-9,
        );
    }
    // and the relief stands them up: the mesh's volume is the tiles' 100
    // mm² times their heights
    let l = tessera::pattern::load::load(Some(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/variation-image.toml"
    ))))
    .unwrap();
    let m = tessera::pipeline::Session::loaded(l).mesh().unwrap();
    near("volume", m.volume(), 100.0 * want.iter().sum::<f64>(), 1e-6);
}

/// An image field's picture that is missing is a located error naming the
/// file, and so is a `file` on a field of another kind.
#[test]
fn a_missing_picture_is_a_located_error() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/variation-image.toml"
    ))
    .unwrap();
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("img.toml");
    std::fs::write(&p, &text).unwrap();
    let e = tessera::pattern::load::load(Some(&p))
        .unwrap_err()
        .to_string();
    let line = text.lines().position(|l| l.starts_with("file =")).unwrap() + 1;
    assert!(e.contains(&format!("img.toml:{line}:")), "{e}");
    assert!(
        e.contains("cannot read the picture") && e.contains("gradient.png"),
        "{e}"
    );
    assert!(e.contains("help:"), "{e}");
    let other = text.replace("field = \"image\"", "field = \"random\"");
    std::fs::write(&p, &other).unwrap();
    let e = tessera::pattern::load::load(Some(&p))
        .unwrap_err()
        .to_string();
    assert!(e.contains("`file` applies to field = \"image\""), "{e}");
}

/// Every fixture saved after an edit keeps each of its comment lines
/// (apart from those inside a rule that was removed) and reads back as the
/// edited pattern: a value changed, a value set that the file left to its
/// default, the rules reversed, the first removed, one appended.
#[test]
fn every_fixture_keeps_its_comments_through_each_kind_of_edit() {
    use tessera::pattern::keep::{Saved, save_text};
    let names = common::fixture_paths();
    assert!(names.len() >= 20);
    for path in names {
        let text = std::fs::read_to_string(&path).unwrap();
        // named by its path: an image field's picture is beside it
        let name = path.display().to_string();
        let base = load::parse(&name, &text).unwrap().pattern;
        let comments: Vec<&str> = text
            .lines()
            .filter(|l| l.trim_start().starts_with('#'))
            .collect();
        let mut edits: Vec<(&str, tessera::pattern::Pattern)> = Vec::new();
        let mut p = base.clone();
        p.tiling.gap += 0.5;
        edits.push(("gap", p));
        let mut p = base.clone();
        p.quality.tolerance *= 0.5;
        edits.push(("tolerance", p));
        let mut p = base.clone();
        p.rules.reverse();
        edits.push(("reversed", p));
        let mut p = base.clone();
        p.rules.push(tessera::edit::app::new_rule(2, &p));
        edits.push(("appended", p));
        let mut p = base.clone();
        if !p.rules.is_empty() {
            p.rules.remove(0);
            edits.push(("first removed", p));
        }
        for (what, now) in edits {
            let name = format!("{} ({what})", path.display());
            let saved = match save_text(&text, &base, &now).unwrap() {
                Saved::Kept(t) => t,
                Saved::Canonical(_, why) => panic!("{name}: not kept: {why}"),
            };
            assert_eq!(load::parse(&name, &saved).unwrap().pattern, now, "{name}");
            if what != "first removed" {
                for c in &comments {
                    assert!(
                        saved.lines().any(|l| l == *c),
                        "{name}: lost {c:?}\n{saved}"
                    );
                }
            }
        }
    }
}

/// The count the grammar checks before a rule runs is the count the rule
/// makes, rule by rule, on every fixture (at most it, for a screen, which
/// drops shapes).
#[test]
fn the_shape_count_is_known_before_each_rule_runs() {
    use tessera::grammar::{evaluate_upto, shapes_after};
    let mut seen = 0;
    for path in common::fixture_paths() {
        let p = load::load(Some(&path)).unwrap().pattern;
        for (i, rule) in p.rules.iter().enumerate() {
            let before = evaluate_upto(&p, Some(i)).unwrap();
            let after = evaluate_upto(&p, Some(i + 1)).unwrap();
            let want = if rule.enabled() {
                shapes_after(rule, &before)
            } else {
                before.shapes.len()
            };
            let got = after.shapes.len();
            if matches!(rule, tessera::pattern::Rule::Screen(_)) {
                assert!(
                    want >= got,
                    "{} rule {}: {want} < {got}",
                    path.display(),
                    i + 1
                );
            } else {
                assert_eq!(want, got, "{} rule {}", path.display(), i + 1);
            }
            seen += usize::from(want != before.shapes.len());
        }
    }
    assert!(seen >= 5, "only {seen} rules that add shapes");
}

/// `Layout::motif_point` undoes a tile's placement, so the motif view can
/// mark a violation where it lies on the motif: every vertex of every
/// whole tile maps onto a vertex of the motif region, whether the tile is
/// turned, scaled, mirrored or half-turned by the lattice.
#[test]
fn a_point_of_a_tile_maps_back_onto_the_motif() {
    // and a mirrored alternation, turned by a variation
    let mirrored = "[primitive]\nshape = \"polygon\"\nvertices = [[0.0, 0.0], [12.0, 0.0], [3.0, 9.0]]\npaint = \"fill\"\n\n[tiling]\ncount = [4, 4]\nalternate = \"mirror_checker\"\n\n[[tiling.vary]]\nparam = \"rotation\"\nfield = \"random\"\nrange = [0.0, 90.0]\n";
    let parsed = load::parse("mirrored.toml", mirrored).unwrap();
    let mirrored = build(&parsed).unwrap();
    assert!(mirrored.layout.tiles.iter().any(|t| t.mirrored));
    let named = [
        "variation-noise.toml",
        "fig5c-triangle.toml",
        "fig5b-rotate-36.toml",
    ];
    let built = named
        .iter()
        .map(|n| (n.to_string(), fixture(n).0))
        .chain([("mirrored".to_string(), mirrored)]);
    for (name, b) in built {
        let motif: Vec<glam::DVec2> = b
            .region
            .polygons
            .iter()
            .flat_map(|p| p.outer.iter().map(|v| v.to_mm()))
            .collect();
        let mut checked = 0;
        for (i, t) in b
            .layout
            .tiles
            .iter()
            .enumerate()
            .filter(|(_, t)| !t.clipped)
        {
            for v in t.polygons.iter().flat_map(|p| p.outer.iter()) {
                let m = b.layout.motif_point(i, v.to_mm()).unwrap();
                let d = motif
                    .iter()
                    .map(|q| q.distance(m))
                    .fold(f64::INFINITY, f64::min);
                // each end rounded to the µm, then scaled back by ≤ 1/0.8
                assert!(
                    d < 0.005,
                    "{name}: tile {i} vertex {v:?} maps {d} mm off the motif"
                );
                checked += 1;
            }
        }
        assert!(checked > 20, "{name}: {checked}");
    }
    // a tile that is not there has no motif point
    let (b, _) = fixture("fig5c-square.toml");
    assert!(
        b.layout
            .motif_point(b.layout.tiles.len(), glam::DVec2::ZERO)
            .is_none()
    );
}
