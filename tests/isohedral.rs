//! Isohedral tilings through the whole program: a tile count worked out
//! by hand, neighbours that share every edge exactly (J, U and S edges
//! bent), the tiles covering the plane once, the `tile` primitive lying
//! on its tile, each tile's aspect in the SVG and `info`, and the keys
//! that go with the kind.

use std::collections::HashMap;

use glam::DVec2;
use tessera::geom::clip;
use tessera::geom::isohedral::{Prototile, types};
use tessera::geom::poly::{BBox, Polygon, ring_from_mm};
use tessera::pattern::load::load;

mod common;

fn fixture(name: &str) -> std::path::PathBuf {
    common::fixture(&format!("{name}.toml"))
}

fn pattern(text: &str) -> tessera::pattern::Pattern {
    tessera::pattern::load::parse("ih.toml", text)
        .unwrap()
        .pattern
}

/// Squares of IH76 (plain squares, one aspect), filled and inset by half
/// the gap, on a `w` × `h` mm fabric.
fn squares(edge: f64, gap: f64, w: f64, h: f64) -> String {
    format!(
        "[primitive]\nshape = \"tile\"\npaint = \"fill\"\n\n[tiling]\nkind = \"isohedral\"\ntype = 76\nedge = {edge}\ngap = {gap}\ntrim = \"whole\"\n\n[tiling.fabric]\nshape = \"rect\"\nsize = [{w}, {h}]\n\n[relief]\nheight = 1.0\n"
    )
}

#[test]
fn squares_of_ten_mm_on_a_fabric_of_100_by_60_are_60_tiles_of_81_mm2() {
    // the tiling's origin is the fabric's centre (50, 30), and a square's
    // centre is its middle: centres at 50 ± 5, 15, … and 30 ± 5, 15, 25,
    // so 10 columns and 6 rows of whole tiles fill the fabric exactly,
    // each (10 − 1)² = 81 mm² once inset by half a 1 mm gap
    let p = pattern(&squares(10.0, 1.0, 100.0, 60.0));
    let b = tessera::design::build_pattern(&p).unwrap();
    assert_eq!(b.layout.tiles.len(), 60);
    for t in &b.layout.tiles {
        let a: f64 = t.polygons.iter().map(Polygon::area_mm2).sum();
        assert!((a - 81.0).abs() < 1e-3, "{a}");
        let c = t.center;
        let on_grid = |v: f64| ((v - 5.0) / 10.0 - ((v - 5.0) / 10.0).round()).abs() < 1e-6;
        assert!(on_grid(c.x) && on_grid(c.y), "a centre off the grid: {c}");
    }
    // 4,860 mm² of 6,000: 81 %
    let s = tessera::measure::stats::stats(&b.layout, 1);
    assert!((s.coverage - 0.81).abs() < 1e-6, "{}", s.coverage);
}

/// The outline of tile `m` split into its edges at the prototile's
/// corners, each a polyline in mm, run anticlockwise about the tile (a
/// mirrored tile's the other way round).
fn edges(p: &Prototile, edge: f64, m: &glam::DAffine2) -> Vec<Vec<DVec2>> {
    let n = p.outline.len();
    let at: Vec<usize> = p
        .corners
        .iter()
        .map(|c| {
            (0..n)
                .min_by(|&a, &b| {
                    (p.outline[a] - *c)
                        .length()
                        .total_cmp(&(p.outline[b] - *c).length())
                })
                .unwrap()
        })
        .collect();
    let mut out = Vec::new();
    for k in 0..at.len() {
        let (a, b) = (at[k], at[(k + 1) % at.len()]);
        let mut e = Vec::new();
        let mut i = a;
        loop {
            e.push(m.transform_point2(p.outline[i] * edge));
            if i == b {
                break;
            }
            i = (i + 1) % n;
        }
        if m.matrix2.determinant() < 0.0 {
            e.reverse();
        }
        out.push(e);
    }
    out
}

/// An edge's ends to a tenth of a micrometre, and the edges that have them.
type Ends = ((i64, i64), (i64, i64));

fn key(q: DVec2) -> (i64, i64) {
    ((q.x * 1e4).round() as i64, (q.y * 1e4).round() as i64)
}

