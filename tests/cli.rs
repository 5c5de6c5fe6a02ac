//! The `tessera` binary end to end, bad input included.

mod common;

use common::fixture;

use std::path::{Path, PathBuf};

use predicates::prelude::*;

fn tessera() -> assert_cmd::Command {
    common::tessera()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn no_arguments_previews_the_default_with_a_hint() {
    let out = tessera().assert().success().get_output().stdout.clone();
    let text = String::from_utf8(out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines.len() >= 5);
    assert!(text.contains('⣿'), "braille preview expected");
    assert!(lines.last().unwrap().starts_with("hint:"));
    assert!(text.contains("9 tiles"));
}

/// The piped hint names a command the user can paste as it is: `cargo
/// run --release --` when cargo started tessera (a fresh clone), `tessera`
/// when that name on the PATH is this program, else the path it was run
/// by.
#[test]
fn the_hint_names_a_command_that_runs() {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_tessera"));
    let hint = |c: &mut assert_cmd::Command| {
        let out = c.assert().success().get_output().stdout.clone();
        let text = String::from_utf8(out).unwrap();
        text.lines().last().unwrap().to_string()
    };
    let by_cargo = hint(
        tessera()
            .env("CARGO", "cargo")
            .env("CARGO_MANIFEST_DIR", "."),
    );
    assert!(
        by_cargo.contains("`cargo run --release -- new my.toml`"),
        "{by_cargo}"
    );
    let bare = |c: &mut assert_cmd::Command| {
        c.env_remove("CARGO").env_remove("CARGO_MANIFEST_DIR");
    };
    let mut c = tessera();
    bare(&mut c);
    c.env("PATH", "/usr/bin:/bin");
    let by_path = hint(&mut c);
    assert!(
        by_path.contains(&format!("`{} new my.toml`", bin.display())),
        "{by_path}"
    );
    let mut c = tessera();
    bare(&mut c);
    c.env("PATH", bin.parent().unwrap());
    let installed = hint(&mut c);
    assert!(installed.contains("`tessera new my.toml`"), "{installed}");
}

#[test]
fn preview_respects_width_and_height() {
    for (w, h) in [(40usize, 12usize), (80, 24), (120, 40)] {
        let out = tessera()
            .args([
                "preview",
                "--width",
                &w.to_string(),
                "--height",
                &h.to_string(),
            ])
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines.len() <= h, "{} lines for height {h}", lines.len());
        for l in &lines[..lines.len() - 1] {
            assert!(
                l.chars().count() <= w,
                "line of {} for width {w}",
                l.chars().count()
            );
        }
    }
}

#[test]
fn ascii_preview_uses_only_ascii() {
    let out = tessera()
        .args(["preview", "--ascii", "--width", "60", "--height", "20"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    let image: String = text.lines().take(text.lines().count() - 1).collect();
    assert!(image.is_ascii());
    assert!(image.contains('@'));
}

#[test]
fn motif_preview() {
    let run = |args: &[&str]| {
        let out = tessera().args(args).assert().success();
        String::from_utf8_lossy(&out.get_output().stdout).to_string()
    };
    let motif = run(&["preview", "--motif", "--width", "30", "--height", "15"]);
    assert!(motif.contains('⣿'));
    // the raster is the library's drawing of the one motif (15 rows less
    // the caption's), not the tiled layout's
    let l = tessera::pattern::load::load(None).unwrap();
    let b = tessera::design::build(&l).unwrap();
    let o = tessera::render::preview::Options {
        style: tessera::render::preview::Style::Braille,
        cols: 30,
        rows: 14,
    };
    let want = tessera::render::preview::of_built(&b, true, None, &[], o);
    let got: Vec<&str> = motif.lines().collect();
    assert_eq!(
        got[..got.len() - 1],
        want.iter().map(String::as_str).collect::<Vec<_>>()[..]
    );
    let tiled = run(&["preview", "--width", "30", "--height", "15"]);
    assert_ne!(tiled.lines().next(), motif.lines().next());
}

#[test]
fn export_svg_has_one_path_per_tile() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.svg");
    tessera()
        .args(["export", "--format", "svg", "-o"])
        .arg(&out)
        .assert()
        .success();
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.starts_with("<?xml"));
    assert!(svg.contains("width=\"150.000mm\""));
    assert_eq!(svg.matches("<path id=\"tile-").count(), 9);
    assert!(svg.trim_end().ends_with("</svg>"));
    // nothing left behind but the output
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn info_json_reports_the_numbers() {
    let out = tessera()
        .args(["info", "--json"])
        .arg(fixture("rule-r5-repeat.toml"))
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    let v = &v["layout"];
    assert_eq!(v["tiles"], 10);
    assert!((v["covered_area"].as_f64().unwrap() - 4000.0).abs() < 1e-6);
    assert!((v["coverage"].as_f64().unwrap() - 4000.0 / 22500.0).abs() < 1e-6);
    // 40 squares of perimeter 40
    assert!((v["path_length"].as_f64().unwrap() - 1600.0).abs() < 1e-6);
    tessera()
        .arg("info")
        .assert()
        .success()
        .stdout(predicate::str::contains("tiles            9"));
}

#[test]
fn fmt_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    // the pictures of image fields, which a pattern names relative to its
    // folder (fmt writes the path as it was)
    std::fs::copy(fixture("gradient.png"), dir.path().join("gradient.png")).unwrap();
    // and the garment pieces' drawings
    std::fs::create_dir(dir.path().join("pieces")).unwrap();
    for p in std::fs::read_dir(fixture("pieces")).unwrap() {
        let p = p.unwrap().path();
        std::fs::copy(&p, dir.path().join("pieces").join(p.file_name().unwrap())).unwrap();
    }
    let mut rewritten = 0;
    for f in std::fs::read_dir(fixture("")).unwrap() {
        let f = f.unwrap().path();
        if f.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let once = dir.path().join("once.toml");
        tessera()
            .arg("fmt")
            .arg(&f)
            .arg("-o")
            .arg(&once)
            .assert()
            .success();
        let a = tessera()
            .arg("fmt")
            .arg(&once)
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        let b = std::fs::read(&once).unwrap();
        assert_eq!(a, b, "{}: fmt is not stable", f.display());
        // and what it writes is the canonical TOML of the pattern, with no
        // comment left: a copy of the input would not be
        let text = String::from_utf8(b).unwrap();
        let input = std::fs::read_to_string(&f).unwrap();
        let p = tessera::pattern::load::parse(&f.display().to_string(), &input)
            .unwrap()
            .pattern;
        assert_eq!(text, tessera::pattern::load::to_toml_spelt_out(&p).unwrap());
        assert!(tessera::pattern::load::comment_lines(&text).is_empty());
        // every default spelt out, those whose absence means the default too
        for key in [
            "material = ",
            "printer = ",
            "min_island_area = ",
            "openings = ",
        ] {
            assert!(text.contains(key), "{}: no {key}", f.display());
        }
        rewritten += usize::from(text != input);
        let i1 = tessera()
            .args(["info", "--json"])
            .arg(&f)
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        let i2 = tessera()
            .args(["info", "--json"])
            .arg(&once)
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        assert_eq!(i1, i2, "{}: saved pattern differs", f.display());
    }
    // every fixture has comments, so fmt rewrote each
    assert!(rewritten >= 20, "{rewritten}");
}

