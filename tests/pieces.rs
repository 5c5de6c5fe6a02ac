//! Garment pieces as the fabric: a DXF yoke and an SVG pocket
//! (`fixtures/pieces/`, drawn by scripts/garment-pieces.py) tiled, trimmed,
//! sliced and shown, each count and area worked out by hand below.
//!
//! The yoke (yoke.dxf, drawn in cm, layer CUT), in mm: a 100 × 110
//! rectangle from (20, 10) with a neckline, a half disc of radius 45
//! about (70, 120), cut into its top edge; a button hole of radius 3
//! about (45, 35); a dart, the triangle (80, 20) (100, 20) (90, 50).
//!
//! The pocket (pocket.svg, group pocket-piece), in mm: a 100 × 60
//! rectangle from (10, 10), a 20 × 20 pocket opening from (70, 30), a
//! button hole of radius 3 about (35, 35).
//!
//! Both are tiled with 8 mm squares (1 mm fillets) at a gap of 2: a
//! 10 mm pitch. The whole tiles that fit the piece's bounding box are
//! centred on it, so tile (i, j) covers [1 + 10 i, 9 + 10 i] ×
//! [1 + 10 j, 9 + 10 j] from the box's lower left corner.

mod common;

use common::fixture;

use std::path::{Path, PathBuf};

use common::tessera;

/// `tessera info --json` of a pattern.
fn info(pattern: &Path) -> serde_json::Value {
    let out = tessera()
        .args(["info", "--json"])
        .arg(pattern)
        .assert()
        .success();
    serde_json::from_slice(&out.get_output().stdout).unwrap()
}

/// A fixture's text with `from` replaced by `to` (which must be there),
/// written to a folder of its own beside a copy of the pieces.
fn variant(name: &str, edits: &[(&str, &str)]) -> (tempfile::TempDir, PathBuf) {
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir(d.path().join("pieces")).unwrap();
    for f in ["yoke.dxf", "pocket.svg", "mini-skirt.dxf"] {
        std::fs::copy(fixture("pieces").join(f), d.path().join("pieces").join(f)).unwrap();
    }
    let mut text = std::fs::read_to_string(fixture(name)).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{name} has no {from:?}");
        text = text.replace(from, to);
    }
    let p = d.path().join(name);
    std::fs::write(&p, text).unwrap();
    (d, p)
}

/// The layout's bounding box, [x0, y0, x1, y1] mm.
fn bbox(l: &serde_json::Value) -> Vec<f64> {
    l["bbox"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Replacements in a fixture's text.
type Edits<'a> = &'a [(&'a str, &'a str)];

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: {got} is not {want} ± {tol}"
    );
}

/// One 8 mm square with 1 mm fillets, each quarter circle flattened at
/// the 0.02 mm tolerance into 4 chords (2 acos(1 − 0.02) = 0.4006 rad a
/// chord, π/2 / 0.4006 = 3.9 → 4): each corner keeps 4 × ½ sin(π/8) =
/// 0.76537 of its 1 × 1 mm square, so the tile is 64 − 4 (1 − 0.76537)
/// = 63.06147 mm².
const TILE: f64 = 63.06147;

/// Vertices rounded to the micrometre move a tile's area by up to about
/// its perimeter (31 mm) × 0.5 µm: 0.016 mm².
const ROUNDING: f64 = 0.016;

/// The yoke's fabric: 100 × 110 = 11 000 mm², less the neckline, the
/// button hole and the dart (½ × 20 × 30 = 300). The neckline's half
/// circle is drawn in cm: a half turn of radius 4.5 at 0.002 cm takes
/// π / (2 acos(1 − 0.002/4.5)) = 52.7 → 53 chords, which cut off
/// 53 × ½ × 45² sin(π/53) = 3179.000 mm² (the true half disc is
/// 3180.863). The hole: 0.3 cm at 0.002 cm, 2π / 0.2311 = 27.2 → 28
/// chords, 28 × ½ × 3² sin(2π/28) = 28.038 mm². 11 000 − 3179.000 −
/// 28.038 − 300 = 7492.962 mm².
///
/// Whole tiles (the fixture): the 10 × 11 tiles of the box, less
/// - those the neckline reaches into: a tile is touched when its corner
///   nearest (70, 120) is within 45. By rows from the top, the nearest
///   corners lie 1, 11, 21, 31 and 41 mm below the neckline's centre
///   line, and 41, 31, 21, 11 and 1 mm off its centre sideways for the
///   tiles from the edge in: row 1 (41, 1) is 41.0 in, all 10; row 2
///   (41, 11) 42.4, all 10; row 3 (41, 21) 46.1 out but (31, 21) 37.4 in,
///   8; row 4 (31, 31) 43.8, 8; row 5 (21, 41) 46.1 out, (11, 41) 42.4
///   in, 4; row 6 is 51 mm down. 40 in all.
/// - the tile round the button hole (its centre is the tile's): 1;
/// - those the dart crosses: tiles 6 and 7 of rows 2 to 4 from the
///   bottom (the dart spans x 80 + (y − 20)/3 to 100 − (y − 20)/3 and the
///   tiles x 81–89 and 91–99: at y = 41, the top row's bottom, it still
///   spans 87–93): 6.
///
/// 110 − 40 − 1 − 6 = 63 tiles, 63 × 63.06147 = 3972.87 mm².
#[test]
fn a_dxf_yoke_holds_the_whole_tiles_worked_out_by_hand() {
    let v = info(&fixture("piece-yoke.toml"));
    let l = &v["layout"];
    assert_eq!(l["tiles"], 63, "{l}");
    assert_eq!(l["clipped_tiles"], 0);
    close(
        l["fabric_area"].as_f64().unwrap(),
        7492.962,
        0.002,
        "fabric area",
    );
    close(
        l["covered_area"].as_f64().unwrap(),
        63.0 * TILE,
        63.0 * ROUNDING,
        "covered area",
    );
    // the box, from the file's centimetres: 100 × 110 mm from (20, 10)
    // holds the tiles from (21, 11); the highest whole ones are the two
    // outer tiles of the third row from the top (y 91–99)
    assert_eq!(bbox(l), [21.0, 11.0, 119.0, 99.0]);
}

