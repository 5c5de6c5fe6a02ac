//! The 17 wallpaper groups on the geometry: each fixture's printed region
//! is left as it was by every operation `info --json` reports for it (the
//! symmetric difference inside an inner window under 0.5 % of the
//! window), and the operation a glide is not: the same reflection without
//! its half-cell slide moves the print.

use glam::{DAffine2, DVec2};
use tessera::geom::clip;
use tessera::geom::poly::{Polygon, ring_from_mm};
use tessera::pattern::load::load;
use tessera::pattern::rule::Region;
use tessera::tiling::symmetry::Cell;

mod common;

const GROUPS: [&str; 17] = [
    "p1", "p2", "pm", "pg", "cm", "pmm", "pmg", "pgg", "cmm", "p4", "p4m", "p4g", "p3", "p3m1",
    "p31m", "p6", "p6m",
];

/// Fixture `wallpaper-G`, laid over a fabric large enough for an inner
/// window a few cells wide: its print, the window and the operations.
fn laid(
    g: &str,
) -> (
    Vec<Polygon>,
    Vec<Polygon>,
    Vec<DAffine2>,
    tessera::tiling::symmetry::Laid,
) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(format!("wallpaper-{g}.toml"));
    let mut p = load(Some(&path)).unwrap().pattern;
    p.tiling.fabric = Region::rect([0.0, 0.0], [640.0, 640.0]);
    let b = tessera::design::build_pattern(&p).unwrap();
    let s = b.layout.symmetry.expect("a symmetry");
    let print: Vec<Polygon> = b.layout.polygons().cloned().collect();
    // away from the fabric's edge by a cell and a motif: the edge's
    // missing copies are no asymmetry of the group
    let r = b.layout.motif.bbox.size().length();
    let margin = s.cell.a.length() + s.cell.b.length() + r;
    let lo = DVec2::splat(margin);
    let hi = DVec2::splat(640.0 - margin);
    assert!(hi.x - lo.x > 100.0, "{g}: the window is too small");
    let window = vec![Polygon {
        outer: ring_from_mm(&[lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)]),
        holes: Vec::new(),
    }];
    (print, window, s.operations(), s)
}

/// The share of the window where the print and its image under `m`
/// differ: `m` (an operation reduced into the cell, about a corner of the
/// print) taken with the lattice step that keeps the window's centre
/// nearest to where it was, so that the image covers the window.
/// (`cell` none: `m` as it is.)
fn moved(print: &[Polygon], window: &[Polygon], m: &DAffine2, cell: Option<&Cell>) -> f64 {
    let area = |p: &[Polygon]| p.iter().map(Polygon::area_mm2).sum::<f64>();
    let c = window[0].bbox().center();
    let m = match cell {
        Some(cell) => {
            let f = cell.fraction(c - m.transform_point2(c));
            DAffine2::from_translation(cell.point(f.round())) * *m
        }
        None => *m,
    };
    let image: Vec<Polygon> = print.iter().map(|q| q.transformed(&m)).collect();
    let a = clip::intersect(print, window);
    let b = clip::intersect(&clip::union_polygons(&image), window);
    let both = clip::intersect(&a, &b);
    (area(&a) + area(&b) - 2.0 * area(&both)) / area(window)
}

#[test]
fn every_groups_print_is_invariant_under_its_operations() {
    for g in GROUPS {
        let (print, window, ops, s) = laid(g);
        assert_eq!(ops.len(), s.group.order(), "{g}");
        for (k, m) in ops.iter().enumerate() {
            let d = moved(&print, &window, m, Some(&s.cell.primitive(s.group)));
            assert!(
                d < 0.005,
                "{g}: operation {k} moves {:.2} % of the window",
                d * 100.0
            );
        }
        // and the lattice's translations; half of one is none (the
        // print would have a smaller cell)
        let half = moved(
            &print,
            &window,
            &DAffine2::from_translation(s.cell.a * 0.5),
            None,
        );
        assert!(
            half > 0.02 || s.group.system() == tessera::tiling::symmetry::System::Centred,
            "{g}: half a cell moves only {:.2} %",
            half * 100.0
        );
        for t in [s.cell.a, s.cell.b] {
            let d = moved(&print, &window, &DAffine2::from_translation(t), None);
            assert!(d < 0.005, "{g}: a cell's step moves {:.2} %", d * 100.0);
        }
    }
}