#[test]
fn new_writes_the_default_and_refuses_to_overwrite() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("mine.toml");
    tessera().arg("new").arg(&p).assert().success();
    tessera().arg("info").arg(&p).assert().success();
    std::fs::write(&p, "keep me").unwrap();
    tessera()
        .arg("new")
        .arg(&p)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--force"));
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "keep me");
    tessera()
        .arg("new")
        .arg(&p)
        .arg("--force")
        .assert()
        .success();
}

/// (file text, what stderr must contain)
const BAD: &[(&str, &str, &[&str])] = &[
    (
        "malformed TOML",
        "[primitive]\nshape = \"square\"\nsize = 10.0\n[[rules]\nrule = \"x\"\n",
        &["bad.toml:4:"],
    ),
    (
        "unknown rule",
        "[primitive]\nshape = \"square\"\nsize = 10.0\n\n[[rules]]\nrule = \"repeat\"\ncount = 3\n\n[[rules]]\nrule = \"twist\"\n",
        &[
            "bad.toml:10:8",
            "rule 2",
            "twist",
            "replace, add, scale, mirror, repeat, rotate, skew, screen, bezier",
        ],
    ),
    (
        "unknown primitive",
        "[primitive]\nshape = \"squre\"\nsize = 10.0\n",
        &["bad.toml:2:9", "squre", "`hexagon`"],
    ),
    (
        "unknown key",
        "[primitive]\nshape = \"square\"\nsize = 10.0\n\n[[rules]]\nrule = \"repeat\"\ncout = 3\n",
        &["bad.toml:7:1", "rule 1 (repeat)", "cout", "`count`"],
    ),
    (
        "unknown top-level key",
        "naem = \"x\"\n[primitive]\nshape = \"square\"\nsize = 10.0\n",
        &["bad.toml:1:1", "naem", "`name`"],
    ),
    (
        "missing field",
        "[primitive]\nshape = \"square\"\nsize = 10.0\n\n[[rules]]\nrule = \"rotate\"\n",
        &[
            "bad.toml:5:1",
            "rule 1 (rotate)",
            "missing field `angle`",
            "help:",
        ],
    ),
    (
        "missing size",
        "[primitive]\nshape = \"hexagon\"\n",
        &["bad.toml:1:2", "no `size`", "help:"],
    ),
    (
        "zero size",
        "[primitive]\nshape = \"square\"\nsize = 0.0\n",
        &["bad.toml:3:1", "size must be greater than 0", "0 < size"],
    ),
    (
        "negative size",
        "[primitive]\nshape = \"circle\"\nsize = -3.0\n",
        &["bad.toml:3:1", "got -3"],
    ),
    (
        "count beyond the limit",
        "[primitive]\nshape = \"square\"\nsize = 10.0\n\n[[rules]]\nrule = \"rotate\"\nangle = 5.0\n\n[[rules]]\nrule = \"repeat\"\ncount = 100000\n",
        &[
            "bad.toml:11:1",
            "rule 2 (repeat)",
            "count = 100000",
            "1 to 500",
        ],
    ),
    (
        "too many polygons",
        "[primitive]\nshape = \"square\"\nsize = 0.5\npaint = \"fill\"\n[tiling]\ngap = 0.1\ncount = [1000, 1000]\n",
        &["bad.toml:5:", "tiling", "more than the limit", "help:"],
    ),
    (
        "motif too large",
        "[primitive]\nshape = \"square\"\nsize = 1.0\n[[rules]]\nrule = \"repeat\"\ncount = 500\n[[rules]]\nrule = \"repeat\"\ncount = 500\n",
        &["bad.toml:7:", "rule 2 (repeat)", "limit"],
    ),
    (
        // refused from the counts, before 75 000 thousand-gons are built
        // (13 s and 4 GB when the count was checked after the rule)
        "motif of 1000-gons too large",
        "[primitive]\nshape = \"circle\"\nsize = 10.0\nsegments = 1000\npaint = \"fill\"\n[[rules]]\nrule = \"repeat\"\ncount = 500\noffset = [0.1, 0.0]\n[[rules]]\nrule = \"repeat\"\ncount = 150\noffset = [0.0, 0.1]\n",
        &[
            "bad.toml:10:",
            "rule 2 (repeat)",
            "would make 75000 shapes (500 before it)",
            "help:",
        ],
    ),
    (
        // 500 nested rings of a thousand sides each, 6 mm apart: a single
        // union sweep holds all of them at every scan line (minutes);
        // refused from the estimate in about a second
        "motif too costly to union",
        "[primitive]\nshape = \"ngon\"\nsides = 1000\nsize = 40.0\nfillet = 4.0\npaint = \"stroke\"\nstroke_width = 0.1\n[[rules]]\nrule = \"repeat\"\ncount = 500\nrotate = 0.7\nscale = 0.999\n[tiling]\ncount = [1, 1]\n",
        &[
            "bad.toml:8:",
            "rule 1 (repeat)",
            "to union, more than the limit",
            "help: fewer or simpler shapes",
        ],
    ),
    (
        "bow-tie polygon",
        "[primitive]\nshape = \"polygon\"\nvertices = [[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]]\n",
        &[
            "bad.toml:3:",
            "self-intersecting: edge 1 (vertices 1 to 2) crosses edge 3",
        ],
    ),
    (
        "fabric on one line",
        "[primitive]\nshape = \"square\"\nsize = 10.0\n[tiling.fabric]\nshape = \"polygon\"\nvertices = [[0.0, 0.0], [50.0, 0.0], [100.0, 0.0]]\n",
        &["bad.toml:6:", "lie on one line", "tiling.fabric.vertices"],
    ),
    (
        "a huge but finite height",
        "[primitive]\nshape = \"square\"\nsize = 10.0\n[relief]\nheight = 1e9\n",
        &["bad.toml:5:", "at most 1000, got 1e9", "0 < height"],
    ),
    (
        "no tile on the fabric",
        "[primitive]\nshape = \"square\"\nsize = 200.0\n[tiling]\ntrim = \"whole\"\n",
        &[
            "bad.toml:4:",
            "no tile lies on the fabric",
            "trim = \"clip\"",
        ],
    ),
    (
        "duplicate key",
        "[primitive]\nshape = \"square\"\nsize = 10.0\nsize = 20.0\n",
        &["bad.toml:4:", "duplicate key", "once"],
    ),
    (
        "a string for a number",
        "[primitive]\nshape = \"square\"\nsize = 10.0\n[tiling]\ngap = \"wide\"\n",
        &["bad.toml:5:", "invalid type", "a number"],
    ),
    (
        "undeclared label",
        "labels = [\"petal\"]\n[primitive]\nshape = \"square\"\nsize = 10.0\n[[rules]]\nrule = \"rotate\"\nangle = 3.0\ntarget = \"petl\"\n",
        &["bad.toml:8:1", "rule 1 (rotate)", "petl", "petal"],
    ),
    (
        "key for another shape",
        "[primitive]\nshape = \"square\"\nsize = 10.0\npoints = 5\n",
        &["bad.toml:4:1", "`points` does not apply to a square"],
    ),
    (
        "wrong type",
        "[primitive]\nshape = \"square\"\nsize = \"big\"\n",
        &["bad.toml:3:8", "invalid type"],
    ),
];

