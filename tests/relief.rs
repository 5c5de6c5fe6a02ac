//! Relief meshes: closed-form volumes, the manifold property on every
//! fixture, and mesh files out and back in.

use std::path::PathBuf;

mod common;

use tessera::design::build;
use tessera::mesh::{Mesh, check, io};
use tessera::pattern::load::{self, Loaded, parse};
use tessera::pipeline::Session;

use common::fixture_paths as fixtures;

/// A fixture with its [relief] section replaced.
fn with_relief(file: &str, relief: &str) -> Loaded {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let text = match text.find("[relief]") {
        Some(i) => {
            let rest = &text[i + 8..];
            let end = rest.find("\n[").map_or(text.len(), |j| i + 8 + j + 1);
            format!("{}{}", &text[..i], &text[end..])
        }
        None => text,
    };
    parse(file, &format!("{text}\n[relief]\n{relief}\n")).unwrap_or_else(|e| panic!("{e}"))
}

/// The relief of a loaded pattern, its problem located in the file.
fn mesh(l: &Loaded) -> tessera::error::Result<Mesh> {
    Session::loaded(l.clone())
        .located(Session::mesh)
        .map(std::sync::Arc::unwrap_or_clone)
}

fn solid(l: &Loaded) -> (Mesh, f64) {
    let b = build(l).unwrap();
    let area: f64 = b.layout.polygons().map(|p| p.area_mm2()).sum();
    let m = mesh(l).unwrap_or_else(|e| panic!("{e}"));
    (m, area)
}

#[track_caller]
fn closed(m: &Mesh, what: &str) {
    let r = check::check(m);
    assert!(r.watertight, "{what}: {r}");
    assert_eq!(
        r.open_edges + r.non_manifold_edges + r.misoriented_edges,
        0,
        "{what}: every edge must have exactly two faces"
    );
}

#[test]
fn every_fixture_extrudes_to_area_times_height() {
    for f in fixtures() {
        let l = load::load(Some(&f)).unwrap();
        let h = l.pattern.relief.height;
        if l.pattern
            .tiling
            .vary
            .iter()
            .any(|v| v.param == tessera::pattern::sections::VaryParam::Height)
        {
            continue; // heights vary per tile: checked below
        }
        let (m, area) = solid(&l);
        closed(&m, &f.display().to_string());
        // a base plate under the tiles (the yoke's) adds its own volume:
        // its section, cut from the mesh halfway up it, times its thickness
        let t = l.pattern.relief.resolve().unwrap().base_thickness();
        let plate = if t > 0.0 {
            tessera::mesh::section::section(&m, t * 0.5).area_mm2() * t
        } else {
            0.0
        };
        let v = m.volume() - plate;
        // (the plate's section is measured, to a millionth of the whole)
        assert!(
            (v - area * h).abs() <= 1e-6 * (area * h + plate),
            "{}: volume {v} (the plate's {plate} left out) vs area × h {}",
            f.display(),
            area * h
        );
    }
}

#[test]
fn per_tile_heights_from_the_variation_field() {
    let l = load::load(Some(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/variation-noise.toml"),
    ))
    .unwrap();
    let b = build(&l).unwrap();
    let m = mesh(&l).unwrap();
    closed(&m, "variation");
    let want: f64 = b
        .layout
        .tiles
        .iter()
        .map(|t| t.height.unwrap() * t.polygons.iter().map(|p| p.area_mm2()).sum::<f64>())
        .sum();
    assert!((m.volume() - want).abs() < 1e-6 * want);
    let (_, hi) = m.bbox();
    let hmax = b
        .layout
        .tiles
        .iter()
        .map(|t| t.height.unwrap())
        .fold(0.0, f64::max);
    assert!((hi.z - hmax).abs() < 1e-9);
}

#[test]
fn loft_matches_the_frustum_volume() {
    // each piece shrinks linearly to s times its size: V = h A (1 + s + s²) / 3
    for (file, s) in [
        ("rule-r6-rotate.toml", 0.8),
        ("default.toml", 0.6),
        ("rule-r1-replace.toml", 1.3),
    ] {
        let l = with_relief(
            file,
            &format!("kind = \"loft\"\nheight = 3.0\ntop_scale = {s}"),
        );
        let (m, area) = solid(&l);
        closed(&m, file);
        let want = 3.0 * area * (1.0 + s + s * s) / 3.0;
        assert!(
            (m.volume() - want).abs() < 1e-6 * want,
            "{file}: {} vs {want}",
            m.volume()
        );
    }
}