/// Clipped tiles: all 110 of the box but those wholly inside the
/// neckline (or a hole, which none is: the button hole is 6 mm across,
/// the dart narrower than 8 mm above y = 31). A tile is inside when its
/// corner farthest from (70, 120) is within 45. By rows from the top the
/// farthest corners lie 9, 19, 29 and 39 mm down; the tiles' farthest
/// sideways are 49, 39, 29, 19 and 9 mm off the centre: row 1
/// (39, 9) 40.0 in, (49, 9) out: 8; row 2 (39, 19) 43.4: 8; row 3
/// (29, 29) 41.0, (39, 29) 48.6 out: 6; row 4 (19, 39) 43.4, (29, 39)
/// 48.6 out: 4; row 5 is 49 down. 110 − 26 = 84 tiles.
#[test]
fn a_dxf_yoke_clipped_keeps_every_tile_the_neckline_does_not_swallow() {
    let (_d, p) = variant(
        "piece-yoke.toml",
        &[("trim = \"whole\"", "trim = \"clip\"")],
    );
    let l = &info(&p)["layout"];
    assert_eq!(l["tiles"], 84, "{l}");
    // clipped: those the neckline, the hole or the dart reach into and
    // do not swallow: 40 − 26 of the neckline, 1 of the hole, 6 of the
    // dart
    assert_eq!(l["clipped_tiles"], 14 + 1 + 6, "{l}");
}

/// The pocket with clipped tiles (the fixture): the 10 × 6 tiles of the
/// box less the 4 inside the pocket opening (x 61–79, y 21–39 from the
/// box's corner, within its 60–80 × 20–40) is 56; the button hole
/// (radius 3 about the middle of tile (2, 2)) clips one. Their area:
/// 56 × 63.06147 = 3531.442, less the hole, π 3² = 28.274 (usvg draws
/// the circle as four cubic Béziers, flattened within 0.02 mm: the
/// flattened hole is at most ⅔ × 0.02 × its 18.85 mm perimeter = 0.25
/// mm² smaller), 3503.168 mm². The fabric: 6000 − 400 − 28.274 =
/// 5571.726 mm², the same 0.25 mm² larger at most.
#[test]
fn an_svg_pocket_clips_its_tiles_at_the_opening_and_the_button_hole() {
    let l = &info(&fixture("piece-pocket.toml"))["layout"];
    assert_eq!(l["tiles"], 56, "{l}");
    assert_eq!(l["clipped_tiles"], 1);
    assert_eq!(l["holes"], 1, "the clipped tile has the button hole in it");
    let fabric = l["fabric_area"].as_f64().unwrap();
    assert!(
        (5571.726..=5571.726 + 0.25).contains(&fabric),
        "fabric area {fabric}"
    );
    let covered = l["covered_area"].as_f64().unwrap();
    close(
        covered,
        3503.168 + 0.125,
        0.125 + 56.0 * ROUNDING,
        "covered area",
    );
    // the page is 80 mm tall, the group 10 mm in and down: the piece
    // stands from (10, 10) to (110, 70) with y up
    assert_eq!(bbox(l), [11.0, 11.0, 109.0, 69.0]);
}

/// Whole tiles in the pocket: 60 − 4 − 1 = 55, none clipped.
#[test]
fn an_svg_pocket_with_whole_tiles_leaves_out_the_button_hole_s() {
    let (_d, p) = variant(
        "piece-pocket.toml",
        &[("trim = \"clip\"", "trim = \"whole\"")],
    );
    let l = &info(&p)["layout"];
    assert_eq!(l["tiles"], 55, "{l}");
    assert_eq!(l["clipped_tiles"], 0);
    close(
        l["covered_area"].as_f64().unwrap(),
        55.0 * TILE,
        55.0 * ROUNDING,
        "covered area",
    );
}

/// `scale` takes the place of the file's units: the yoke at 5 mm per
/// drawing unit (its cm drawn half size) is a quarter of the area, and
/// the pocket at 0.1323 mm per CSS pixel (half of 25.4/96) too.
#[test]
fn scale_overrides_the_file_s_units() {
    let (_d, p) = variant(
        "piece-yoke.toml",
        &[
            ("layer = \"CUT\"", "layer = \"CUT\"\nscale = 5.0"),
            ("size = 8.0", "size = 3.0"),
            ("gap = 2.0", "gap = 1.0"),
        ],
    );
    let l = &info(&p)["layout"];
    // the same chords: the tolerance is taken to drawing units
    close(
        l["fabric_area"].as_f64().unwrap(),
        7492.962 / 4.0,
        0.5,
        "fabric area",
    );
    let (_d, p) = variant(
        "piece-pocket.toml",
        &[(
            "id = \"pocket-piece\"",
            "id = \"pocket-piece\"\nscale = 0.1322917",
        )],
    );
    let l = &info(&p)["layout"];
    close(
        l["fabric_area"].as_f64().unwrap(),
        5571.8 / 4.0,
        0.2,
        "fabric area",
    );
}