#[test]
fn bad_input_is_located_with_exit_code_2_and_no_output_file() {
    let dir = tempfile::tempdir().unwrap();
    for (what, text, needles) in BAD {
        let p = write(dir.path(), "bad.toml", text);
        let out = dir.path().join("out.svg");
        let assert = tessera()
            .args(["export", "--format", "svg"])
            .arg(&p)
            .arg("-o")
            .arg(&out)
            .assert()
            .code(2);
        let err = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
        assert!(!err.contains("panicked"), "{what}: {err}");
        for n in *needles {
            assert!(err.contains(n), "{what}: expected {n:?} in:\n{err}");
        }
        // one error, located in the file, and one help line
        let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
        assert_eq!(errors.len(), 1, "{what}: {err}");
        let at = errors[0].trim_start_matches("error: ");
        let mut parts = at.splitn(4, ':');
        let (file, line, col) = (parts.next(), parts.next(), parts.next());
        assert!(
            file.is_some_and(|f| f.ends_with("bad.toml"))
                && line.is_some_and(|l| l.parse::<usize>().is_ok_and(|n| n > 0))
                && col.is_some_and(|c| c.parse::<usize>().is_ok_and(|n| n > 0)),
            "{what}: not located: {err}"
        );
        assert_eq!(
            err.lines()
                .filter(|l| l.trim_start().starts_with("help:"))
                .count(),
            1,
            "{what}: {err}"
        );
        assert_eq!(
            std::fs::read_to_string(&p).unwrap(),
            *text,
            "{what}: the input changed"
        );
        assert!(!out.exists(), "{what}: an output file was written");
        // nothing but the input in the folder
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "{what}: temporary files left"
        );
    }
}

