//! The aperiodic tilings through the whole program: Penrose's rhombs and
//! the hat, laid the same way each time, each tile labelled in `info` and
//! the SVG, variations limited to one label, a patch grown to cover a
//! garment-sized fabric with no hole, and the keys that go with them.
//! (The tilings' own geometry, the substitution counts, the edge sharing
//! and the overlaps, is tested beside it in `src/tiling/aperiodic`.)

use glam::DVec2;
use tessera::geom::clip;
use tessera::geom::poly::{Polygon, ring_from_mm};
use tessera::pattern::load::load;
use tessera::pattern::rule::Region;
use tessera::pattern::sections::TileLabel;

mod common;

fn fixture(name: &str) -> std::path::PathBuf {
    common::fixture(&format!("{name}.toml"))
}

fn built(name: &str) -> (tessera::pattern::Pattern, tessera::design::Built) {
    let p = load(Some(&fixture(name))).unwrap().pattern;
    let b = tessera::design::build_pattern(&p).unwrap();
    (p, b)
}

fn svg(name: &str) -> String {
    let a = common::tessera()
        .arg("export")
        .arg(fixture(name))
        .args(["-o", "-"])
        .assert()
        .success();
    String::from_utf8(a.get_output().stdout.clone()).unwrap()
}

/// The SVG's cells of one kind, and its tiles of one label.
fn count(svg: &str, attr: &str, value: &str) -> usize {
    svg.matches(&format!("{attr}=\"{value}\"")).count()
}

#[test]
fn the_layouts_repeat_and_every_tile_carries_its_label() {
    for (name, labels) in [
        ("penrose", ["thick", "thin"]),
        ("hat", ["hat", "hat-reflected"]),
    ] {
        let (_, a) = built(name);
        let (_, b) = built(name);
        assert_eq!(a.layout, b.layout, "{name}: the same file, the same tiles");
        assert_eq!(svg(name), svg(name), "{name}: the same SVG");
        let out = common::tessera()
            .args(["info", "--json"])
            .arg(fixture(name))
            .assert()
            .success();
        let j: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
        let ap = &j["layout"]["aperiodic"];
        assert_eq!(ap["kind"], name);
        let s = svg(name);
        let mut printed = 0;
        for l in labels {
            let n = &ap["tiles"][l];
            // the cells group draws every tile over the fabric, the tiles
            // group the ones that carry a motif
            assert_eq!(
                count(&s, "data-kind", l) as u64,
                n["over_fabric"],
                "{name} {l}"
            );
            assert_eq!(
                count(&s, "data-label", l) as u64,
                n["printed"],
                "{name} {l}"
            );
            assert!(n["printed"].as_u64().unwrap() > 5, "{name} {l}: {n}");
            printed += n["printed"].as_u64().unwrap();
        }
        assert_eq!(printed as usize, a.layout.tiles.len());
        assert!(a.layout.tiles.iter().all(|t| t.label.is_some()));
    }
}

#[test]
fn a_variation_on_one_label_changes_only_its_tiles() {
    // Penrose: the thin rhombs' wedges at 0.8 of the thick ones' size, so
    // 0.64 of their area; the wedge is whole (trim = "whole")
    let (_, b) = built("penrose");
    let area = |l: TileLabel| -> Vec<f64> {
        b.layout
            .tiles
            .iter()
            .filter(|t| t.label == Some(l))
            .map(|t| t.polygons.iter().map(Polygon::area_mm2).sum())
            .collect()
    };
    let (thick, thin) = (area(TileLabel::Thick), area(TileLabel::Thin));
    for a in &thin {
        assert!(
            (a / thick[0] - 0.64).abs() < 0.01,
            "{a} against {}",
            thick[0]
        );
    }
    // (to the µm each turned copy is rounded to)
    for a in &thick {
        assert!(
            (a / thick[0] - 1.0).abs() < 1e-3,
            "{a} against {}",
            thick[0]
        );
    }
    // hats: the reflected ones 2.2 mm tall, the others the relief's own
    let (p, b) = built("hat");
    for t in &b.layout.tiles {
        match t.label {
            Some(TileLabel::HatReflected) => assert_eq!(t.height, Some(2.2)),
            _ => assert_eq!(t.height, None),
        }
    }
    let mesh = tessera::relief::build(&b.layout, &p.relief).unwrap();
    assert!((mesh.bbox().1.z - 2.2).abs() < 1e-6);
}