/// Located errors, each at the key that chose the piece, exit 2, with
/// what the file holds in the help.
#[test]
fn a_file_with_no_single_closed_outline_is_a_located_error() {
    let cases: [(&str, Edits, &[&str]); 7] = [
        // metres taken for centimetres: the yoke 12 m from the origin
        (
            "piece-yoke.toml",
            &[("layer = \"CUT\"", "layer = \"CUT\"\nscale = 1000.0")],
            &[
                "reaches 12000 mm from the origin, beyond the 10000 mm a fabric may span",
                "[at tiling.fabric.scale]",
            ],
        ),
        // the NOTES square beside the yoke is a second piece
        (
            "piece-yoke.toml",
            &[("layer = \"CUT\"\n", "")],
            &[
                "yoke.dxf holds more than one piece",
                "[at tiling.fabric.file]",
                "in the file: CUT, GRAIN, NOTES",
            ],
        ),
        // the grain line is open
        (
            "piece-yoke.toml",
            &[("layer = \"CUT\"", "layer = \"GRAIN\"")],
            &[
                "yoke.dxf, layer \"GRAIN\", holds no closed outline (one open line or curve",
                "[at tiling.fabric.layer]",
            ],
        ),
        (
            "piece-yoke.toml",
            &[("layer = \"CUT\"", "layer = \"LINING\"")],
            &[
                "has no entities on the layer \"LINING\"",
                "help: its layers: CUT, GRAIN, NOTES",
            ],
        ),
        // the facing beside the pocket is a second piece
        (
            "piece-pocket.toml",
            &[("id = \"pocket-piece\"\n", "")],
            &[
                "pocket.svg holds more than one piece",
                "in the file: pocket-piece, pocket-outline",
            ],
        ),
        (
            "piece-pocket.toml",
            &[("id = \"pocket-piece\"", "id = \"grain-line\"")],
            &[
                "element \"grain-line\", holds no closed outline",
                "[at tiling.fabric.id]",
            ],
        ),
        (
            "piece-pocket.toml",
            &[("pieces/pocket.svg", "pieces/sleeve.svg")],
            &[
                "cannot read the SVG file",
                "sleeve.svg",
                "[at tiling.fabric.file]",
            ],
        ),
    ];
    for (name, edits, want) in cases {
        let (_d, p) = variant(name, edits);
        let out = tessera().arg("info").arg(&p).assert().code(2);
        let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
        assert!(err.contains(&format!("{}:", p.display())), "{err}");
        for w in want {
            assert!(err.contains(w), "{name} {edits:?}: no {w:?} in\n{err}");
        }
    }
    // the file's line: `layer` is line 23 of the yoke's pattern
    let (_d, p) = variant(
        "piece-yoke.toml",
        &[("layer = \"CUT\"", "layer = \"LINING\"")],
    );
    let out = tessera().arg("check").arg(&p).assert().code(2);
    let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    let line = std::fs::read_to_string(&p)
        .unwrap()
        .lines()
        .position(|l| l.starts_with("layer ="))
        .unwrap()
        + 1;
    assert!(err.contains(&format!("{}:{line}:", p.display())), "{err}");
}

/// The keys of a piece belong to pieces, and pieces to fabrics.
#[test]
fn piece_keys_are_checked_where_they_are_given() {
    let cases: [(&str, Edits, &str); 4] = [
        (
            "piece-yoke.toml",
            &[("layer = \"CUT\"", "id = \"CUT\"")],
            "`id` does not apply to a dxf",
        ),
        (
            "piece-pocket.toml",
            &[("id = \"pocket-piece\"", "layer = \"pocket-piece\"")],
            "`layer` does not apply to a svg",
        ),
        (
            "piece-pocket.toml",
            &[("file = \"pieces/pocket.svg\"\n", "")],
            "a svg fabric needs `file`",
        ),
        (
            "piece-yoke.toml",
            &[("layer = \"CUT\"", "layer = \"CUT\"\nscale = -1.0")],
            "scale must be greater than 0",
        ),
    ];
    for (name, edits, want) in cases {
        let (_d, p) = variant(name, edits);
        let out = tessera().arg("info").arg(&p).assert().code(2);
        let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
        assert!(err.contains(want), "{edits:?}: no {want:?} in\n{err}");
    }
    // a screen's region is no garment piece
    let (_d, p) = variant(
        "piece-pocket.toml",
        &[(
            "[tiling]",
            "[[rules]]\nrule = \"screen\"\nregion = { shape = \"svg\", file = \"pieces/pocket.svg\" }\n\n[tiling]",
        )],
    );
    let out = tessera().arg("info").arg(&p).assert().code(2);
    let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        err.contains("a screen's region cannot be a svg piece"),
        "{err}"
    );
}

/// Each piece slices end to end: one pause at the adhesion height, and
/// with the Klipper profile one object per tile, every one started.
#[test]
fn each_piece_slices_with_its_pause_and_its_tiles_labelled() {
    for (name, tiles) in [("piece-yoke.toml", 63), ("piece-pocket.toml", 56)] {
        let d = tempfile::tempdir().unwrap();
        let g = d.path().join("out.gcode");
        tessera()
            .args(["slice", "--printer", "klipper"])
            .arg(fixture(name))
            .arg("-o")
            .arg(&g)
            .assert()
            .success();
        let text = std::fs::read_to_string(&g).unwrap();
        assert_eq!(text.matches("\nPAUSE").count(), 1, "{name}");
        assert_eq!(
            text.matches("EXCLUDE_OBJECT_DEFINE NAME=tile_").count(),
            tiles,
            "{name}"
        );
        let started: std::collections::HashSet<&str> = text
            .lines()
            .filter_map(|l| l.strip_prefix("EXCLUDE_OBJECT_START NAME="))
            .collect();
        assert_eq!(started.len(), tiles, "{name}: every tile prints");
    }
}