/// Every edge of every tile near the window's middle is another tile's,
/// run the other way, point for point; and the tiles over the window
/// cover it once.
fn fits(p: &Prototile, what: &str) {
    let edge = 10.0;
    let window = BBox {
        min: DVec2::splat(-60.0),
        max: DVec2::splat(60.0),
    };
    let frames = p.frames(edge, DVec2::ZERO, &window);
    let mut by_end: HashMap<Ends, Vec<Vec<DVec2>>> = HashMap::new();
    for (_, m) in &frames {
        for e in edges(p, edge, m) {
            by_end
                .entry((key(e[0]), key(*e.last().unwrap())))
                .or_default()
                .push(e);
        }
    }
    let inner = 60.0 - 2.5 * p.radius() * edge;
    let mut checked = 0;
    for (_, m) in &frames {
        if m.translation.length() > inner {
            continue;
        }
        for e in edges(p, edge, m) {
            let back = by_end
                .get(&(key(*e.last().unwrap()), key(e[0])))
                .unwrap_or_else(|| panic!("{what}: an edge at {} with no neighbour", e[0]));
            let matched = back.iter().any(|f| {
                f.len() == e.len()
                    && f.iter()
                        .rev()
                        .zip(&e)
                        .all(|(a, b)| (*a - *b).length() < 1e-6)
            });
            assert!(matched, "{what}: the neighbour's edge at {} differs", e[0]);
            checked += 1;
        }
    }
    assert!(checked >= 20, "{what}: {checked} edges");
    // once over: the tiles' areas in the window add up to the window's
    let win = Polygon {
        outer: ring_from_mm(&[
            window.min,
            DVec2::new(window.max.x, window.min.y),
            window.max,
            DVec2::new(window.min.x, window.max.y),
        ]),
        holes: Vec::new(),
    };
    let tiles: Vec<Polygon> = frames
        .iter()
        .map(|(_, m)| {
            let mut ring: Vec<DVec2> = p
                .outline
                .iter()
                .map(|q| m.transform_point2(*q * edge))
                .collect();
            // anticlockwise again where the tile is mirrored
            if m.matrix2.determinant() < 0.0 {
                ring.reverse();
            }
            Polygon {
                outer: ring_from_mm(&ring),
                holes: Vec::new(),
            }
        })
        .collect();
    let each: f64 = tiles
        .iter()
        .map(|t| {
            clip::intersect(std::slice::from_ref(t), std::slice::from_ref(&win))
                .iter()
                .map(Polygon::area_mm2)
                .sum::<f64>()
        })
        .sum();
    assert!(
        (each - 14400.0).abs() < 0.05,
        "{what}: the tiles cover {each} mm² of 14400"
    );
}

#[test]
fn neighbours_share_their_bent_edges_exactly_and_cover_the_plane_once() {
    // J edges leaning (IH7, three aspects turned), U edges arching twice
    // (IH73, aspects a quarter turn apart), S edges waving (IH84, turned
    // half round), and mirrored aspects (IH2)
    for (ty, curve) in [(7, 0.2), (73, 0.25), (84, 0.3), (41, 0.2), (2, 0.15)] {
        let p = Prototile::new(ty, None, curve).unwrap();
        fits(&p, &format!("IH{ty} curve {curve}"));
    }
    // and every type straight at its own parameters
    for &ty in types() {
        let p = Prototile::new(ty, None, 0.0).unwrap();
        fits(&p, &format!("IH{ty}"));
    }
}

