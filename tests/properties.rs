//! Invariants under random patterns: tiles never overlap and keep the gap,
//! trimmed output stays inside the fabric, mirroring twice is the identity,
//! and a saved pattern loads back equal.

use proptest::prelude::*;

/// The most one case may take: a case over it fails when it ends (a
/// regression to minutes shows up here, not as a hung run).
const CASE_BUDGET: std::time::Duration = std::time::Duration::from_secs(20);

struct Budget(std::time::Instant);

impl Budget {
    fn start() -> Budget {
        Budget(std::time::Instant::now())
    }
}

impl Drop for Budget {
    fn drop(&mut self) {
        let t = self.0.elapsed();
        if t > CASE_BUDGET && !std::thread::panicking() {
            panic!("a case took {t:?}, over its budget of {CASE_BUDGET:?}");
        }
    }
}

use tessera::design::build;
use tessera::geom::clip;
use tessera::geom::poly::Polygon;
use tessera::grammar::{self, rules};
use tessera::pattern::load::{parse, to_toml};

fn shape_name(i: usize) -> &'static str {
    [
        "square", "triangle", "hexagon", "pentagon", "circle", "star",
    ][i]
}

fn lattice_name(i: usize) -> &'static str {
    ["square", "brick", "hexagonal", "triangular"][i]
}

fn alternate_name(i: usize) -> &'static str {
    [
        "none",
        "mirror_rows",
        "mirror_checker",
        "rotate_columns",
        "rotate_checker",
    ][i]
}