/// The editor's preview of a fixture through the 100 × 60 mm view from
/// `from`, at 0.5 mm a dot (200 dots across, 120 up, as 100 × 30 braille
/// cells): whether the dot at (x, y) mm is set.
fn preview_dots(name: &str, from: glam::DVec2) -> impl Fn(f64, f64) -> bool {
    use tessera::edit::app::App;
    use tessera::geom::poly::BBox;
    use tessera::render::preview::{Options, Style};
    let l = tessera::pattern::load::load(Some(&fixture(name))).unwrap();
    let a = App::new(l.pattern, None, None).unwrap();
    let view = BBox {
        min: from,
        max: from + glam::DVec2::new(100.0, 60.0),
    };
    let o = Options {
        style: Style::Braille,
        cols: 100,
        rows: 30,
    };
    let lines = a.preview_lines(false, view, &[], o);
    assert_eq!(lines.len(), 30);
    // column 2 per cell, row 4 per cell, from the top
    move |x: f64, y: f64| {
        let dx = ((x - from.x) * 2.0) as usize;
        let dy = (((from.y + 60.0 - y) * 2.0) as usize).min(119);
        let cell = lines[dy / 4].chars().nth(dx / 2).unwrap() as u32 - 0x2800;
        const BIT: [[u32; 4]; 2] = [[0x01, 0x02, 0x04, 0x40], [0x08, 0x10, 0x20, 0x80]];
        cell & BIT[dx % 2][dy % 4] != 0
    }
}

/// The editor's preview draws the piece's outline with its holes: in the
/// pocket, at the opening's left edge (x = 70, between the tiles at
/// 61–69 and the opening's missing ones), halfway up it (y = 40), there
/// are dots; a hair to the right, inside the opening, there are none.
#[test]
fn the_editor_shows_the_piece_s_outline_and_holes() {
    let dot = preview_dots("piece-pocket.toml", glam::DVec2::new(10.0, 10.0));
    assert!(
        dot(70.0, 40.0) || dot(69.8, 40.0),
        "the opening's left edge"
    );
    assert!(
        dot(90.0, 40.0) || dot(89.8, 40.0),
        "the opening's right edge"
    );
    assert!(!dot(75.0, 40.0) && !dot(85.0, 40.0), "inside the opening");
    // the outer edge, at the left
    assert!(dot(10.0, 40.0) || dot(10.3, 40.0), "the piece's edge");
}

/// OpenSCAD/CGAL builds the same yoke, plate and holes included, from the
/// program tessera writes: `crosscheck` agrees on every metric.
#[test]
fn openscad_rebuilds_the_yoke_with_its_holes() {
    if common::openscad("openscad_rebuilds_the_yoke_with_its_holes").is_none() {
        return;
    }
    common::crosscheck_agrees(&fixture("piece-yoke.toml"));
    // the program has the piece's holes, and cuts them out of the plate
    let d = tempfile::tempdir().unwrap();
    let scad = d.path().join("yoke.scad");
    tessera()
        .args(["export", "--format", "scad", "-o"])
        .arg(&scad)
        .arg(fixture("piece-yoke.toml"))
        .assert()
        .success();
    let scad = std::fs::read_to_string(scad).unwrap();
    assert!(scad.contains("module fabric_holes() { polygon("), "{scad}");
    assert!(scad.contains("fabric(); fabric_holes(); }"), "{scad}");
}

/// A pattern of 8 mm squares at a 10 mm pitch, whole tiles only, on the
/// skirt's piece chosen by `select` (TOML lines of [tiling.fabric]), in
/// a folder of its own beside `dxf` (the skirt's text, maybe edited).
fn skirt(select: &str, dxf: &str) -> (tempfile::TempDir, PathBuf) {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("skirt.dxf"), dxf).unwrap();
    let p = common::skirt_pattern(d.path(), select);
    (d, p)
}

fn skirt_dxf() -> String {
    std::fs::read_to_string(fixture("pieces/skirt.dxf")).unwrap()
}

/// What `check` says, exit 2, of the skirt's fabric with `select`.
fn refused(select: &str) -> String {
    let (_d, p) = skirt(select, &skirt_dxf());
    let out = tessera().arg("check").arg(&p).assert().code(2);
    String::from_utf8_lossy(&out.get_output().stderr).to_string()
}

#[test]
fn a_two_piece_skirt_lists_its_pieces_by_name() {
    // skirt.dxf (scripts/garment-pieces.py): SKIRT-FRONT, 300 × 500 mm;
    // SKIRT-BACK, 320 × 520 mm less a dart of 20 × 100 / 2 = 1000 mm²,
    // 13 m to the right; each on AAMA's layers 1, 4, 7 and 8
    let out = tessera()
        .args(["info", "--json"])
        .arg(fixture("pieces/skirt.dxf"))
        .assert()
        .success();
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let p = v["pieces"].as_array().unwrap();
    assert_eq!(p.len(), 2, "{v}");
    for (i, (name, label, w, h, area, holes)) in [
        ("SKIRT-FRONT", "Front", 300.0, 500.0, 150_000.0, 0),
        ("SKIRT-BACK", "Back", 320.0, 520.0, 165_400.0, 1),
    ]
    .into_iter()
    .enumerate()
    {
        assert_eq!(p[i]["name"], name);
        assert_eq!(p[i]["label"], label);
        close(p[i]["size_mm"][0].as_f64().unwrap(), w, 1e-6, "width");
        close(p[i]["size_mm"][1].as_f64().unwrap(), h, 1e-6, "height");
        close(p[i]["area_mm2"].as_f64().unwrap(), area, 1e-6, "area");
        assert_eq!(p[i]["holes"], holes);
        assert_eq!(p[i]["layers"], serde_json::json!(["1", "4", "7", "8"]));
    }
    let text = tessera()
        .arg("info")
        .arg(fixture("pieces/skirt.dxf"))
        .assert()
        .success();
    let text = String::from_utf8_lossy(&text.get_output().stdout).to_string();
    assert!(
        text.contains("SKIRT-BACK (\"Back\"): 320.0 × 520.0 mm, 165400 mm², 1 hole(s)"),
        "{text}"
    );
}