/// A glide is no mirror: pg's glide without its slide along the axis (the
/// mirror through the same line) moves the print, and so does half a
/// cell's step; the test above would fail were the group's glide
/// replaced by the mirror.
#[test]
fn a_glide_without_its_slide_moves_the_print() {
    for g in ["pg", "pgg", "pmg", "p4g"] {
        let (print, window, ops, s) = laid(g);
        // a glide: a reflection that no lattice shift makes fix a line
        let prim = s.cell.primitive(s.group);
        let glides: Vec<&DAffine2> = ops
            .iter()
            .filter(|m| {
                let l = m.matrix2;
                l.determinant() < 0.0
                    && (-2..=2).all(|i| {
                        (-2..=2).all(|j| {
                            let n =
                                DAffine2::from_translation(prim.a * i as f64 + prim.b * j as f64)
                                    * **m;
                            (n * n).translation.length() > 1e-6
                        })
                    })
            })
            .collect();
        assert!(!glides.is_empty(), "{g} has glides");
        for m in glides {
            let slide = (*m * *m).translation * 0.5;
            let mirror = DAffine2::from_translation(-slide) * *m;
            let d = moved(&print, &window, &mirror, Some(&prim));
            assert!(
                d > 0.02,
                "{g}: the glide's mirror moves only {:.2} %",
                d * 100.0
            );
            assert!(moved(&print, &window, m, Some(&prim)) < 0.005);
        }
    }
}

fn fixture_text(g: &str) -> String {
    std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("fixtures")
            .join(format!("wallpaper-{g}.toml")),
    )
    .unwrap()
}

/// `check --fix` mends a group's layout as any other: p6 at a gap of
/// 0.5 mm (under the 1 mm limit) fixed into a file that passes, still p6.
#[test]
fn check_fix_mends_a_groups_gap() {
    let d = tempfile::tempdir().unwrap();
    let bad = d.path().join("p6.toml");
    std::fs::write(&bad, fixture_text("p6").replace("gap = 2.0", "gap = 0.5")).unwrap();
    common::tessera().arg("check").arg(&bad).assert().code(1);
    let fixed = d.path().join("fixed.toml");
    common::tessera()
        .args(["check", "--fix", "-o"])
        .arg(&fixed)
        .arg(&bad)
        .assert()
        .success();
    common::tessera()
        .arg("check")
        .arg(&fixed)
        .assert()
        .success();
    let p = load(Some(&fixed)).unwrap().pattern;
    assert_eq!(p.tiling.symmetry.name(), "p6");
    assert!(p.tiling.gap >= 1.0);
}

/// The keys that do not go together are located errors with a help line.
#[test]
fn keys_a_group_fixes_or_refuses_are_located_errors() {
    let d = tempfile::tempdir().unwrap();
    let cases = [
        (
            "p4",
            "trim = \"whole\"\ncell = [30, 40]",
            "p4 needs equal sides",
            "cell = [30, 30]",
        ),
        (
            "p4m",
            "trim = \"whole\"\ncell_angle = 80",
            "p4m fixes the cell angle at 90°",
            "only p1 and p2",
        ),
        (
            "p2",
            "trim = \"whole\"\nalternate = \"mirror_rows\"",
            "alternate does not go with",
            "remove `alternate`",
        ),
        (
            "p6",
            "trim = \"whole\"\nlattice = \"brick\"",
            "disagrees",
            "remove `lattice`",
        ),
        (
            "p1",
            "trim = \"whole\"\ncell_angle = 170",
            "out of range",
            "20° ≤ cell_angle ≤ 160°",
        ),
    ];
    for (g, extra, message, help) in cases {
        let f = d.path().join(format!("{g}.toml"));
        std::fs::write(&f, fixture_text(g).replace("trim = \"whole\"", extra)).unwrap();
        let a = common::tessera().arg("check").arg(&f).assert().code(2);
        let e = String::from_utf8_lossy(&a.get_output().stderr).to_string();
        assert!(e.contains(message) && e.contains(help), "{g}: {e}");
        assert!(
            e.contains(&format!("{}:", f.display())),
            "{g}: located in the file: {e}"
        );
    }
    // cell without a group
    let f = d.path().join("plain.toml");
    std::fs::write(
        &f,
        fixture_text("p1").replace("symmetry = \"p1\"", "cell = [20, 20]"),
    )
    .unwrap();
    let a = common::tessera().arg("check").arg(&f).assert().code(2);
    let e = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    assert!(e.contains("`cell` goes with a symmetry group"), "{e}");
}