#[test]
fn a_failed_export_leaves_an_existing_file_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "bad.toml",
        "[primitive]\nshape = \"square\"\nsize = 0.0\n",
    );
    let out = write(dir.path(), "out.svg", "previous");
    tessera()
        .args(["export", "--format", "svg"])
        .arg(&p)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(2);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous");
}

#[test]
fn missing_files_and_unwritable_outputs_are_exit_2() {
    tessera()
        .args(["info", "/nonexistent/pattern.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "cannot read /nonexistent/pattern.toml",
        ));
    tessera()
        .args(["export", "-o", "/nonexistent/dir/out.svg"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("cannot write"));
    tessera().args(["preview", "--bogus"]).assert().code(2);
}

#[test]
fn render_writes_stl_and_obj_that_info_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let stl = dir.path().join("out.stl");
    tessera()
        .arg("render")
        .arg("-o")
        .arg(&stl)
        .assert()
        .success()
        .stderr(predicate::str::contains("watertight"));
    let bytes = std::fs::read(&stl).unwrap();
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!(bytes.len(), 84 + 50 * n, "binary STL size");
    let out = tessera()
        .args(["info", "--json"])
        .arg(&stl)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["mesh"]["triangles"], n);
    assert_eq!(v["mesh"]["check"]["watertight"], true);
    assert_eq!(v["import"]["as_read"]["watertight"], true);
    let ascii = dir.path().join("out-ascii.stl");
    tessera()
        .args(["render", "--ascii", "-o"])
        .arg(&ascii)
        .assert()
        .success();
    assert!(
        std::fs::read_to_string(&ascii)
            .unwrap()
            .starts_with("solid ")
    );
    let obj = dir.path().join("out.obj");
    tessera()
        .arg("render")
        .arg(fixture("rule-r5-repeat.toml"))
        .arg("-o")
        .arg(&obj)
        .assert()
        .success();
    tessera()
        .arg("info")
        .arg(&obj)
        .assert()
        .success()
        .stdout(predicate::str::contains("volume           8000.000 mm³"));
}

#[test]
fn pattern_info_includes_the_relief_mesh() {
    let out = tessera()
        .args(["info", "--json"])
        .arg(fixture("rule-r3-scale.toml"))
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["layout"]["tiles"], 16);
    // 16 bars of 100 mm² × 2 mm
    assert!((v["mesh"]["volume"].as_f64().unwrap() - 3200.0).abs() < 1e-6);
    assert_eq!(v["mesh"]["check"]["watertight"], true);
}

#[test]
fn bad_meshes_and_mesh_outputs_are_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "junk.stl", "this is not a mesh");
    tessera()
        .arg("info")
        .arg(&p)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("junk.stl").and(predicate::str::contains("help:")));
    let out = dir.path().join("out.ply");
    tessera()
        .arg("render")
        .arg("-o")
        .arg(&out)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(".stl or .obj"));
    assert!(!out.exists());
    let bad = write(
        dir.path(),
        "bad.toml",
        "[primitive]\nshape = \"square\"\nsize = 10.0\n[relief]\nkind = \"hollow\"\n",
    );
    let stl = dir.path().join("x.stl");
    tessera()
        .arg("render")
        .arg(&bad)
        .arg("-o")
        .arg(&stl)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("relief.wall"));
    assert!(!stl.exists());
}

#[test]
fn an_empty_xdg_config_home_counts_as_unset() {
    let d = tempfile::tempdir().unwrap();
    let out = tessera()
        .args(["profiles", "--json"])
        .env("XDG_CONFIG_HOME", "")
        .env("HOME", d.path())
        .env_remove("TESSERA_PROFILES")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    let search: Vec<String> = v["search"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect();
    let home = d
        .path()
        .join(".config/tessera/profiles")
        .display()
        .to_string();
    assert_eq!(search, vec!["profiles".to_string(), home], "{search:?}");
}

#[test]
fn negative_option_values_reach_the_range_check() {
    for args in [
        vec!["slice", "--layer-height", "-1", "-o"],
        vec!["layers", "--layer-height", "-1"],
    ] {
        let d = tempfile::tempdir().unwrap();
        let mut c = tessera();
        c.args(&args);
        if args[0] == "slice" {
            c.arg(d.path().join("o.gcode"));
        }
        let out = c.assert().code(2).get_output().clone();
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains("--layer-height -1 is out of range"), "{err}");
        // the limits read as people write them (0.8 × a 0.4 mm nozzle)
        assert!(
            err.contains("help: 0.04 to 0.32\n") || err.trim_end().ends_with("0.04 to 0.32"),
            "{err}"
        );
        assert!(!d.path().join("o.gcode").exists());
    }
}