#[test]
fn a_piece_chosen_by_name_is_tiled_wherever_the_cad_put_it() {
    // whole 8 mm squares on a 10 mm pitch, centred on the piece's box:
    // tile (i, j) covers [1 + 10 i, 9 + 10 i] × [1 + 10 j, 9 + 10 j].
    // The front, 300 × 500: 30 × 50 = 1500 tiles.
    let (_d, p) = skirt("piece = \"SKIRT-FRONT\"", &skirt_dxf());
    let l = &info(&p)["layout"];
    assert_eq!(l["tiles"], 1500, "{l}");
    // the piece is moved to the origin by its own bounds
    let b = bbox(l);
    close(b[0], 1.0, 1e-6, "x0");
    close(b[1], 1.0, 1e-6, "y0");
    // the back, 320 × 520 at x = 13 m (past the 10 m a fabric may span,
    // from the drawing's origin): 32 × 52 = 1664 tiles, less those the
    // dart (apex (160, 400), base y = 500 from x 150 to 170, half as wide
    // as it is above the apex, / 10) takes: columns 15 ([151, 159]) and
    // 16 ([161, 169]) where the dart is wider than 1 mm, above y = 410,
    // rows 41 to 49, 9 each: 1664 - 18 = 1646. Chosen by its "Piece Name:"
    let (_d, p) = skirt("piece = \"Back\"", &skirt_dxf());
    assert_eq!(info(&p)["layout"]["tiles"], 1646);
    // the front drawn 13 m off too: the same tiles in the same place
    let far = skirt_dxf().replacen(
        "SKIRT-FRONT\r\n 10\r\n0.0",
        "SKIRT-FRONT\r\n 10\r\n13000.0",
        1,
    );
    assert_ne!(far, skirt_dxf());
    let (_d, p) = skirt("piece = \"SKIRT-FRONT\"", &far);
    let l = &info(&p)["layout"];
    assert_eq!(l["tiles"], 1500);
    close(bbox(l)[0], 1.0, 1e-6, "x0 of the far front");
}

#[test]
fn a_garment_file_s_pieces_are_offered_by_name_where_one_is_wanted() {
    // layer 1 alone holds both pieces: the names are offered
    let e = refused("layer = \"1\"");
    assert!(e.contains("holds more than one piece"), "{e}");
    assert!(
        e.contains("piece = one of SKIRT-FRONT (\"Front\"), SKIRT-BACK (\"Back\")"),
        "{e}"
    );
    // an unknown name: located, with the names there are
    let e = refused("piece = \"SLEEVE\"");
    assert!(
        e.contains("skirt.toml:15:1") && e.contains("has no piece called \"SLEEVE\""),
        "{e}"
    );
    assert!(e.contains("[at tiling.fabric.piece]"), "{e}");
    assert!(
        e.contains("SKIRT-FRONT (\"Front\"), SKIRT-BACK (\"Back\")"),
        "{e}"
    );
    // a layer the piece does not have: its own layers
    let e = refused("piece = \"SKIRT-FRONT\"\nlayer = \"CUT\"");
    assert!(e.contains("the piece SKIRT-FRONT of"), "{e}");
    assert!(e.contains("help: its layers: 1, 4, 7, 8"), "{e}");
    // its sew line, layer 8, 10 mm inside: 280 × 480, 28 × 48 tiles
    let (_d, p) = skirt("piece = \"SKIRT-FRONT\"\nlayer = \"8\"", &skirt_dxf());
    assert_eq!(info(&p)["layout"]["tiles"], 28 * 48);
}

#[test]
fn the_seam_allowance_stays_bare_inset_or_drawn() {
    // the front, 300 × 500 mm, its cut line inset by 10 mm: 280 × 480
    // from (10, 10); whole 8 mm squares on a 10 mm pitch centred on it,
    // tile (i, j) on [11 + 10 i, 19 + 10 i] × [11 + 10 j, 19 + 10 j]:
    // 28 × 48 = 1344, none nearer the cut line than 11 mm
    for select in [
        "piece = \"SKIRT-FRONT\"\nseam_allowance = 10.0",
        // its sew line, drawn 10 mm inside the cut line on layer 8, in
        // its place inside the cut line
        "piece = \"SKIRT-FRONT\"\noutline = \"sew\"",
    ] {
        let (_d, p) = skirt(select, &skirt_dxf());
        let l = &info(&p)["layout"];
        assert_eq!(l["tiles"], 28 * 48, "{select}");
        let b = bbox(l);
        for (got, want) in b.iter().zip([11.0, 11.0, 289.0, 489.0]) {
            close(*got, want, 1e-6, select);
        }
    }
    let e = refused("piece = \"SKIRT-FRONT\"\nseam_allowance = 200.0");
    assert!(
        e.contains("leaves nothing of the piece")
            && e.contains("[at tiling.fabric.seam_allowance]"),
        "{e}"
    );
    let e = refused("piece = \"SKIRT-FRONT\"\nseam_allowance = 5.0\noutline = \"sew\"");
    assert!(e.contains("give one"), "{e}");
    let e = refused("layer = \"8\"\noutline = \"sew\"");
    assert!(
        e.contains("[at tiling.fabric.outline]") && e.contains("with a `piece` named"),
        "{e}"
    );
}