#[test]
fn a_patch_covers_a_garment_sized_fabric_without_a_hole() {
    // a metre square of each: the tiles over the fabric leave none of it
    // uncovered, and a thousand or more come out
    for (name, edge) in [("penrose", 40.0), ("hat", 8.0)] {
        let mut p = load(Some(&fixture(name))).unwrap().pattern;
        p.tiling.fabric = Region::rect([0.0, 0.0], [1000.0, 1000.0]);
        p.tiling.edge = Some(edge);
        let b = tessera::design::build_pattern(&p).unwrap();
        let g = b.layout.aperiodic.as_ref().unwrap();
        let tiles: Vec<Polygon> = g
            .outlines
            .iter()
            .map(|(_, _, o)| Polygon {
                outer: ring_from_mm(o),
                holes: Vec::new(),
            })
            .collect();
        assert!(tiles.len() > 500, "{name}: {}", tiles.len());
        let fabric = Polygon {
            outer: ring_from_mm(&[
                DVec2::ZERO,
                DVec2::new(1000.0, 0.0),
                DVec2::splat(1000.0),
                DVec2::new(0.0, 1000.0),
            ]),
            holes: Vec::new(),
        };
        let all = clip::union_polygons(&tiles);
        let open = clip::area_outside(std::slice::from_ref(&fabric), &all);
        assert!(open < 1.0, "{name}: {open} mm² of the fabric in no tile");
        // and no tile lies over another: their areas add up to the union's
        let sum: f64 = tiles.iter().map(Polygon::area_mm2).sum();
        let union: f64 = all.iter().map(Polygon::area_mm2).sum();
        assert!(
            (sum - union).abs() < 1e-4 * sum,
            "{name}: {sum} against {union}"
        );
    }
}

#[test]
fn check_fix_lengthens_an_edge_too_short_for_the_gap() {
    let d = tempfile::tempdir().unwrap();
    let bad = d.path().join("penrose.toml");
    let text = std::fs::read_to_string(fixture("penrose")).unwrap();
    std::fs::write(&bad, text.replace("gap = 2.0\n", "gap = 2.0\nedge = 8.0\n")).unwrap();
    let a = common::tessera().arg("check").arg(&bad).assert().code(1);
    let out = String::from_utf8_lossy(&a.get_output().stdout).to_string();
    assert!(out.contains("lengthen the edge to"), "{out}");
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
    assert!(p.tiling.edge.unwrap() > 8.0);
    // the comments are kept
    let kept = std::fs::read_to_string(&fixed).unwrap();
    assert!(kept.contains("# Penrose's P3 tiling"), "{kept}");
}

/// The keys that do not go together are located errors with a help line.
#[test]
fn keys_that_do_not_go_together_are_located_errors() {
    let d = tempfile::tempdir().unwrap();
    let penrose = std::fs::read_to_string(fixture("penrose")).unwrap();
    let hat = std::fs::read_to_string(fixture("hat")).unwrap();
    let cases = [
        (
            penrose.replace("gap = 2.0\n", "gap = 2.0\nsymmetry = \"p4\"\n"),
            "`symmetry` goes with kind = \"lattice\"",
            "remove `symmetry`",
        ),
        (
            penrose.replace("gap = 2.0\n", "gap = 2.0\ncount = [3, 3]\n"),
            "`count` goes with kind = \"lattice\"",
            "remove `count`",
        ),
        (
            penrose.replace("kind = \"penrose\"\n", ""),
            "`on` goes with a tiling of tiles",
            "kind = \"penrose\"",
        ),
        (
            hat.replace("on = \"hat-reflected\"", "on = \"thin\""),
            "on = \"thin\" is not a label of a hat tiling",
            "on = \"hat\" or \"hat-reflected\"",
        ),
        (
            penrose.replace("gap = 2.0\n", "gap = 2.0\nedge = 0.1\n"),
            "edge = 0.1 mm is out of range",
            "0.5 ≤ edge",
        ),
        (
            penrose.replace("kind = \"penrose\"", "kind = \"isohedral\""),
            "an isohedral tiling needs `type`",
            "type = 1 to 93 but for 19, 35, 48, 60, 63, 65, 70, 75, 80, 87, 89, 92",
        ),
        (
            std::fs::read_to_string(fixture("default"))
                .unwrap()
                .replace("gap = 2.0\n", "gap = 2.0\nedge = 5.0\n"),
            "`edge` goes with a tiling of tiles",
            "set kind = \"isohedral\", \"penrose\" or \"hat\"",
        ),
    ];
    let cases: Vec<(String, Vec<&str>)> = cases
        .into_iter()
        .map(|(text, message, help)| (text, vec![message, help]))
        .collect();
    common::refused_with(d.path(), &cases);
}

#[test]
fn an_aperiodic_tiling_slices_each_tile_as_an_object() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("hat.gcode");
    common::tessera()
        .arg("slice")
        .arg(fixture("hat"))
        .args(["--printer", "klipper", "-o"])
        .arg(&out)
        .assert()
        .success();
    let g = std::fs::read_to_string(&out).unwrap();
    let (_, b) = built("hat");
    let defined = g.matches("EXCLUDE_OBJECT_DEFINE").count();
    assert_eq!(defined, b.layout.tiles.len(), "one object a tile");
}

#[test]
fn the_aperiodic_fixtures_pass_check_as_committed() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for f in [
        "fixtures/penrose.toml",
        "fixtures/hat.toml",
        "fixtures/piece-yoke-hat.toml",
        "scad-reference/penrose.toml",
        "scad-reference/hat.toml",
    ] {
        let a = common::tessera().arg("check").arg(root.join(f)).assert();
        let out = String::from_utf8_lossy(&a.get_output().stdout).to_string();
        a.success();
        assert!(out.contains("printable: no violations"), "{f}: {out}");
    }
}