#[test]
fn a_file_of_another_format_is_not_read_as_a_pattern() {
    let dir = tempfile::tempdir().unwrap();
    let ply = write(dir.path(), "m.ply", "ply\nformat ascii 1.0\nend_header\n");
    for cmd in [vec!["preview"], vec!["check"], vec!["info"]] {
        let out = tessera()
            .args(&cmd)
            .arg(&ply)
            .assert()
            .code(2)
            .get_output()
            .clone();
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(
            err.contains("a .ply file is not a pattern"),
            "{cmd:?}: {err}"
        );
        assert!(
            err.contains("help: patterns are .toml files; meshes (.stl"),
            "{err}"
        );
    }
    let gcode = dir.path().join("o.gcode");
    tessera()
        .arg("slice")
        .arg(&ply)
        .arg("-o")
        .arg(&gcode)
        .assert()
        .code(2);
    assert!(!gcode.exists());
}

/// Bad input that is not a pattern's text: each exit 2 with one error that
/// names the file or option (a position only where the file has lines)
/// and one help line.
#[test]
fn bad_files_and_options_are_named_exactly_with_help() {
    let d = tempfile::tempdir().unwrap();
    // a byte that is not UTF-8, on line 2
    let bad8 = d.path().join("latin1.toml");
    std::fs::write(&bad8, b"name = \"ok\"\nlabels = [\"caf\xe9\"]\n").unwrap();
    let gcode = write(d.path(), "notes.gcode", "just some text\n");
    let ply = write(d.path(), "scan.ply", "ply\nformat ascii 1.0\nend_header\n");
    // a binary STL of one triangle with a NaN corner
    let nan = d.path().join("nan.stl");
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&1u32.to_le_bytes());
    b.extend_from_slice(&[0u8; 12]);
    for c in [0.0f32, 0.0, 0.0, 10.0, 0.0, 0.0, f32::NAN, 10.0, 0.0] {
        b.extend_from_slice(&c.to_le_bytes());
    }
    b.extend_from_slice(&[0u8; 2]);
    std::fs::write(&nan, &b).unwrap();
    let cases: Vec<(Vec<std::ffi::OsString>, String)> = vec![
        (
            vec!["check".into(), bad8.clone().into()],
            format!("error: {}:2:15: byte 0xe9 is not UTF-8", bad8.display()),
        ),
        (
            vec!["layers".into(), gcode.clone().into()],
            format!("error: {}: no ;LAYER: comments", gcode.display()),
        ),
        (
            vec![
                "slice".into(),
                "--layer-height".into(),
                "5".into(),
                "-o".into(),
                d.path().join("o.gcode").into(),
            ],
            "error: --layer-height: --layer-height 5 is out of range".into(),
        ),
        (
            vec!["check".into(), ply.clone().into()],
            format!("error: {}: a .ply file is not a pattern", ply.display()),
        ),
        (
            vec!["info".into(), nan.clone().into()],
            format!(
                "error: {}: triangle 1 has a corner that is not a finite number",
                nan.display()
            ),
        ),
        (
            vec![
                "slice".into(),
                nan.clone().into(),
                "-o".into(),
                nan.clone().into(),
            ],
            "nan.stl".into(),
        ),
        (
            vec!["check".into(), d.path().join("missing.toml").into()],
            "No such file".into(),
        ),
        (
            vec!["slice".into(), "--layer-heigt".into(), "0.2".into()],
            "help: did you mean --layer-height?".into(),
        ),
        (
            vec![
                "slice".into(),
                "--walls".into(),
                "wide".into(),
                "-o".into(),
                "x.gcode".into(),
            ],
            "help: one of: variable, classic".into(),
        ),
        (vec!["slice".into()], "not provided: --output".into()),
        (
            vec![
                "export".into(),
                "-o".into(),
                d.path().join("no/such/dir/out.svg").into(),
            ],
            "cannot write".into(),
        ),
    ];
    let listing = |d: &Path| {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| {
                let p = e.unwrap().path();
                (
                    p.display().to_string(),
                    std::fs::read(&p).unwrap_or_default(),
                )
            })
            .collect();
        v.sort();
        v
    };
    let before = listing(d.path());
    for (args, want) in cases {
        let o = tessera()
            .current_dir(d.path())
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(&want),
            "{args:?}: expected {want:?} in:\n{err}"
        );
        assert_eq!(
            err.lines().filter(|l| l.starts_with("error:")).count(),
            1,
            "{args:?}: {err}"
        );
        assert_eq!(
            err.lines()
                .filter(|l| l.trim_start().starts_with("help:"))
                .count(),
            1,
            "{args:?}: {err}"
        );
        assert!(
            !err.contains(":1:1:"),
            "{args:?}: a made-up position: {err}"
        );
        // no output written, every input as it was
        assert_eq!(listing(d.path()), before, "{args:?}");
    }
    assert_eq!(
        std::fs::read(&bad8).unwrap(),
        b"name = \"ok\"\nlabels = [\"caf\xe9\"]\n"
    );
}