#[test]
fn align_grain_turns_the_piece_so_the_lattice_runs_along_its_grain() {
    use tessera::pattern::rule::PieceAlign;
    // the front's grain line runs up the piece (90°): turned by -90°,
    // 300 × 500 becomes 500 × 300, 50 × 30 whole tiles, the same 1500
    let (_d, p) = skirt("piece = \"SKIRT-FRONT\"\nalign = \"grain\"", &skirt_dxf());
    let l = &info(&p)["layout"];
    assert_eq!(l["tiles"], 1500);
    for (got, want) in bbox(l).iter().zip([1.0, 1.0, 499.0, 299.0]) {
        close(*got, want, 1e-6, "the turned front");
    }
    // a grain line at 30° (from (150, 50), 400 mm long): the piece turns
    // by -30°, so the lattice's x axis, seen on the piece, lies at 30°:
    // its bottom edge, (0, 0) to (300, 0) as drawn, runs at -30°
    let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    let grain = format!(
        " 11\r\n{:.4}\r\n 21\r\n{:.4}\r\n",
        150.0 + 400.0 * c,
        50.0 + 400.0 * s
    );
    let dxf = skirt_dxf().replacen(" 11\r\n150.0\r\n 21\r\n450.0\r\n", &grain, 1);
    assert_ne!(dxf, skirt_dxf());
    let (_d, p) = skirt("piece = \"SKIRT-FRONT\"\nalign = \"grain\"", &dxf);
    let loaded = tessera::pattern::load::load(Some(&p)).unwrap();
    let f = &loaded.pattern.tiling.fabric;
    assert_eq!(f.align, Some(PieceAlign::Grain));
    let o = &f.parts().first().expect("the piece was read").region;
    let edges: Vec<f64> = o
        .outer
        .iter()
        .zip(o.outer.iter().cycle().skip(1))
        .filter(|(a, b)| (**b - **a).length() > 299.0 && (**b - **a).length() < 301.0)
        .map(|(a, b)| {
            let d = *b - *a;
            d.y.atan2(d.x).to_degrees()
        })
        .collect();
    assert!(
        // (the grain line's end is written to 4 decimals)
        edges.iter().any(|a| (a + 30.0).abs() < 1e-4),
        "no edge of the front at -30°: {edges:?}"
    );
    // the area is the piece's, and it starts at the origin
    close(o.area(), 150_000.0, 1e-6, "area");
    close(o.lower_left().x, 0.0, 1e-9, "x0");
    close(o.lower_left().y, 0.0, 1e-9, "y0");
    // a piece with no grain line, or no named piece: refused where it is said
    let no_grain = skirt_dxf().replace("  8\r\n7\r\n", "  8\r\n9\r\n");
    let (_d, p) = skirt("piece = \"SKIRT-FRONT\"\nalign = \"grain\"", &no_grain);
    let out = tessera().arg("check").arg(&p).assert().code(2);
    let e = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        e.contains("has no grain line") && e.contains("[at tiling.fabric.align]"),
        "{e}"
    );
}