#[test]
fn chamfer_and_roof_volumes() {
    // R3: a 20 × 5 bar. Chamfer c: walls to h - c, then a band to the bar
    // inset by c: V = A (h - c) + c/6 (A + 4 Am + A1) (prismatoid)
    let (h, c) = (2.0, 0.5);
    let l = with_relief(
        "rule-r3-scale.toml",
        &format!("kind = \"loft\"\nheight = {h}\nchamfer = {c}"),
    );
    let (m, _) = solid(&l);
    closed(&m, "chamfer");
    let (a, am, a1) = (
        100.0,
        (20.0 - c) * (5.0 - c),
        (20.0 - 2.0 * c) * (5.0 - 2.0 * c),
    );
    let want = 16.0 * (a * (h - c) + c / 6.0 * (a + 4.0 * am + a1));
    assert!(
        (m.volume() - want).abs() < 1e-6 * want,
        "{} vs {want}",
        m.volume()
    );
    // a pyramid roof 1.5 high on 0.5 of wall: V = A·0.5 + A·1.5/3
    let l = with_relief(
        "rule-r3-scale.toml",
        "kind = \"loft\"\nheight = 2.0\nroof = 1.5",
    );
    let (m, _) = solid(&l);
    closed(&m, "roof");
    let want = 16.0 * (100.0 * 0.5 + 100.0 * 1.5 / 3.0);
    assert!((m.volume() - want).abs() < 1e-6 * want);
    // a roof over a band with holes is refused, with the place named
    let l = with_relief("default.toml", "kind = \"loft\"\nroof = 1.0");
    let e = mesh(&l).unwrap_err().to_string();
    assert!(e.contains("relief.roof") && e.contains("holes"), "{e}");
}

#[test]
fn hollow_shells() {
    // a 20 × 5 bar, walls t: the cavity is (20 - 2t) × (5 - 2t) from t up
    let (h, t) = (3.0, 0.6);
    let cav = (20.0 - 2.0 * t) * (5.0 - 2.0 * t);
    let l = with_relief(
        "rule-r3-scale.toml",
        &format!("kind = \"hollow\"\nheight = {h}\nwall = {t}"),
    );
    let (m, _) = solid(&l);
    closed(&m, "open hollow");
    let want = 16.0 * (100.0 * h - cav * (h - t));
    assert!(
        (m.volume() - want).abs() < 1e-6 * want,
        "{} vs {want}",
        m.volume()
    );
    let l = with_relief(
        "rule-r3-scale.toml",
        &format!("kind = \"hollow\"\nheight = {h}\nwall = {t}\nopen_top = false"),
    );
    let (m, _) = solid(&l);
    closed(&m, "closed hollow");
    let want = 16.0 * (100.0 * h - cav * (h - 2.0 * t));
    assert!((m.volume() - want).abs() < 1e-6 * want);
    assert_eq!(
        check::check(&m).components,
        32,
        "outer shell and cavity per tile"
    );
    // perforated: a closed top pierced by round holes into the cavity
    let l = with_relief(
        "rule-r3-scale.toml",
        &format!("kind = \"hollow\"\nheight = {h}\nwall = {t}\nperforation = 1.0"),
    );
    let (m, _) = solid(&l);
    closed(&m, "perforated");
    assert_eq!(
        check::check(&m).components,
        16,
        "the holes join cavity and outside into one shell per tile"
    );
    let holes = (100.0 * h - cav * (h - 2.0 * t) - m.volume() / 16.0) / t;
    let one = 0.5 * 24.0 * 0.25 * (std::f64::consts::TAU / 24.0).sin();
    // the cavity is 18.8 × 3.8: holes of 1 mm on a 2 mm grid, clearing the
    // walls by 0.6, fit at x = 0, ±2, … ±8 on the middle row: nine. Each
    // 24-gon's vertices are rounded to µm: ≤ its perimeter × 0.71 µm of area.
    let rounding = 9.0 * std::f64::consts::PI * 0.000_708 / one;
    assert!(
        (holes / one - 9.0).abs() < rounding,
        "the top lost {} holes' worth of area",
        holes / one
    );
    // the default swirl's bands hollowed: still closed
    let l = with_relief("default.toml", "kind = \"hollow\"\nwall = 0.4");
    closed(&solid(&l).0, "hollow swirl");
}