#[test]
fn the_tests_run_the_binary_in_a_home_of_its_own() {
    // a user's own profiles never reach a test: the search is under the
    // scratch home, and only the embedded profiles and the project's own
    // (`./profiles`, the tests' working folder) are found
    let out = tessera().arg("profiles").assert().success();
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    let searched = text.lines().find(|l| l.starts_with("searched:")).unwrap();
    assert!(searched.contains("isolated-home"), "{searched}");
    if let Some(home) = std::env::var_os("HOME").filter(|h| !h.is_empty()) {
        let real = format!("{}/.config", home.to_string_lossy());
        assert!(!searched.contains(&real), "{searched}");
    }
    assert!(
        text.lines()
            .filter(|l| l.starts_with("  "))
            .all(|l| l.contains("[embedded]") || l.contains("[profiles/")),
        "{text}"
    );
}

/// Three `pla.toml` files, in `./profiles`, the user's config folder and
/// `$TESSERA_PROFILES`: each later folder replaces the profile of an
/// earlier one by name, so the one that wins is, step by step, the
/// working folder's (201 °C), the config folder's (202 °C), then
/// `$TESSERA_PROFILES`' (203 °C). The config folder is
/// `$XDG_CONFIG_HOME/tessera/profiles` when that is set and not empty,
/// else `~/.config/tessera/profiles`. Slicing takes the same one.
#[test]
fn profiles_replace_each_other_in_the_order_of_the_folders() {
    let d = tempfile::tempdir().unwrap();
    let pla = |dir: &std::path::Path, t: u32| {
        let m = dir.join("materials");
        std::fs::create_dir_all(&m).unwrap();
        let text = include_str!("../profiles/materials/pla.toml").replace(
            "nozzle_temperature = 215",
            &format!("nozzle_temperature = {t}"),
        );
        std::fs::write(m.join("pla.toml"), text).unwrap();
    };
    let (work, home, env, xdg) = (
        d.path().join("work"),
        d.path().join("home"),
        d.path().join("env"),
        d.path().join("xdg"),
    );
    // which pla wins, and where it came from
    let winner = |xdg_config: &str, profiles: Option<&std::path::Path>| {
        let mut c = tessera();
        c.current_dir(&work)
            .args(["profiles", "--json"])
            .env("HOME", &home)
            .env("XDG_CONFIG_HOME", xdg_config);
        if let Some(p) = profiles {
            c.env("TESSERA_PROFILES", p);
        }
        let out = c.assert().success().get_output().stdout.clone();
        let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        let m = v["materials"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == "pla")
            .unwrap()
            .clone();
        (
            m["profile"]["nozzle_temperature"].as_f64().unwrap(),
            m["origin"].as_str().unwrap().to_string(),
        )
    };
    let from = |dir: &std::path::Path| dir.join("materials/pla.toml").display().to_string();
    std::fs::create_dir_all(&work).unwrap();
    std::fs::create_dir_all(&home).unwrap();
    // none of the three yet: the embedded one
    assert_eq!(winner("", None), (215.0, "embedded".to_string()));
    pla(&work.join("profiles"), 201);
    assert_eq!(winner("", None).0, 201.0);
    // an empty XDG_CONFIG_HOME is unset: ~/.config is searched
    let config = home.join(".config/tessera/profiles");
    pla(&config, 202);
    assert_eq!(winner("", None), (202.0, from(&config)));
    pla(&env, 203);
    assert_eq!(winner("", Some(&env)), (203.0, from(&env)));
    // a set XDG_CONFIG_HOME takes ~/.config's place
    pla(&xdg.join("tessera/profiles"), 204);
    let xdg_s = xdg.display().to_string();
    assert_eq!(
        winner(&xdg_s, None),
        (204.0, from(&xdg.join("tessera/profiles")))
    );
    assert_eq!(winner(&xdg_s, Some(&env)).0, 203.0);
    // and the slicer heats to the winner's temperature after layer 0
    let gcode = d.path().join("o.gcode");
    tessera()
        .current_dir(&work)
        .env("HOME", &home)
        .env("XDG_CONFIG_HOME", "")
        .env("TESSERA_PROFILES", &env)
        .args(["slice", "--material", "pla", "-o"])
        .arg(&gcode)
        .assert()
        .success();
    let text = std::fs::read_to_string(&gcode).unwrap();
    assert!(
        text.lines().any(|l| l.starts_with("M109 S203")),
        "no M109 S203"
    );
    assert!(!text.contains("S201") && !text.contains("S202"));
}