/// Two pieces in one print (`fixtures/piece-skirt-pair.toml`): the
/// mini skirt's front, 90 × 150 mm, and back, 96 × 156 mm with its dart,
/// side by side 10 mm apart, a 5 mm seam allowance bare inside each.
/// Whole 8 mm squares on a 10 mm pitch, the block centred on each inset:
/// - the front's inset is 80 × 140 from (5, 5): 8 × 14 = 112 tiles
///   (10 n − 2 ≤ 80 and ≤ 140), from (6, 6);
/// - the back lies from x = 90 + 10 = 100, its inset 86 × 146 from
///   (105, 5): 8 × 14 = 112 tiles, the block from (109, 9), columns
///   [109 + 10 i, 117 + 10 i], rows [9 + 10 j, 17 + 10 j]. The dart (base
///   (145, 150)–(151, 150), apex (148, 120)) grown by the 5 mm allowance
///   reaches x 140–156 and down to y 115: it takes columns 3 and 4
///   ([139, 147], [149, 157]) in rows 10 to 13 (row 10, [109, 117], has
///   corners 3.2 mm from the apex; row 9 tops out at 107): 112 − 8 = 104.
#[test]
fn two_pieces_print_side_by_side_each_tiled_within_its_own_outline() {
    let pair = fixture("piece-skirt-pair.toml");
    let l = &info(&pair)["layout"];
    assert_eq!(l["tiles"], 216, "{l}");
    let pieces = l["pieces"].as_array().expect("the pieces' figures");
    let figures: Vec<(&str, u64, Vec<f64>)> = pieces
        .iter()
        .map(|p| {
            let b = p["cut_bbox"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            (p["name"].as_str().unwrap(), p["tiles"].as_u64().unwrap(), b)
        })
        .collect();
    assert_eq!(figures[0].0, "SKIRT-FRONT");
    assert_eq!(figures[0].1, 112);
    assert_eq!(figures[1].0, "Back");
    assert_eq!(figures[1].1, 104);
    for (got, want) in figures[0].2.iter().zip([0.0, 0.0, 90.0, 150.0]) {
        close(*got, want, 1e-9, "the front's cut line");
    }
    for (got, want) in figures[1].2.iter().zip([100.0, 0.0, 196.0, 156.0]) {
        close(*got, want, 1e-9, "the back's cut line");
    }
    close(
        pieces[0]["fabric_area"].as_f64().unwrap(),
        80.0 * 140.0,
        1e-6,
        "front inset",
    );
    close(
        pieces[1]["cut_area"].as_f64().unwrap(),
        96.0 * 156.0 - 90.0,
        1e-6,
        "back cut",
    );
    for (got, want) in bbox(l).iter().zip([6.0, 6.0, 187.0, 147.0]) {
        close(*got, want, 1e-6, "the tiles' bounds");
    }
    // no tile of one piece lies outside that piece's outline (inset)
    let loaded = tessera::pattern::load::load(Some(&pair)).unwrap();
    let b = tessera::design::build(&loaded).unwrap();
    assert_eq!(b.layout.fabric_polygons.len(), 2);
    for t in &b.layout.tiles {
        let own = std::slice::from_ref(&b.layout.fabric_polygons[t.piece]);
        let other = std::slice::from_ref(&b.layout.fabric_polygons[1 - t.piece]);
        let out = tessera::geom::clip::area_outside(&t.polygons, own);
        assert!(
            out < 1e-6,
            "a tile of piece {} lies {out} mm² outside it",
            t.piece
        );
        let area: f64 = t.polygons.iter().map(|p| p.area_mm2()).sum();
        let off = tessera::geom::clip::area_outside(&t.polygons, other);
        close(off, area, 1e-6, "a tile of one piece on the other");
    }
    // the same pieces drawn anywhere: the front moved 5 m along, the
    // back left 13 m away; the same tiles in the same places
    let (d, moved) = variant("piece-skirt-pair.toml", &[]);
    let dxf = d.path().join("pieces/mini-skirt.dxf");
    let text = std::fs::read_to_string(&dxf).unwrap();
    let far = text.replacen(
        "SKIRT-FRONT\r\n 10\r\n0.0",
        "SKIRT-FRONT\r\n 10\r\n5000.0",
        1,
    );
    assert_ne!(far, text);
    std::fs::write(&dxf, far).unwrap();
    assert_eq!(&info(&moved)["layout"], l);
}

#[test]
fn two_pieces_slice_as_one_print_with_their_tiles_named_after_them() {
    let d = tempfile::tempdir().unwrap();
    let g = d.path().join("pair.gcode");
    tessera()
        .args(["slice", "--printer", "klipper"])
        .arg(fixture("piece-skirt-pair.toml"))
        .arg("-o")
        .arg(&g)
        .assert()
        .success();
    let text = std::fs::read_to_string(&g).unwrap();
    // one fabric pause for both
    assert_eq!(text.matches("\nPAUSE").count(), 1);
    let defined: Vec<(&str, f64)> = text
        .lines()
        .filter_map(|l| l.strip_prefix("EXCLUDE_OBJECT_DEFINE NAME="))
        .map(|l| {
            let (name, rest) = l.split_once(' ').unwrap();
            let x = rest
                .strip_prefix("CENTER=")
                .unwrap()
                .split(',')
                .next()
                .unwrap();
            (name, x.parse::<f64>().unwrap())
        })
        .collect();
    assert_eq!(defined.len(), 216);
    let front: Vec<&(&str, f64)> = defined
        .iter()
        .filter(|(n, _)| n.starts_with("skirt_front_tile_"))
        .collect();
    let back: Vec<&(&str, f64)> = defined
        .iter()
        .filter(|(n, _)| n.starts_with("back_tile_"))
        .collect();
    assert_eq!((front.len(), back.len()), (112, 104));
    // counted within each piece, one object a tile
    for (all, prefix) in [(&front, "skirt_front_tile_"), (&back, "back_tile_")] {
        let mut k: Vec<u32> = all
            .iter()
            .map(|(n, _)| n[prefix.len()..].parse().unwrap())
            .collect();
        k.sort();
        assert_eq!(k, (1..=all.len() as u32).collect::<Vec<_>>(), "{prefix}");
    }
    // the front's tiles lie left of the back's, 10 mm + a tile apart at least
    let front_max = front.iter().map(|f| f.1).fold(f64::MIN, f64::max);
    let back_min = back.iter().map(|f| f.1).fold(f64::MAX, f64::min);
    assert!(back_min - front_max >= 10.0 + 8.0, "{front_max} {back_min}");
    // every object prints
    let started: std::collections::HashSet<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("EXCLUDE_OBJECT_START NAME="))
        .collect();
    assert_eq!(started.len(), 216);
    // the SVG draws each piece's cut line, grain line and notches, and
    // tells the pieces' tiles apart
    let svg = d.path().join("pair.svg");
    tessera()
        .arg("export")
        .arg(fixture("piece-skirt-pair.toml"))
        .arg("-o")
        .arg(&svg)
        .assert()
        .success();
    let svg = std::fs::read_to_string(&svg).unwrap();
    // (y runs down from the sheet's top, 156 mm)
    assert!(svg.contains(r#"<path id="cut-skirt_front" d="M0.000 156.000 L90.000 156.000 L90.000 6.000 L0.000 6.000 Z"/>"#), "{svg}");
    assert!(svg.contains(r#"<path id="cut-back" d="M100.000 156.000 L196.000 156.000 L196.000 0.000 L100.000 0.000 Z M145.000 6.000 L151.000 6.000 L148.000 36.000 Z"/>"#), "{svg}");
    assert!(
        svg.contains(r#"id="marks-back" d="M148.000 141.000 L148.000 15.000 "#),
        "{svg}"
    );
    assert_eq!(svg.matches(r#"<path id="skirt_front-tile-"#).count(), 112);
    assert_eq!(svg.matches(r#"<path id="back-tile-"#).count(), 104);
}

/// What `slice` for the klipper profile says, exit 2, of `p` (to `g`).
fn refused_slice(p: &Path, g: &Path) -> String {
    let out = tessera()
        .args(["slice", "--printer", "klipper"])
        .arg(p)
        .arg("-o")
        .arg(g)
        .assert()
        .code(2);
    String::from_utf8_lossy(&out.get_output().stderr).to_string()
}

#[test]
fn pieces_that_do_not_fit_the_bed_are_told_by_how_much_and_which() {
    // the full-size skirt on the 235 × 235 mm klipper bed: 630 × 520 mm
    // side by side, 395 mm wider and 285 mm deeper; each too large alone
    let (_d, p) = skirt("pieces = [\"SKIRT-FRONT\", \"SKIRT-BACK\"]", &skirt_dxf());
    let d = tempfile::tempdir().unwrap();
    let g = d.path().join("x.gcode");
    let e = refused_slice(&p, &g);
    assert!(
        e.contains("the 2 pieces laid side by side span 630.0 × 520.0 mm, 395.0 mm wider and 285.0 mm deeper than the 235 × 235 mm bed"),
        "{e}"
    );
    assert!(
        e.contains("SKIRT-FRONT alone is 300.0 × 500.0 mm, 65.0 mm wider and 265.0 mm deeper"),
        "{e}"
    );
    assert!(e.contains("SKIRT-BACK alone is 320.0 × 520.0 mm"), "{e}");
    assert!(
        e.contains("[at tiling.fabric.pieces]") && e.contains("help:"),
        "{e}"
    );
    assert!(!g.exists(), "no G-code is written");
    // the mini skirt's pieces fit alone and together, 10 mm apart; 40 mm
    // apart they span 226 mm, still within 235; 50 mm, 236 mm: not
    let (_d, p) = variant(
        "piece-skirt-pair.toml",
        &[("spacing = 10.0", "spacing = 50.0")],
    );
    let e = refused_slice(&p, &g);
    assert!(
        e.contains("span 236.0 × 156.0 mm, 1.0 mm wider than"),
        "{e}"
    );
    assert!(!e.contains("alone"), "{e}");
}

#[test]
fn several_pieces_are_checked_where_they_are_named() {
    // an unknown name, at its place in the list, with the names there are
    let e = refused("pieces = [\"SKIRT-FRONT\", \"SLEEVE\"]");
    assert!(e.contains("has no piece called \"SLEEVE\""), "{e}");
    assert!(e.contains("[at tiling.fabric.pieces[1]]"), "{e}");
    assert!(
        e.contains("SKIRT-FRONT (\"Front\"), SKIRT-BACK (\"Back\")"),
        "{e}"
    );
    let e = refused("pieces = [\"SKIRT-FRONT\", \"SKIRT-FRONT\"]");
    assert!(
        e.contains("named twice") && e.contains("[at tiling.fabric.pieces[1]]"),
        "{e}"
    );
    let e = refused("pieces = []");
    assert!(e.contains("names 0 pieces"), "{e}");
    let e = refused("piece = \"Front\"\npieces = [\"Back\"]");
    assert!(e.contains("give one of them"), "{e}");
    let e = refused("piece = \"Front\"\nspacing = 5.0");
    assert!(e.contains("[at tiling.fabric.spacing]"), "{e}");
    let e = refused("pieces = [\"Front\", \"Back\"]\nspacing = -1.0");
    assert!(e.contains("spacing = -1 mm is out of range"), "{e}");
    // the grain and the sew line apply to each piece
    let (_d, p) = skirt(
        "pieces = [\"Front\", \"Back\"]\noutline = \"sew\"",
        &skirt_dxf(),
    );
    let l = &info(&p)["layout"];
    assert_eq!(l["pieces"][0]["tiles"], 28 * 48, "{l}");
    let (_d, p) = skirt(
        "pieces = [\"Front\", \"Back\"]\nalign = \"grain\"",
        &skirt_dxf(),
    );
    let l = &info(&p)["layout"];
    // each turned by −90°: the front 500 × 300, the back 520 × 320
    let b = |k: usize| {
        l["pieces"][k]["cut_bbox"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect::<Vec<f64>>()
    };
    for (got, want) in b(0).iter().zip([0.0, 0.0, 500.0, 300.0]) {
        close(*got, want, 1e-6, "the turned front");
    }
    for (got, want) in b(1).iter().zip([510.0, 0.0, 1030.0, 320.0]) {
        close(*got, want, 1e-6, "the turned back");
    }
    assert_eq!(l["pieces"][0]["tiles"], 1500);
}

/// OpenSCAD rebuilds the two pieces in one program: each piece's inset
/// outline in the fabric module, a plate under each (20 mm squares, to
/// keep CGAL's time short).
#[test]
fn openscad_rebuilds_two_pieces_side_by_side() {
    if common::openscad("openscad_rebuilds_two_pieces_side_by_side").is_none() {
        return;
    }
    let (_d, p) = variant(
        "piece-skirt-pair.toml",
        &[
            ("size = 8.0", "size = 20.0"),
            ("fillet = 1.0", "fillet = 2.0"),
        ],
    );
    common::crosscheck_agrees(&p);
}

/// The preview draws what is not printed: a piece's cut line outside its
/// seam allowance, its grain line and its notches. On the pair's front
/// (its cut line at x = 0, the 5 mm allowance's edge at x = 5, tiles from
/// x = 6 on a 10 mm pitch), the grain line runs up x = 45 from y = 15 to
/// 135, between the tiles of [36, 44] and [46, 54]; a notch stands at
/// x = 90 / 3 = 30 from the cut line's bottom edge up to y = 1.8.
#[test]
fn the_preview_draws_the_cut_line_the_grain_line_and_the_notches() {
    let dot = preview_dots("piece-skirt-pair.toml", glam::DVec2::ZERO);
    let near = |x: f64, y: f64| dot(x, y) || dot(x - 0.3, y) || dot(x + 0.3, y);
    assert!(near(45.0, 30.0), "the grain line");
    assert!(!near(45.0, 10.0), "below the grain line");
    assert!(near(0.2, 30.0), "the cut line");
    assert!(near(5.0, 30.0), "the allowance's edge");
    assert!(!near(2.5, 30.0), "the bare seam allowance");
    assert!(near(30.0, 1.0), "a notch");
    assert!(!near(20.0, 1.0), "beside the notch");
}