#[test]
fn base_plates() {
    // under the region: the fabric grown by 1 mm with round corners
    let (b, h) = (0.8, 2.0);
    let l = with_relief(
        "rule-r5-repeat.toml",
        &format!("height = {h}\nbase = \"region\"\nbase_thickness = {b}"),
    );
    let (m, area) = solid(&l);
    closed(&m, "region plate");
    assert_eq!(
        check::check(&m).components,
        1,
        "one piece: the texture stands on the plate"
    );
    let plate = 152.0 * 152.0 - (4.0 - std::f64::consts::PI);
    let want = plate * b + area * h;
    // round corners are chords: less than 0.01 mm² lost
    assert!(
        (m.volume() - want).abs() < 0.01 * b + 1e-6 * want,
        "{} vs {want}",
        m.volume()
    );
    let (lo, hi) = m.bbox();
    assert!((lo.z).abs() < 1e-12 && (hi.z - (b + h)).abs() < 1e-12);
    // under each tile, with a loft on top
    let l = with_relief(
        "default.toml",
        "kind = \"loft\"\ntop_scale = 0.7\nbase = \"tile\"",
    );
    let (m, _) = solid(&l);
    closed(&m, "tile plates");
    assert_eq!(check::check(&m).components, 9);
}

#[test]
fn stl_and_obj_round_trips_keep_the_geometry() {
    let dir = tempfile::tempdir().unwrap();
    let (m, _) = solid(&load::load(None).unwrap());
    let s = m.stats();
    for (name, ascii) in [("a.stl", false), ("b.stl", true), ("c.obj", false)] {
        let p = dir.path().join(name);
        io::write(&m, &p, ascii, "test").unwrap();
        let (back, imp) = io::import(&p).unwrap();
        assert!(imp.as_read.watertight, "{name}: {}", imp.as_read);
        assert!(!imp.repairs.any(), "{name}: {}", imp.repairs);
        let b = back.stats();
        assert_eq!(b.triangles, s.triangles, "{name}");
        assert_eq!(b.vertices, s.vertices, "{name}");
        // STL stores f32: about 1e-5 mm at 150 mm
        assert!(
            (b.volume - s.volume).abs() < 1e-5 * s.volume,
            "{name}: {} vs {}",
            b.volume,
            s.volume
        );
        assert!((b.area - s.area).abs() < 1e-5 * s.area, "{name}");
        for (x, y) in b.bbox.iter().zip(s.bbox) {
            assert!((x - y).abs() < 1e-4, "{name}: bbox {x} vs {y}");
        }
    }
}