/// The progress bar (indicatif) is drawn only on a terminal: slicing 25
/// layers, over the bar's 20, into a pipe leaves no bar and no carriage
/// return in what stderr says.
#[test]
fn no_progress_bar_when_stderr_is_not_a_terminal() {
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(fixture("default.toml"))
        .unwrap()
        .replace("height = 2.0", "height = 5.0");
    let p = d.path().join("tall.toml");
    std::fs::write(&p, text).unwrap();
    let out = d.path().join("tall.gcode");
    let o = tessera()
        .args(["slice", "-o"])
        .arg(&out)
        .arg(&p)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains("25 layers"), "{said}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("slicing [") && !err.contains('\r'), "{err:?}");
}

/// A variation's range far past any sensible value is refused before any
/// tile is placed, as a located error at the range with a help line, for
/// each parameter and for check and render alike, within 2 GB and a few
/// seconds. (A rotation range of 2³¹° once sampled 2³¹ turns of the
/// motif for the spacing and took all the memory there was.) A range of
/// many turns that is within bounds works on: a turn is sampled once.
#[test]
fn a_variation_range_past_its_bounds_is_refused_before_the_work() {
    let d = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(fixture("variation-noise.toml")).unwrap();
    for (from, to, at) in [
        ("range = [0.0, 45.0]", "range = [0.0, 2147483648]", 0),
        ("range = [0.0, 45.0]", "range = [-1e308, 45.0]", 0),
        ("range = [0.8, 1.0]", "range = [0.8, 1e9]", 1),
        ("range = [1.0, 3.0]", "range = [1.0, 2147483648]", 2),
    ] {
        assert!(base.contains(from));
        let f = write(d.path(), "v.toml", &base.replacen(from, to, 1));
        for cmd in ["check", "render"] {
            let out = d.path().join("v.stl");
            let r = common::limited(
                &[cmd.as_ref(), f.as_os_str(), "-o".as_ref(), out.as_os_str()]
                    [..if cmd == "check" { 2 } else { 4 }],
                2048,
                20.0,
            );
            assert_eq!(r.code, Some(2), "{to} {cmd}: {r:?}");
            assert!(
                r.stderr.contains(&format!("[at tiling.vary[{at}].range]"))
                    && r.stderr.contains("help: range = [min, max]"),
                "{to}: {}",
                r.stderr
            );
            assert!(!out.exists(), "nothing written for {to}");
        }
    }
    // within bounds, a hundred thousand turns: the spacing samples one
    let f = write(
        d.path(),
        "turns.toml",
        &base.replacen("range = [0.0, 45.0]", "range = [0.0, 36000000]", 1),
    );
    let r = common::limited(&["info".as_ref(), f.as_os_str()], 2048, 20.0);
    assert_eq!(r.code, Some(0), "{r:?}");
    assert!(r.stdout.contains("tiles            25"), "{}", r.stdout);
}

/// A repetition whose copies would grow past the 10 m a pattern may span
/// (500 copies at 10× each, 10⁴⁹⁹ times the first) is refused before it
/// is built, naming the first copy past the limit, at the scale that
/// grows it; once it wrote a 56-triangle mesh of what was left and
/// exited 0. A repetition that walks off by its offset is refused at
/// the count.
#[test]
fn a_repetition_past_the_span_is_refused_naming_the_first_copy() {
    let d = tempfile::tempdir().unwrap();
    let head = "[primitive]\nshape = \"square\"\nsize = 10.0\n\n[[rules]]\nrule = \"repeat\"\n";
    let grown = write(
        d.path(),
        "grown.toml",
        &format!("{head}count = 500\nscale = 10.0\n"),
    );
    let walked = write(
        d.path(),
        "walked.toml",
        &format!("{head}count = 500\noffset = [30.0, 0.0]\n"),
    );
    let tiled = write(
        d.path(),
        "tiled.toml",
        &format!("{head}count = 500\nscale = 10.0\n\n[tiling]\ncount = [2, 2]\n"),
    );
    for (f, key, copy) in [
        (
            &grown,
            "rules[0].scale",
            "copy 5 of 500 would reach 50000 mm",
        ),
        (&tiled, "rules[0].scale", "copy 5 of 500"),
        // the square's edge is 5 mm from its centre: copy 334 is the
        // first past 10 m, at 333 × 30 + 5 = 9995 + 30 mm
        (
            &walked,
            "rules[0].count",
            "copy 335 of 500 would reach 10025 mm",
        ),
    ] {
        let out = d.path().join("r.stl");
        let r = tessera()
            .arg("render")
            .arg(f)
            .arg("-o")
            .arg(&out)
            .assert()
            .code(2);
        let err = String::from_utf8_lossy(&r.get_output().stderr).to_string();
        assert!(
            err.contains(copy)
                && err.contains(&format!("[at {key}]"))
                && err.contains("rule 1 (repeat)")
                && err.contains("help: count ≤"),
            "{err}"
        );
        assert!(!out.exists());
    }
    // at the limit's edge it builds: 4 copies at 10× reach 5000 mm
    let edge = write(
        d.path(),
        "edge.toml",
        &format!("{head}count = 4\nscale = 10.0\n"),
    );
    tessera().arg("info").arg(&edge).assert().success();
}

/// A value a flag gave is blamed on the flag, as typed, never on a line
/// of the file that does not hold it (the pattern has no `pause_at`).
#[test]
fn a_flag_value_is_blamed_on_the_flag_not_the_file() {
    let f = fixture("rule-r4-mirror.toml");
    for (args, flag) in [
        (vec!["--pause-at", "50"], "--pause-at 50"),
        (vec!["--adhesion-height", "50"], "--adhesion-height 50"),
        (vec!["--pause-at", "0.05"], "--pause-at 0.05"),
    ] {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("o.gcode");
        let r = tessera()
            .arg("slice")
            .arg(&f)
            .args(&args)
            .arg("-o")
            .arg(&out)
            .assert()
            .code(2);
        let err = String::from_utf8_lossy(&r.get_output().stderr).to_string();
        assert!(
            err.starts_with(&format!("error: {flag}: a pause at")),
            "{err}"
        );
        assert!(!err.contains("rule-r4-mirror.toml"), "{err}");
        assert!(err.contains("help: "), "{err}");
        assert!(!out.exists());
    }
    // the same height from the file is the file's, at its line
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(&f).unwrap() + "\n[print]\npause_at = [50.0]\n";
    let p = write(d.path(), "p.toml", &text);
    let r = tessera()
        .arg("slice")
        .arg(&p)
        .arg("-o")
        .arg(d.path().join("o.gcode"))
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&r.get_output().stderr).to_string();
    assert!(
        err.contains("p.toml:") && err.contains("[at print.pause_at]"),
        "{err}"
    );
    // and a printer from the flag whose bed is too small names the flag
    let big = write(
        d.path(),
        "big.toml",
        "[primitive]\nshape = \"square\"\nsize = 10.0\npaint = \"fill\"\n\n[tiling]\nfabric = { shape = \"rect\", size = [300.0, 300.0] }\n",
    );
    let r = tessera()
        .arg("slice")
        .arg(&big)
        .args(["--printer", "klipper", "-o"])
        .arg(d.path().join("o.gcode"))
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&r.get_output().stderr).to_string();
    assert!(err.starts_with("error: --printer klipper: "), "{err}");
}