#[allow(clippy::too_many_arguments)]
fn pattern(
    shape: usize,
    size: f64,
    count: u32,
    rot: f64,
    scale: f64,
    lattice: usize,
    alt: usize,
    alt_angle: f64,
    gap: f64,
    vary: Option<(f64, f64, u64)>,
    fill: bool,
) -> String {
    let mut s = format!(
        "[primitive]\nshape = \"{}\"\nsize = {size:.3}\nfillet = 0.5\npaint = \"{}\"\nstroke_width = 1.0\n\n[[rules]]\nrule = \"repeat\"\ncount = {count}\nrotate = {rot:.3}\nscale = {scale:.3}\noffset = [1.5, 0.0]\n\n[tiling]\nlattice = \"{}\"\ngap = {gap:.3}\ncount = [3, 3]\nalternate = \"{}\"\nalternate_angle = {alt_angle:.3}\n",
        shape_name(shape),
        if fill { "fill" } else { "stroke" },
        lattice_name(lattice),
        alternate_name(alt)
    );
    if let Some((lo, hi, seed)) = vary {
        s += &format!(
            "\n[[tiling.vary]]\nparam = \"rotation\"\nfield = \"perlin\"\nseed = {seed}\nrange = [{lo:.3}, {hi:.3}]\n\n[[tiling.vary]]\nparam = \"scale\"\nfield = \"random\"\nseed = {seed}\nrange = [0.7, 1.0]\n"
        );
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48), .. ProptestConfig::default() })]

    #[test]
    fn tiles_never_overlap_and_keep_the_gap(
        shape in 0usize..6, size in 4.0f64..15.0, count in 1u32..4, rot in 0.0f64..90.0, scale in 0.7f64..1.0,
        lattice in 0usize..4, alt in 0usize..5, alt_angle in 0.0f64..180.0, gap in 0.5f64..4.0,
        vary in proptest::option::of((0.0f64..30.0, 30.0f64..90.0, 0u64..1000)), fill in any::<bool>(),
    ) {
        let _budget = Budget::start();
        let text = pattern(shape, size, count, rot, scale, lattice, alt, alt_angle, gap, vary, fill);
        let l = parse("prop.toml", &text).unwrap();
        let b = build(&l).unwrap();
        let tiles = &b.layout.tiles;
        prop_assert_eq!(tiles.len(), 9);
        // grow every tile by just under half the gap: still no two may meet
        let grown: Vec<Vec<Polygon>> = tiles
            .iter()
            .map(|t| {
                t.polygons
                    .iter()
                    .flat_map(|p| {
                        let pts: Vec<_> = p.outer.iter().map(|v| v.to_mm()).collect();
                        clip::nest(clip::offset_polygon(&pts, gap * 0.5 - 0.01))
                    })
                    .collect()
            })
            .collect();
        for i in 0..tiles.len() {
            for j in i + 1..tiles.len() {
                let a = clip::intersect(&grown[i], &grown[j]).iter().map(Polygon::area_mm2).sum::<f64>();
                prop_assert!(a < 1e-9, "tiles {} and {} come closer than g = {}: {} mm² in\n{}", i, j, gap, a, text);
            }
        }
    }

    #[test]
    fn trimmed_output_lies_inside_the_fabric(
        shape in 0usize..6, size in 4.0f64..25.0, fabric in 0usize..3, w in 30.0f64..120.0, h in 30.0f64..120.0,
        clip_mode in any::<bool>(), lattice in 0usize..3, gap in 0.0f64..3.0,
    ) {
        let _budget = Budget::start();
        let region = match fabric {
            0 => format!("shape = \"rect\"\norigin = [-10.0, 5.0]\nsize = [{w:.3}, {h:.3}]"),
            1 => format!("shape = \"circle\"\ncenter = [20.0, 20.0]\nradius = {:.3}", w / 2.0),
            _ => format!("shape = \"polygon\"\nvertices = [[0.0, 0.0], [{w:.3}, 0.0], [{w:.3}, {h:.3}], [{:.3}, {:.3}], [0.0, {h:.3}]]", w / 2.0, h / 3.0),
        };
        let text = format!(
            "[primitive]\nshape = \"{}\"\nsize = {size:.3}\nstroke_width = 1.5\n\n[tiling]\nlattice = \"{}\"\ngap = {gap:.3}\ntrim = \"{}\"\n\n[tiling.fabric]\n{region}\n",
            shape_name(shape), lattice_name(lattice), if clip_mode { "clip" } else { "whole" }
        );
        let l = parse("prop.toml", &text).unwrap();
        // a fabric that no tile fits is a located error, never an empty design
        let b = match build(&l) {
            Ok(b) => b,
            Err(e) => {
                let e = e.to_string();
                prop_assert!(e.contains("prop.toml:") && e.contains("no tile lies on the fabric"), "{}", e);
                return Ok(());
            }
        };
        let all: Vec<Polygon> = b.layout.polygons().cloned().collect();
        prop_assert!(!all.is_empty());
        let outside = clip::area_outside(&all, &b.layout.fabric_polygons);
        // clipping rounds each cut point to a whole micrometre (≤ 0.71 µm off),
        // so at most the fabric's boundary length times that may poke out
        let boundary = b.layout.fabric_polygons.iter().map(|p| p.perimeter_mm()).sum::<f64>();
        prop_assert!(outside <= boundary * 0.000_708, "{} mm² outside the fabric in\n{}", outside, text);
        for p in &all {
            for v in &p.outer {
                let q = v.to_mm();
                // µm rounding may put a clipped vertex a micrometre outside a curved edge
                let inside = b.layout.fabric.contains(q)
                    || [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.0, 1.0)].iter().any(|(dx, dy)| b.layout.fabric.contains(q + glam::DVec2::new(dx * 0.002, dy * 0.002)));
                prop_assert!(inside, "vertex {} outside in\n{}", q, text);
            }
        }
        if !clip_mode {
            prop_assert!(b.layout.tiles.iter().all(|t| !t.clipped));
        }
    }

    #[test]
    fn mirroring_twice_is_the_identity(
        shape in 0usize..6, cx in -20.0f64..20.0, cy in -20.0f64..20.0, rot in 0.0f64..360.0,
        axis in 0usize..4, pivot in 0usize..3, a in (-10.0f64..10.0, -10.0f64..10.0), d in (0.1f64..10.0, -10.0f64..10.0),
    ) {
        let _budget = Budget::start();
        let spec = match axis {
            0 => "axis = \"x\"".to_string(),
            1 => "axis = \"y\"".to_string(),
            2 => "axis = \"both\"".to_string(),
            _ => format!("line = [[{:.3}, {:.3}], [{:.3}, {:.3}]]", a.0, a.1, a.0 + d.0, a.1 + d.1),
        };
        let pv = ["\"origin\"", "\"center\"", "[3.0, -2.0]"][pivot];
        let text = format!(
            "[primitive]\nshape = \"{}\"\nsize = 10.0\ncenter = [{cx:.3}, {cy:.3}]\nrotation = {rot:.3}\n\n[[rules]]\nrule = \"mirror\"\n{spec}\nkeep = false\npivot = {pv}\n",
            shape_name(shape)
        );
        let l = parse("prop.toml", &text).unwrap();
        let p = &l.pattern;
        let before = grammar::evaluate_upto(p, Some(0)).unwrap();
        let mut m = grammar::evaluate(p).unwrap();
        let tessera::pattern::Rule::Mirror(r) = &p.rules[0] else { unreachable!() };
        let ctx = grammar::Ctx { pattern: p, tol: 0.02, rule: 0 };
        rules::mirror::apply(r, &mut m, &ctx);
        for (x, y) in m.shapes[0].outline.anchors().iter().zip(before.shapes[0].outline.anchors()) {
            prop_assert!((*x - y).length() < 1e-9, "{} vs {}", x, y);
        }
        // and once is the reflection, worked out here: over the horizontal
        // line through the pivot (axis x), the vertical one (y), through
        // the pivot (both), or over the line; the same points, in the
        // order the image takes (a reflection turns a ring round)
        let once = grammar::evaluate(p).unwrap();
        prop_assert_eq!(once.shapes.len(), 1);
        let pivot = [Some(glam::DVec2::ZERO), None, Some(glam::DVec2::new(3.0, -2.0))][pivot];
        if let Some(o) = pivot.filter(|_| axis < 3).or((axis == 3).then_some(glam::DVec2::ZERO)) {
            let reflect = |q: glam::DVec2| match axis {
                0 => glam::DVec2::new(q.x, 2.0 * o.y - q.y),
                1 => glam::DVec2::new(2.0 * o.x - q.x, q.y),
                2 => 2.0 * o - q,
                _ => {
                    // the line as the file holds it, to three decimals
                    let r3 = |v: f64| (v * 1000.0).round() / 1000.0;
                    let p0 = glam::DVec2::new(r3(a.0), r3(a.1));
                    let u = (glam::DVec2::new(r3(a.0 + d.0), r3(a.1 + d.1)) - p0).normalize();
                    let v = q - p0;
                    p0 + 2.0 * u * v.dot(u) - v
                }
            };
            let want: Vec<glam::DVec2> = before.shapes[0].outline.anchors().iter().map(|&q| reflect(q)).collect();
            let got = once.shapes[0].outline.anchors();
            prop_assert_eq!(want.len(), got.len());
            for w in &want {
                prop_assert!(got.iter().any(|g| (*g - *w).length() < 1e-6), "{} is not an anchor of the image", w);
            }
        }
    }

    #[test]
    fn saved_patterns_load_back_equal(
        shape in 0usize..6, size in 1.0f64..50.0, count in 1u32..10, rot in -360.0f64..360.0, scale in 0.1f64..2.0,
        lattice in 0usize..4, alt in 0usize..5, alt_angle in 0.0f64..360.0, gap in 0.0f64..5.0,
        vary in proptest::option::of((0.0f64..30.0, 30.0f64..90.0, 0u64..u64::MAX)), fill in any::<bool>(),
    ) {
        let _budget = Budget::start();
        let text = pattern(shape, size, count, rot, scale, lattice, alt, alt_angle, gap, vary, fill);
        let once = parse("a.toml", &text).unwrap().pattern;
        let saved = to_toml(&once).unwrap();
        let twice = parse("b.toml", &saved).unwrap().pattern;
        prop_assert_eq!(&once, &twice);
        prop_assert_eq!(saved, to_toml(&twice).unwrap());
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(32), .. ProptestConfig::default() })]

    #[test]
    fn relief_meshes_are_always_closed(
        shape in 0usize..6, size in 4.0f64..15.0, count in 1u32..4, rot in 0.0f64..90.0, scale in 0.7f64..1.0,
        lattice in 0usize..4, alt in 0usize..5, gap in 0.0f64..3.0, fill in any::<bool>(),
        kind in 0usize..4, base in 0usize..3, trim_clip in any::<bool>(),
    ) {
        let _budget = Budget::start();
        let mut text = pattern(shape, size, count, rot, scale, lattice, alt, 180.0, gap, None, fill);
        text = text.replace("count = [3, 3]\n", &format!("trim = \"{}\"\n", if trim_clip { "clip" } else { "whole" }));
        text += "\n[tiling.fabric]\nshape = \"rect\"\nsize = [60.0, 45.0]\n";
        let relief = ["kind = \"extrude\"", "kind = \"loft\"\ntop_scale = 0.8", "kind = \"hollow\"\nwall = 0.3", "kind = \"hollow\"\nwall = 0.3\nopen_top = false"][kind];
        let base_toml = ["", "\nbase = \"region\"\nbase_thickness = 0.6", "\nbase = \"tile\""][base];
        text += &format!("\n[relief]\nheight = 2.0\n{relief}{base_toml}\n");
        let l = parse("prop.toml", &text).unwrap();
        let mut session = tessera::pipeline::Session::loaded(l);
        let b = session.built().unwrap();
        let m = session.mesh().unwrap();
        let r = tessera::mesh::check::check(&m);
        // a fabric 60 × 45 mm always holds tiles: an empty mesh is a failure
        prop_assert!(!m.triangles.is_empty(), "no mesh for\n{}", text);
        prop_assert!(r.watertight, "{} in\n{}", r, text);
        // the pieces the relief stands up: touching tiles merged into one
        // outline, else each tile's polygons on their own
        let pieces: Vec<Polygon> = if b.layout.is_merged() {
            clip::tidy(b.layout.polygons().cloned().collect())
        } else {
            b.layout.tiles.iter().flat_map(|t| clip::tidy(t.polygons.clone())).collect()
        };
        let area: f64 = pieces.iter().map(Polygon::area_mm2).sum();
        let outline: f64 = pieces.iter().map(Polygon::perimeter_mm).sum();
        // exact, but where rings touch at a point: then that piece is
        // pulled in by 1 µm (at most its outline length × 1 µm of area)
        let tol = 1e-6 * area.max(1.0) + 2.0 * outline * clip::UNTOUCH;
        let (h, wall) = (2.0f64, 0.3f64);
        let texture = match kind {
            // an extrusion is area × height
            0 => h * area,
            // a loft's every piece tapers to its outline scaled by s = 0.8
            // about its centroid, so each section at a fraction f of the
            // height is (1 − f(1 − s))² of the area: area × h × (1 + s +
            // s²) / 3 = 0.81333 × area × h
            1 => h * area * (1.0 + 0.8 + 0.64) / 3.0,
            // a hollow piece is solid but for its cavity, the piece shrunk
            // by the wall, from the floor (one wall up) to the top, or to
            // one wall under the top when it is closed: area × h − cavity
            // × (h − t) or × (h − 2t)
            _ => {
                let mut cavity = 0.0;
                for p in &pieces {
                    let rings: Vec<_> = p.rings().cloned().collect();
                    let c: f64 = clip::tidy(clip::offset_rings_clean(&rings, -wall, 2)).iter().map(Polygon::area_mm2).sum();
                    // shrinking by t takes off at most the band along the
                    // edges: outline × t, plus a sector of t²/2 per radian
                    // where the outline turns away from the solid (a hole
                    // turns a full 2π so: π t² each), whatever the shape
                    let away: f64 = p.rings().map(|r| turning_away(r)).sum();
                    let least = p.area_mm2() - p.perimeter_mm() * wall - away * wall * wall / 2.0;
                    prop_assert!(c >= least - 1e-3, "cavity {} of a piece of {} mm² and {} mm: least {}", c, p.area_mm2(), p.perimeter_mm(), least);
                    prop_assert!(c < p.area_mm2() || c == 0.0);
                    cavity += c;
                }
                h * area - cavity * if kind == 2 { h - wall } else { h - 2.0 * wall }
            }
        };
        let plate = match base {
            // a plate 0.6 mm thick under the fabric grown by 1 mm with
            // round corners: (60 + 2)(45 + 2) − (4 − π) × 1² mm², its
            // corner arcs within Clipper's arc tolerance
            1 => {
                let a = 62.0 * 47.0 - (4.0 - std::f64::consts::PI);
                let v = m.volume() - texture;
                prop_assert!((v - 0.6 * a).abs() <= tol + 0.6 * 0.02, "plate {} mm³ vs {} ({})", v, 0.6 * a, kind);
                None
            }
            // a plate 1 mm thick under each tile's hull grown by 1 mm: at
            // least the texture's own footprint, and at most the hulls'
            // grown areas added up (hull area + perimeter × 1 + π × 1²
            // each), which it equals where no two plates meet
            2 => {
                let mut most = 0.0;
                for t in &b.layout.tiles {
                    let pts: Vec<_> = t.polygons.iter().flat_map(|p| p.outer.iter().map(|q| q.to_mm())).collect();
                    let hull = tessera::geom::outline::convex_hull(pts);
                    let n = hull.len();
                    if n < 3 {
                        continue;
                    }
                    let (mut a2, mut per) = (0.0, 0.0);
                    for i in 0..n {
                        let (p, q) = (hull[i], hull[(i + 1) % n]);
                        a2 += p.perp_dot(q);
                        per += p.distance(q);
                    }
                    most += a2.abs() / 2.0 + per + std::f64::consts::PI;
                }
                Some((area, most))
            }
            _ => {
                prop_assert!((m.volume() - texture).abs() <= tol, "volume {} vs {} ({})", m.volume(), texture, kind);
                None
            }
        };
        if let Some((least, most)) = plate {
            let v = m.volume() - texture;
            prop_assert!(v >= least - tol && v <= most + tol, "plate {} mm³ outside [{}, {}] ({})", v, least, most, kind);
        }
    }
}