#[test]
fn the_edge_kinds_are_the_types_own() {
    let kinds = |ty: usize| -> Vec<&str> {
        Prototile::new(ty, None, 0.0)
            .unwrap()
            .edges
            .iter()
            .map(|e| e.name())
            .collect()
    };
    assert_eq!(kinds(73), ["U"; 4]);
    assert_eq!(kinds(84), ["S"; 3]);
    assert_eq!(kinds(7), ["J"; 6]);
    assert_eq!(kinds(76), ["I"; 4]);
    // a U edge is the same mirrored across its middle, an S edge the same
    // turned half round about it
    let u = Prototile::new(73, None, 0.25).unwrap();
    let s = Prototile::new(84, None, 0.3).unwrap();
    for (p, mirror) in [(&u, true), (&s, false)] {
        let id = glam::DAffine2::IDENTITY;
        for e in edges(p, 1.0, &id) {
            let (a, b) = (e[0], *e.last().unwrap());
            let mid = (a + b) * 0.5;
            let along = (b - a).normalize();
            for (q, r) in e.iter().zip(e.iter().rev()) {
                let image = if mirror {
                    // across the perpendicular bisector
                    *q - along * 2.0 * (*q - mid).dot(along)
                } else {
                    mid * 2.0 - *q
                };
                assert!((image - *r).length() < 1e-9, "{image} against {r}");
            }
        }
    }
}

#[test]
fn the_tile_primitive_lies_on_its_tile_and_the_svg_names_each_aspect() {
    let name = "isohedral-s";
    let p = load(Some(&fixture(name))).unwrap().pattern;
    let b = tessera::design::build_pattern(&p).unwrap();
    let g = b.layout.aperiodic.as_ref().unwrap();
    let proto = g.prototile.as_ref().unwrap();
    assert_eq!((proto.ty, proto.aspects.len()), (84, 2));
    // every printed tile lies inside one cell, inset by half the gap (and
    // the rounding, less than 0.6 mm more)
    let cells: Vec<Polygon> = g
        .outlines
        .iter()
        .map(|(_, _, o)| Polygon {
            outer: ring_from_mm(o),
            holes: Vec::new(),
        })
        .collect();
    for t in &b.layout.tiles {
        let a: f64 = t.polygons.iter().map(Polygon::area_mm2).sum();
        let home = cells
            .iter()
            .find(|c| clip::area_outside(&t.polygons, std::slice::from_ref(c)) < 1e-6)
            .unwrap_or_else(|| panic!("a tile at {} in no cell", t.center));
        let shrunk = clip::offset_polygons(std::slice::from_ref(home), -0.6 - 0.6);
        let band = home.area_mm2() - a;
        assert!(band > 0.0);
        assert!(
            clip::area_outside(std::slice::from_ref(&shrunk[0]), &t.polygons) < 1e-3,
            "the tile at {} is smaller than its cell less 1.2 mm",
            t.center
        );
    }
    let out = common::tessera()
        .arg("export")
        .arg(fixture(name))
        .args(["-o", "-"])
        .assert()
        .success();
    let svg = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let tiles = svg.matches("data-kind=\"tile\"").count();
    assert_eq!(tiles, g.outlines.len());
    let a0 = svg.matches("data-kind=\"tile\" data-aspect=\"0\"").count();
    let a1 = svg.matches("data-kind=\"tile\" data-aspect=\"1\"").count();
    assert_eq!(a0 + a1, tiles);
    assert!(a0 > 10 && a1 > 10, "{a0} and {a1}");
    // info names the type, its edges and aspects
    let out = common::tessera()
        .args(["info", "--json"])
        .arg(fixture(name))
        .assert()
        .success();
    let j: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let ih = &j["layout"]["aperiodic"];
    assert_eq!(ih["kind"], "isohedral");
    assert_eq!(ih["isohedral"]["type"], 84);
    assert_eq!(ih["isohedral"]["edges"], serde_json::json!(["S", "S", "S"]));
    assert_eq!(ih["isohedral"]["aspects"], 2);
}