/// What `slice` says it left out agrees with what it points to: the layer
/// it names holds the most in `--report`'s column, the column adds up to
/// the total, `layers --layer N` draws that layer as "layer N of M", and
/// `check` (which measures the design, not the beads) passes without a
/// word of them.
#[test]
fn the_left_out_note_points_where_the_slivers_are() {
    let f = fixture("rule-r4-mirror.toml");
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("o.gcode");
    let r = tessera()
        .arg("slice")
        .arg(&f)
        .arg("--report")
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    let text = String::from_utf8_lossy(&r.get_output().stdout).to_string();
    let at = text.find("left out: ").expect(&text);
    let note = &text[at..];
    let note = &note[..note.find("\nlayer ").unwrap_or(note.len())];
    let num = |s: &str| s.trim().parse::<f64>().unwrap();
    let total = num(note["left out: ".len()..].split(" mm²").next().unwrap());
    let (layer, of) = {
        let at = note.split("the most on layer ").nth(1).unwrap();
        let mut w = at.split_whitespace();
        let n: usize = w.next().unwrap().parse().unwrap();
        w.next();
        let m: usize = w.next().unwrap().parse().unwrap();
        (n, m)
    };
    assert!(
        text.contains(&format!("--layer {layer}` draws that layer")),
        "{text}"
    );
    // the report's rows are numbered from 1, its last column the area
    let rows: Vec<(usize, f64)> = text
        .lines()
        .skip_while(|l| !l.starts_with("layer       z"))
        .skip(1)
        .take_while(|l| {
            l.trim_start()
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_digit())
        })
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w[0].parse().unwrap(), num(w[w.len() - 1]))
        })
        .collect();
    assert_eq!(rows.len(), of, "{text}");
    assert_eq!(rows[0].0, 1);
    let sum: f64 = rows.iter().map(|r| r.1).sum();
    assert!(
        (sum - total).abs() <= 0.01 * of as f64,
        "{sum} against {total}"
    );
    let most = rows.iter().map(|r| r.1).fold(0.0, f64::max);
    assert!((rows[layer - 1].1 - most).abs() < 1e-9, "{rows:?}");
    // the layers view numbers the same way, with the G-code's own index
    let r = tessera()
        .arg("layers")
        .arg(&out)
        .args(["--layer", &layer.to_string()])
        .assert()
        .success();
    let view = String::from_utf8_lossy(&r.get_output().stdout).to_string();
    assert!(
        view.contains(&format!("layer {layer} of {of} (;LAYER:{})", layer - 1)),
        "{view}"
    );
    let r = tessera()
        .arg("layers")
        .arg(&out)
        .args(["--layer", "0"])
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&r.get_output().stderr).to_string();
    assert!(err.contains(&format!("--layer 1 to {of}")), "{err}");
    // check says nothing of slivers: it measures the design
    let r = tessera().arg("check").arg(&f).assert();
    let c = String::from_utf8_lossy(&r.get_output().stdout).to_string();
    assert!(!c.contains("left out"), "{c}");
    assert!(note.contains("check` does not list them"), "{note}");
}

/// The help texts: every option of `slice` has a line of its own, and
/// `export` names every format it writes.
#[test]
fn help_texts_describe_every_option_and_format() {
    let r = tessera().args(["export", "--help"]).assert().success();
    let h = String::from_utf8_lossy(&r.get_output().stdout).to_string();
    let summary = h.lines().next().unwrap();
    for f in ["SVG", "OpenSCAD", "3MF"] {
        assert!(
            summary.contains(f) || h.lines().take(3).any(|l| l.contains(f)),
            "{h}"
        );
    }
    for cmd in ["slice", "layers"] {
        let r = tessera().args([cmd, "--help"]).assert().success();
        let h = String::from_utf8_lossy(&r.get_output().stdout).to_string();
        // clap's long help puts an option's description on the line
        // after it, indented further: an option followed by another
        // option (or the end) has none
        let lines: Vec<&str> = h.lines().collect();
        let is_option = |l: &str| {
            let t = l.trim_start();
            (t.starts_with("--") || t.starts_with("-")) && l.len() - t.len() <= 6
        };
        for (i, l) in lines.iter().enumerate().filter(|(_, l)| is_option(l)) {
            let next = lines.get(i + 1).copied().unwrap_or("");
            let described = !next.trim().is_empty() && !is_option(next);
            assert!(described, "{cmd} --help: `{}` has no description", l.trim());
        }
    }
}