/// How far a ring (solid on its left: outers counter-clockwise, holes
/// clockwise) turns to the right, in radians, summed over its corners.
fn turning_away(r: &[tessera::units::IPoint]) -> f64 {
    let n = r.len();
    (0..n)
        .map(|i| {
            let (a, b, c) = (
                r[(i + n - 1) % n].to_mm(),
                r[i].to_mm(),
                r[(i + 1) % n].to_mm(),
            );
            let (u, v) = (b - a, c - b);
            (-u.perp_dot(v).atan2(u.dot(v))).max(0.0)
        })
        .sum()
}

/// One random transform rule as TOML.
fn transform_rule(kind: usize, a: f64, b: f64, pivot: usize) -> String {
    let pv = ["\"center\"", "\"origin\"", "\"each\"", "[3.0, -2.0]"][pivot % 4];
    match kind % 5 {
        0 => format!("rule = \"rotate\"\nangle = {:.3}\npivot = {pv}\n", a * 90.0),
        1 => format!(
            "rule = \"scale\"\nsx = {:.3}\nsy = {:.3}\npivot = {pv}\n",
            0.5 + a.abs(),
            0.5 + b.abs()
        ),
        2 => format!(
            "rule = \"skew\"\nhx = {:.3}\nhy = {:.3}\npivot = {pv}\n",
            a * 0.5,
            b * 0.5
        ),
        3 => format!(
            "rule = \"mirror\"\naxis = \"{}\"\npivot = {pv}\n",
            if a > 0.0 { "x" } else { "y" }
        ),
        _ => format!(
            "rule = \"repeat\"\ncount = 3\noffset = [{:.3}, {:.3}]\nrotate = {:.3}\nscale = {:.3}\npivot = {pv}\n",
            a * 10.0,
            b * 10.0,
            a * 40.0,
            0.8 + 0.1 * b
        ),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64), .. ProptestConfig::default() })]

    /// Every transform a rule makes is in the shape's trace: the steps'
    /// matrices times the base placement give the frame, and the unit
    /// primitive mapped by the frame is the outline (what the SCAD export
    /// relies on).
    #[test]
    fn traces_replay_every_transform(
        shape in 0usize..4,
        rules in proptest::collection::vec((0usize..5, -1.0f64..1.0, -1.0f64..1.0, 0usize..4), 0..5),
    ) {
        let _budget = Budget::start();
        let mut text = format!(
            "[primitive]\nshape = \"{}\"\nsize = 10.0\ncenter = [1.0, 2.0]\nrotation = 10.0\n",
            shape_name(shape)
        );
        for (k, a, b, p) in &rules {
            text.push_str("\n[[rules]]\n");
            text.push_str(&transform_rule(*k, *a, *b, *p));
        }
        let l = parse("trace.toml", &text).unwrap();
        let m = grammar::evaluate(&l.pattern).unwrap();
        for s in &m.shapes {
            let tessera::grammar::trace::Base::Primitive { place, .. } = s.trace.base else {
                panic!("a primitive's base")
            };
            let f = s.trace.steps_matrix() * place;
            let d = (f.matrix2 - s.frame.matrix2).abs().to_cols_array().into_iter().fold(0.0, f64::max)
                .max((f.translation - s.frame.translation).abs().max_element());
            prop_assert!(d < 1e-9, "frame {:?} vs trace {:?}", s.frame, f);
            let n = [4, 3, 6, 5][shape];
            for (q, u) in s.outline.anchors().iter().zip(tessera::grammar::build::unit_ngon(n)) {
                prop_assert!((*q - f.transform_point2(u)).length() < 1e-9);
            }
            // a rule that makes no copies leaves one step on the shape
            if rules.iter().all(|r| r.0 % 5 < 3) {
                prop_assert_eq!(s.trace.steps.len(), rules.len());
            }
        }
    }

    /// Rotations, scalings and skews about fixed points compose as the
    /// matrices the rules' help gives (θ counter-clockwise; λx, λy;
    /// x' = x + Hx·y, y' = y + Hy·x), each about its pivot p as
    /// q ↦ p + A(q − p): the outline's points are the primitive's under
    /// the product, worked out here apart from the engine's own matrices.
    #[test]
    fn transforms_about_fixed_points_are_the_help_s_matrices(
        shape in 0usize..4,
        rules in proptest::collection::vec((0usize..3, -1.0f64..1.0, -1.0f64..1.0, any::<bool>()), 1..5),
    ) {
        let _budget = Budget::start();
        let mut text = format!(
            "[primitive]\nshape = \"{}\"\nsize = 10.0\ncenter = [1.0, 2.0]\nrotation = 10.0\n",
            shape_name(shape)
        );
        // each rule as (2 × 2 matrix by rows, pivot)
        let mut steps: Vec<([f64; 4], (f64, f64))> = Vec::new();
        for &(k, a, b, fixed) in &rules {
            let (pv, p) = if fixed { ("[3.0, -2.0]", (3.0, -2.0)) } else { ("\"origin\"", (0.0, 0.0)) };
            text.push_str("\n[[rules]]\n");
            // the values as the file holds them (three decimals)
            let r3 = |v: f64| (v * 1000.0).round() / 1000.0;
            let m = match k {
                0 => {
                    let t = r3(a * 90.0);
                    text.push_str(&format!("rule = \"rotate\"\nangle = {t:.3}\npivot = {pv}\n"));
                    let (c, s) = (t.to_radians().cos(), t.to_radians().sin());
                    [c, -s, s, c]
                }
                1 => {
                    let (x, y) = (r3(0.5 + a.abs()), r3(0.5 + b.abs()));
                    text.push_str(&format!("rule = \"scale\"\nsx = {x:.3}\nsy = {y:.3}\npivot = {pv}\n"));
                    [x, 0.0, 0.0, y]
                }
                _ => {
                    let (x, y) = (r3(a * 0.5), r3(b * 0.5));
                    text.push_str(&format!("rule = \"skew\"\nhx = {x:.3}\nhy = {y:.3}\npivot = {pv}\n"));
                    [1.0, x, y, 1.0]
                }
            };
            steps.push((m, p));
        }
        let l = parse("xf.toml", &text).unwrap();
        let before = grammar::evaluate_upto(&l.pattern, Some(0)).unwrap();
        let after = grammar::evaluate(&l.pattern).unwrap();
        prop_assert_eq!(after.shapes.len(), 1);
        let apply = |q: glam::DVec2| {
            steps.iter().fold(q, |q, (m, p)| {
                let (x, y) = (q.x - p.0, q.y - p.1);
                glam::DVec2::new(p.0 + m[0] * x + m[1] * y, p.1 + m[2] * x + m[3] * y)
            })
        };
        let (b0, a0) = (before.shapes[0].outline.anchors(), after.shapes[0].outline.anchors());
        prop_assert_eq!(b0.len(), a0.len());
        for (u, q) in b0.iter().zip(&a0) {
            let want = apply(*u);
            prop_assert!((*q - want).length() < 1e-9 * (1.0 + want.length()), "{} vs {}", q, want);
        }
    }
}