#[test]
fn a_motif_turns_and_mirrors_with_its_tile() {
    // IH7's three aspects are turns of 120°: the dot drawn off the
    // motif's origin lies off each tile's centre in three directions
    let p = load(Some(&fixture("isohedral-j"))).unwrap().pattern;
    let b = tessera::design::build_pattern(&p).unwrap();
    let mut turns: Vec<i64> = b
        .layout
        .tiles
        .iter()
        .map(|t| (t.rotation.rem_euclid(360.0)).round() as i64 % 360)
        .collect();
    turns.sort();
    turns.dedup();
    assert_eq!(turns.len(), 3, "{turns:?}");
    for w in turns.windows(2) {
        assert_eq!(w[1] - w[0], 120);
    }
    // IH73's two aspects are a quarter turn apart
    let p = load(Some(&fixture("isohedral-u"))).unwrap().pattern;
    let b = tessera::design::build_pattern(&p).unwrap();
    let mut turns: Vec<i64> = b
        .layout
        .tiles
        .iter()
        .map(|t| t.rotation.rem_euclid(360.0).round() as i64 % 360)
        .collect();
    turns.sort();
    turns.dedup();
    assert_eq!(turns, [0, 90]);
    // IH2's are mirror images: half its tiles are mirrored
    let text = squares(10.0, 1.0, 200.0, 120.0).replace("type = 76", "type = 2");
    let b = tessera::design::build_pattern(&pattern(&text)).unwrap();
    let mirrored = b.layout.tiles.iter().filter(|t| t.mirrored).count();
    let n = b.layout.tiles.len();
    assert!(
        n > 20 && mirrored.abs_diff(n - mirrored) <= n / 5,
        "{mirrored} of {n}"
    );
}

#[test]
fn keys_that_do_not_go_together_are_located_errors() {
    let d = tempfile::tempdir().unwrap();
    let s = std::fs::read_to_string(fixture("isohedral-s")).unwrap();
    let j = std::fs::read_to_string(fixture("isohedral-j")).unwrap();
    let cases = [
        (
            s.replace("type = 84", "type = 19"),
            "type = 19 is not one of the 81 isohedral types",
            "type = 1 to 93 but for 19, 35",
            "tiling.type",
        ),
        (
            s.replace("type = 84", "type = 84\nparameters = [0.5]"),
            "IH84 has 2 parameters, and 1 was given",
            "parameters = [0.5, 0.196417]",
            "tiling.parameters",
        ),
        (
            s.replace("type = 84", "type = 84\nparameters = [0.5, 9.0]"),
            "parameter 2 = 9 is out of range",
            "each parameter ≤ 4",
            "tiling.parameters[1]",
        ),
        (
            s.replace("curve = 0.3", "curve = 0.9"),
            "curve = 0.9 is out of range",
            "curve ≤ 0.4",
            "tiling.curve",
        ),
        (
            s.replace("kind = \"isohedral\"", "kind = \"hat\""),
            "the `tile` primitive is an isohedral tiling's tile",
            "set [tiling] kind = \"isohedral\"",
            "primitive.shape",
        ),
        (
            j.replace("kind = \"isohedral\"\n", ""),
            "`type` goes with kind = \"isohedral\"",
            "set kind = \"isohedral\", or remove `type`",
            "tiling.type",
        ),
        (
            s.replace("gap = 1.2", "gap = 1.2\nalternate = \"mirror_rows\""),
            "`alternate` goes with kind = \"lattice\"",
            "an isohedral tiling takes `type`, `parameters`, `curve`",
            "tiling.alternate",
        ),
        (
            s.replace("paint = \"fill\"", "paint = \"fill\"\nsize = 5.0"),
            "`size` does not apply to a tile",
            "a tile takes its place and size from the tiling",
            "primitive.size",
        ),
    ];
    let cases: Vec<(String, Vec<&str>)> = cases
        .into_iter()
        .map(|(text, message, help, at)| (text, vec![message, help, at]))
        .collect();
    common::refused_with(d.path(), &cases);
}

#[test]
fn the_isohedral_fixtures_pass_check_and_slice_each_tile_as_an_object() {
    let d = tempfile::tempdir().unwrap();
    for name in ["isohedral-j", "isohedral-s", "isohedral-u"] {
        common::tessera()
            .arg("check")
            .arg(fixture(name))
            .assert()
            .success();
    }
    let out = d.path().join("u.gcode");
    common::tessera()
        .arg("slice")
        .arg(fixture("isohedral-u"))
        .args(["--printer", "klipper", "-o"])
        .arg(&out)
        .assert()
        .success();
    let g = std::fs::read_to_string(&out).unwrap();
    let p = load(Some(&fixture("isohedral-u"))).unwrap().pattern;
    let b = tessera::design::build_pattern(&p).unwrap();
    assert_eq!(
        g.matches("EXCLUDE_OBJECT_DEFINE").count(),
        b.layout.tiles.len()
    );
}