/// A unit cube as OBJ text with the given faces.
fn cube_obj(faces: &[[u32; 3]], jitter: bool) -> String {
    let mut s = String::new();
    for i in 0..8 {
        let (x, y, z) = ((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
        s += &format!("v {x} {y} {z}\n");
    }
    if jitter {
        // a second copy of every corner, 1e-6 mm off, used by the odd faces
        for i in 0..8 {
            let (x, y, z) = (
                (i & 1) as f64 + 1e-6,
                ((i >> 1) & 1) as f64,
                ((i >> 2) & 1) as f64 - 1e-6,
            );
            s += &format!("v {x} {y} {z}\n");
        }
    }
    for (k, f) in faces.iter().enumerate() {
        let o = if jitter && k % 2 == 1 { 9 } else { 1 };
        s += &format!("f {} {} {}\n", f[0] + o, f[1] + o, f[2] + o);
    }
    s
}

const CUBE: [[u32; 3]; 12] = common::CUBE_FACES;

#[test]
fn broken_meshes_are_repaired_or_reported() {
    let dir = tempfile::tempdir().unwrap();
    let imp = |name: &str, text: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        io::import(&p).unwrap()
    };
    // near-coincident corners: merged, then closed
    let (m, i) = imp("jitter.obj", cube_obj(&CUBE, true));
    assert!(!i.as_read.watertight);
    // a jittered copy merges into its corner where faces use both
    let odd: std::collections::HashSet<u32> =
        CUBE.iter().skip(1).step_by(2).flatten().copied().collect();
    let even: std::collections::HashSet<u32> = CUBE.iter().step_by(2).flatten().copied().collect();
    assert_eq!(i.repairs.merged_vertices, odd.intersection(&even).count());
    assert!(i.repaired.watertight, "{}", i.repaired);
    assert!((m.volume() - 1.0).abs() < 1e-5);
    // one face flipped: turned back
    let mut f = CUBE;
    f[3].swap(1, 2);
    let (_, i) = imp("flipped.obj", cube_obj(&f, false));
    assert_eq!(i.as_read.misoriented_edges, 3);
    assert_eq!(i.repairs.flipped_faces, 1);
    assert!(i.repaired.watertight);
    // all faces inward: turned outward
    let inward: Vec<[u32; 3]> = CUBE.iter().map(|t| [t[0], t[2], t[1]]).collect();
    let (m, i) = imp("inward.obj", cube_obj(&inward, false));
    assert!(i.as_read.inside_out);
    assert!(i.repaired.watertight && m.volume() > 0.0);
    // a degenerate and a duplicate face: dropped
    let mut f = CUBE.to_vec();
    f.push([0, 0, 1]);
    f.push(CUBE[5]);
    let (_, i) = imp("extra.obj", cube_obj(&f, false));
    assert_eq!(
        (i.repairs.dropped_degenerate, i.repairs.dropped_duplicates),
        (1, 1)
    );
    assert!(i.repaired.watertight);
    // a missing face: a hole is not patched, it is reported
    let (_, i) = imp("open.obj", cube_obj(&CUBE[..11], false));
    assert_eq!(i.repaired.open_edges, 3);
    assert!(!i.repaired.watertight);
    assert!(i.repaired.to_string().contains("3 open edges"));
    // two cubes that share one edge, x = y = 10 from z = 0 to 10: four
    // faces meet there, so one edge is non-manifold and nothing is open;
    // no repair takes it away (it is no duplicate), the mesh is not a
    // 2-manifold but it is closed (every edge has as many faces one way
    // as the other), and it slices
    let a = common::cuboid(glam::DVec3::ZERO, glam::DVec3::splat(10.0));
    let b = common::cuboid(
        glam::DVec3::new(10.0, 10.0, 0.0),
        glam::DVec3::new(20.0, 20.0, 10.0),
    );
    let mut two = a.clone();
    let base = two.vertices.len() as u32;
    two.vertices.extend(&b.vertices);
    two.triangles
        .extend(b.triangles.iter().map(|t| t.map(|k| k + base)));
    let (m, i) = io::import_read(two);
    assert_eq!(i.repairs.merged_vertices, 2, "the two corners of the edge");
    assert_eq!(
        (i.repairs.dropped_degenerate, i.repairs.dropped_duplicates),
        (0, 0)
    );
    let r = &i.repaired;
    assert_eq!(
        (r.non_manifold_edges, r.open_edges, r.misoriented_edges),
        (1, 0, 0)
    );
    assert!(!r.watertight && r.closed, "{r}");
    assert_eq!(m.triangles.len(), 24);
    assert!((m.volume() - 2000.0).abs() < 1e-9);
    let layers = tessera::slice::layers(&m, &tessera::slice::Settings::default());
    assert_eq!(layers.len(), 50);
    for l in &layers {
        let area: f64 = l.region.iter().map(|p| p.area_mm2()).sum();
        assert!((area - 200.0).abs() < 1e-6, "{area}");
    }
}

#[test]
fn files_that_are_not_meshes_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in [
        ("text.stl", b"hello, this is not a mesh at all".to_vec()),
        ("short.stl", vec![0u8; 40]),
        ("count.stl", {
            let mut v = vec![0u8; 84];
            v[80] = 5;
            v
        }),
        ("empty.obj", b"# nothing here\n".to_vec()),
        ("bad.obj", b"v 0 0 0\nf 1 2 3\n".to_vec()),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        let e = io::import(&p).unwrap_err();
        assert!(e.is_bad_input(), "{name}");
        assert!(e.to_string().contains(name), "{name}: {e}");
    }
}
