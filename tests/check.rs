//! Printability checks, texture metrics and sweeps: each check fires on a
//! pattern built to break its limit by a known amount and stays quiet just
//! past the limit; metrics match hand-computed values; a sweep's rows agree
//! with `tessera check` on each variant.

mod common;

use common::fixture;

use tessera::check::{Kind, Limits, Report, check};
use tessera::design::build;
use tessera::pattern::load::parse;
use tessera::pipeline::Session;

fn report(text: &str) -> Report {
    let l = parse("check.toml", text).unwrap_or_else(|e| panic!("{e}"));
    let b = build(&l).unwrap_or_else(|e| panic!("{e}"));
    let m = Session::loaded(l.clone())
        .located(Session::mesh)
        .unwrap_or_else(|e| panic!("{e}"));
    check(&l.pattern, &b, Some(&m), &Limits::of(&l.pattern).unwrap())
}

/// The violations of one kind, as measured values.
fn measured(r: &Report, k: Kind) -> Vec<f64> {
    r.violations
        .iter()
        .filter(|v| v.kind == k)
        .map(|v| v.measured)
        .collect()
}

fn rect(w: f64, h: f64) -> String {
    format!(
        "[primitive]\nshape = \"polygon\"\nvertices = [[0.0, 0.0], [{w}, 0.0], [{w}, {h}], [0.0, {h}]]\npaint = \"fill\"\n"
    )
}

const ONE_TILE: &str = "\n[tiling]\ncount = [1, 1]\n";

#[test]
fn thickness_fires_below_t_and_not_just_above() {
    let thin = report(&format!("{}{ONE_TILE}", rect(20.0, 1.8)));
    let m = measured(&thin, Kind::Thickness);
    assert_eq!(m.len(), 1, "{}", thin.table(0));
    assert!((m[0] - 1.8).abs() < 0.01, "measured {m:?}");
    let v = &thin
        .violations
        .iter()
        .find(|v| v.kind == Kind::Thickness)
        .unwrap();
    assert_eq!(v.limit, 2.0);
    assert_eq!(v.tile, Some(0));
    assert!(v.fix.contains("2 mm"), "{}", v.fix);
    let ok = report(&format!("{}{ONE_TILE}", rect(20.0, 2.05)));
    assert!(measured(&ok, Kind::Thickness).is_empty(), "{}", ok.table(0));
}

#[test]
fn a_thin_stroke_names_the_stroke_width_in_its_fix() {
    let r = report(&format!(
        "[primitive]\nshape = \"square\"\nsize = 20.0\nfillet = 3.0\npaint = \"stroke\"\nstroke_width = 1.5\n{ONE_TILE}"
    ));
    let v = r
        .violations
        .iter()
        .find(|v| v.kind == Kind::Thickness)
        .unwrap();
    assert!((v.measured - 1.5).abs() < 0.01, "{}", r.table(0));
    assert!(v.fix.contains("stroke width to 2 mm"), "{}", v.fix);
}

#[test]
fn gap_fires_inside_a_tile_and_across_seams() {
    // two 10 mm squares 0.8 mm apart in one tile
    let pair = |d: f64| {
        format!(
            "[primitive]\nshape = \"square\"\nsize = 10.0\nfillet = 1.5\npaint = \"fill\"\n\n[[rules]]\nrule = \"repeat\"\ncount = 2\noffset = [{}, 0.0]\n{ONE_TILE}",
            10.0 + d
        )
    };
    let m = measured(&report(&pair(0.8)), Kind::Gap);
    assert_eq!(m.len(), 1);
    assert!((m[0] - 0.8).abs() < 0.002, "{m:?}");
    assert!(measured(&report(&pair(1.05)), Kind::Gap).is_empty());
    // one square a tile, tiles 0.7 mm apart: the gap is at the seams
    let seams = |g: f64| {
        format!(
            "[primitive]\nshape = \"square\"\nsize = 10.0\nfillet = 1.5\npaint = \"fill\"\n\n[tiling]\ngap = {g}\ncount = [2, 2]\n"
        )
    };
    let r = report(&seams(0.7));
    let gaps: Vec<_> = r
        .violations
        .iter()
        .filter(|v| v.kind == Kind::Gap)
        .collect();
    // the four side-by-side pairs, plus the diagonals, which are farther
    assert!(gaps.len() >= 4, "{}", r.table(0));
    let close = gaps
        .iter()
        .filter(|v| (v.measured - 0.7).abs() < 0.002)
        .count();
    assert_eq!(close, 4, "{}", r.table(0));
    assert!(gaps[0].message.contains("tile seam"));
    assert!(gaps[0].fix.contains("raise gap"), "{}", gaps[0].fix);
    assert!(measured(&report(&seams(1.05)), Kind::Gap).is_empty());
}

#[test]
fn a_hole_narrower_than_the_gap_fires() {
    // a mitred 2 mm band around a square leaves a hole of size − 2 mm
    let band = |s: f64| {
        format!(
            "[primitive]\nshape = \"square\"\nsize = {s}\npaint = \"stroke\"\nstroke_width = 2.0\njoin = \"miter\"\n{ONE_TILE}"
        )
    };
    let m = measured(&report(&band(2.7)), Kind::Gap);
    assert_eq!(m.len(), 1, "{m:?}");
    assert!((m[0] - 0.7).abs() < 0.01, "{m:?}");
    assert!(measured(&report(&band(3.1)), Kind::Gap).is_empty());
}

#[test]
fn radius_fires_on_tight_fillets_and_sharp_corners() {
    let sq = |f: f64| {
        format!(
            "[primitive]\nshape = \"square\"\nsize = 10.0\nfillet = {f}\npaint = \"fill\"\n{ONE_TILE}"
        )
    };
    let m = measured(&report(&sq(0.8)), Kind::Radius);
    assert_eq!(m.len(), 4, "one a corner: {m:?}");
    assert!(m.iter().all(|r| (r - 0.8).abs() < 0.03), "{m:?}");
    assert!(measured(&report(&sq(1.05)), Kind::Radius).is_empty());
    // a sharp right angle reads as the window over its turn: (r/2) / (π/2)
    let m = measured(&report(&sq(0.0)), Kind::Radius);
    assert_eq!(m.len(), 4);
    assert!(
        m.iter()
            .all(|r| (r - 1.0 / std::f64::consts::PI).abs() < 1e-3),
        "{m:?}"
    );
}

#[test]
fn bed_island_height_and_overhang_fire_at_their_limits() {
    let big = |s: f64| {
        format!(
            "[primitive]\nshape = \"square\"\nsize = {s}\nfillet = 2.0\npaint = \"fill\"\n\n[tiling]\ncount = [1, 1]\nfabric = {{ shape = \"rect\", origin = [0.0, 0.0], size = [300.0, 300.0] }}\n"
        )
    };
    let r = report(&big(222.0));
    let m = measured(&r, Kind::Bed);
    assert_eq!(m.len(), 1);
    assert!((m[0] - 222.0).abs() < 1e-6 && r.violations[0].limit == 220.0);
    assert!(measured(&report(&big(219.0)), Kind::Bed).is_empty());
    // a printer with a larger bed takes it
    let r = report(&format!("{}\n[print]\nprinter = \"klipper\"\n", big(222.0)));
    assert!(r.is_clean(), "{}", r.table(0));

    let island = |s: f64| {
        format!("[primitive]\nshape = \"square\"\nsize = {s}\npaint = \"fill\"\n{ONE_TILE}")
    };
    let m = measured(&report(&island(1.9)), Kind::Island);
    assert_eq!(m.len(), 1);
    assert!((m[0] - 3.61).abs() < 1e-6);
    assert!(measured(&report(&island(2.05)), Kind::Island).is_empty());

    let high = |h: f64| format!("{}\n[relief]\nheight = {h}\n", island(10.0));
    let m = measured(&report(&high(0.3)), Kind::Height);
    assert_eq!(m, vec![0.3]);
    assert!(measured(&report(&high(0.45)), Kind::Height).is_empty());

    // a 10 mm square lofted 2 mm to 1.5×: the corner leans out by
    // atan(0.5 · 5√2 / 2) = 60.5°, over PLA's 50°
    let loft = |s: f64| {
        format!(
            "{}\n[relief]\nkind = \"loft\"\nheight = 2.0\ntop_scale = {s}\n",
            island(10.0)
        )
    };
    let m = measured(&report(&loft(1.5)), Kind::Overhang);
    assert_eq!(m.len(), 1);
    let want = (0.5 * 5.0 * 2f64.sqrt() / 2.0).atan().to_degrees();
    assert!((m[0] - want).abs() < 1e-6, "{m:?} vs {want}");
    assert!(measured(&report(&loft(1.1)), Kind::Overhang).is_empty());
}

#[test]
fn a_clean_design_passes() {
    let r = report(
        "[primitive]\nshape = \"square\"\nsize = 10.0\nfillet = 1.5\npaint = \"fill\"\n\n[tiling]\ngap = 2.0\ntrim = \"whole\"\n",
    );
    // clipping the same tiles at the fabric edge leaves slivers and crumbs
    let clipped = report(
        "[primitive]\nshape = \"square\"\nsize = 10.0\nfillet = 1.5\npaint = \"fill\"\n\n[tiling]\ngap = 2.0\ntrim = \"clip\"\n",
    );
    assert!(clipped.count(Kind::Thickness) > 0 && clipped.count(Kind::Island) > 0);
    assert!(r.is_clean(), "{}", r.table(0));
}

#[test]
fn metrics_of_squares_on_a_grid() {
    let l = parse(
        "grid.toml",
        "[primitive]\nshape = \"square\"\nsize = 10.0\npaint = \"fill\"\n\n[tiling]\ngap = 2.0\ncount = [3, 3]\nfabric = { shape = \"rect\", origin = [0.0, 0.0], size = [36.0, 36.0] }\n\n[relief]\nheight = 2.0\n",
    )
    .unwrap();
    let b = build(&l).unwrap();
    let m = tessera::measure::metrics::metrics(
        &l.pattern,
        &b,
        &Session::loaded(l.clone()).located(Session::mesh).unwrap(),
    );
    let c = 900.0 / 1296.0;
    let close = |a: f64, b: f64, tol: f64| assert!((a - b).abs() <= tol, "{a} vs {b}");
    close(m.coverage, c, 1e-6);
    assert_eq!(m.period, [12.0, 12.0]);
    close(m.frequency[0], 1.0 / 12.0, 1e-12);
    close(m.element_to_gap.unwrap(), 5.0, 1e-9);
    close(m.protrusion_height, 2.0, 1e-9);
    close(m.edge_density, 9.0 * 40.0 / 1296.0, 1e-6);
    assert_eq!(m.islands, 9);
    // a two-level surface: Sa = 2c(1 − c)h, Sq = h √(c(1 − c)); the square
    // edges fall on cell boundaries, so the height map is exact
    close(m.sa, 2.0 * c * (1.0 - c) * 2.0, 1e-9);
    close(m.sq, 2.0 * (c * (1.0 - c)).sqrt(), 1e-9);
    // Sdr: each wall crossed by a forward difference adds √(1 + (h/d)²) − 1
    // per cell along the perimeter P: P d (√(1 + (h/d)²) − 1) / A
    let d = m.spacing;
    let sdr = 360.0 * d * ((1.0 + (2.0 / d).powi(2)).sqrt() - 1.0) / 1296.0 * 100.0;
    assert!((m.sdr - sdr).abs() / sdr < 0.02, "{} vs {sdr}", m.sdr);
}

fn tessera() -> assert_cmd::Command {
    common::tessera()
}

#[test]
fn check_cli_exit_codes_json_and_preview_marks() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, format!("{}{ONE_TILE}", rect(20.0, 1.8))).unwrap();
    let good = tmp.path().join("good.toml");
    std::fs::write(
        &good,
        "[primitive]\nshape = \"square\"\nsize = 10.0\nfillet = 1.5\npaint = \"fill\"\n\n[tiling]\ntrim = \"whole\"\n",
    )
    .unwrap();
    let out = tessera().arg("check").arg(&bad).assert().code(1);
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(text.contains("thickness") && text.contains("fix"), "{text}");
    let out = tessera()
        .args(["check", "--json"])
        .arg(&bad)
        .assert()
        .code(1);
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(v["printable"], false);
    let first = &v["violations"][0];
    for k in ["kind", "measured", "limit", "at", "tile", "fix"] {
        assert!(!first[k].is_null(), "{k} in {first}");
    }
    let out = tessera().arg("check").arg(&good).assert().code(0);
    assert!(String::from_utf8_lossy(&out.get_output().stdout).contains("no violations"));
    // bad input is exit code 2
    let unknown = tmp.path().join("printer.toml");
    std::fs::write(
        &unknown,
        "[primitive]\nshape = \"square\"\nsize = 10.0\n\n[print]\nprinter = \"nope\"\n",
    )
    .unwrap();
    let out = tessera().arg("check").arg(&unknown).assert().code(2);
    let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        err.contains("printer.toml:")
            && err.contains("unknown printer")
            && err.contains("prusa-mk3s"),
        "{err}"
    );
    // the preview marks what check finds
    let out = tessera()
        .args(["preview", "--violations", "--width", "40", "--height", "12"])
        .arg(&bad)
        .assert()
        .success();
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    // the raster, without the caption (which says "150×150 mm")
    let raster = |t: &str| -> String {
        let lines: Vec<&str> = t.lines().collect();
        lines[..lines.len() - 2].join("\n")
    };
    assert!(
        raster(&text).contains(tessera::render::preview::MARK),
        "{text}"
    );
    assert!(text.contains("violations (marked"), "{text}");
    let out = tessera()
        .args(["preview", "--violations", "--width", "40", "--height", "12"])
        .arg(&good)
        .assert()
        .success();
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(
        !raster(&text).contains(tessera::render::preview::MARK)
            && text.contains("printable: no violations")
    );
}

#[test]
fn sweep_rows_columns_and_verdicts_agree_with_check() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("grid.toml");
    std::fs::write(
        &p,
        "[primitive]\nshape = \"square\"\nsize = 10.0\nfillet = 1.5\npaint = \"fill\"\n\n[[rules]]\nrule = \"repeat\"\ncount = 2\noffset = [11.0, 0.0]\n\n[tiling]\ngap = 2.0\ncount = [2, 2]\n",
    )
    .unwrap();
    let csv = tmp.path().join("out.csv");
    let each = tmp.path().join("each");
    tessera()
        .arg("sweep")
        .arg(&p)
        .args([
            "--set",
            "tiling.gap=0.5,2",
            "--set",
            "repeat.count=1:3:1",
            "--set",
            "primitive.fillet=0.5,1.5",
        ])
        .arg("-o")
        .arg(&csv)
        .arg("--each")
        .arg(&each)
        .assert()
        .success();
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 2 * 3 * 2);
    let head: Vec<&str> = lines[0].split(',').collect();
    let mut want = vec!["variant", "tiling.gap", "repeat.count", "primitive.fillet"];
    want.extend(tessera::sweep::Columns::default().names());
    assert_eq!(head, want);
    let printable = head.iter().position(|c| *c == "printable").unwrap();
    let count = head.iter().position(|c| *c == "repeat.count").unwrap();
    let mut verdicts = std::collections::HashSet::new();
    for (i, line) in lines[1..].iter().enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), head.len(), "{line}");
        assert_eq!(cells[0], i.to_string());
        // the first setting varies slowest
        assert_eq!(cells[count], ((i / 2) % 3 + 1).to_string());
        let variant = each.join(format!("grid-{i:04}.toml"));
        assert!(variant.with_extension("svg").is_file() && variant.with_extension("stl").is_file());
        let code = tessera()
            .arg("check")
            .arg(&variant)
            .output()
            .unwrap()
            .status
            .code();
        let verdict = cells[printable];
        assert_eq!(code == Some(0), verdict == "yes", "variant {i}: {line}");
        verdicts.insert(verdict.to_string());
    }
    assert_eq!(verdicts.len(), 2, "both verdicts occur in this grid");
    // a bad key is a located error, exit 2, and no CSV
    let out2 = tmp.path().join("bad.csv");
    let out = tessera()
        .arg("sweep")
        .arg(&p)
        .args(["--set", "rotate.angle=1,2", "-o"])
        .arg(&out2)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        err.contains("--set rotate.angle") && err.contains("help:"),
        "{err}"
    );
    assert!(!out2.exists());
}

/// `check` and `slice` agree on the bed: one test serves both (centred,
/// not turned). On the 250 × 210 mm bed of prusa-mk3s a 240 × 200 print
/// fits; a 200 × 240 one fits only turned, and both refuse it.
#[test]
fn check_and_slice_agree_on_the_bed() {
    let d = tempfile::tempdir().unwrap();
    for ((w, h), fits) in [((240.0, 200.0), true), ((200.0, 240.0), false)] {
        let text = format!(
            "{}[tiling]\ncount = [1, 1]\n[tiling.fabric]\nshape = \"rect\"\nsize = [300.0, 300.0]\n[relief]\nheight = 1.0\n[print]\nprinter = \"prusa-mk3s\"\nadhesion_height = 0.2\n",
            rect(w, h)
        );
        let r = report(&text);
        let bed = r.violations.iter().find(|v| v.kind == Kind::Bed);
        assert_eq!(bed.is_none(), fits, "{w} × {h}: {}", r.table(0));
        if let Some(v) = bed {
            assert!(v.fix.contains("turned 90°"), "{}", v.fix);
        }
        let p = d.path().join("p.toml");
        std::fs::write(&p, &text).unwrap();
        let o = common::tessera()
            .arg("slice")
            .arg(&p)
            .arg("-o")
            .arg(d.path().join("p.gcode"))
            .output()
            .unwrap();
        assert_eq!(
            o.status.success(),
            fits,
            "{w} × {h}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

/// Any material slice takes, check takes too, with its profile's overhang
/// limit: a user's petg.toml, unknown to the bundled list.
#[test]
fn check_takes_a_users_material_and_its_overhang_limit() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path().join("profiles/materials");
    std::fs::create_dir_all(&dir).unwrap();
    let petg = include_str!("../profiles/materials/pla.toml")
        .replace("name = \"pla\"", "name = \"petg\"")
        .replace("max_overhang = 50", "max_overhang = 40");
    std::fs::write(dir.join("petg.toml"), petg).unwrap();
    let p = d.path().join("p.toml");
    std::fs::write(
        &p,
        format!(
            "{}{ONE_TILE}[print]\nmaterial = \"petg\"\n",
            rect(20.0, 20.0)
        ),
    )
    .unwrap();
    for cmd in ["check", "slice"] {
        let mut c = common::tessera();
        c.current_dir(d.path()).arg(cmd).arg(&p);
        if cmd == "slice" {
            c.arg("-o").arg(d.path().join("p.gcode"));
        }
        let o = c
            .env("TESSERA_PROFILES", d.path().join("profiles"))
            .output()
            .unwrap();
        let out = String::from_utf8_lossy(&o.stdout);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.code() != Some(2), "{cmd}: {err}");
        if cmd == "check" {
            assert!(out.contains("overhang ≤ 40° (petg)"), "{out}");
        }
    }
}

#[test]
fn the_embedded_default_passes_its_own_check() {
    let out = tessera().args(["check"]).assert().code(0);
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(text.contains("printable: no violations"), "{text}");
}

/// The kinds a fixture's check finds, by name.
fn broken(path: &std::path::Path) -> Vec<&'static str> {
    let l = tessera::pattern::load::load(Some(path)).unwrap();
    let b = build(&l).unwrap();
    let lim = Limits::of(&l.pattern).unwrap();
    let r = check(&l.pattern, &b, None, &lim);
    Kind::ALL
        .iter()
        .filter(|k| r.count(**k) > 0)
        .map(|k| k.name())
        .collect()
}

#[test]
fn every_figure_5_fixture_passes_or_says_what_it_breaks_and_fix_mends_it() {
    let d = tempfile::tempdir().unwrap();
    let mut mended = 0;
    for path in common::fixture_paths() {
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        if !name.starts_with("fig5") {
            continue;
        }
        let kinds = broken(&path);
        if kinds.is_empty() {
            continue;
        }
        // the comment names every limit it breaks, on purpose
        let text = std::fs::read_to_string(&path).unwrap();
        let comment: String = text.lines().filter(|l| l.starts_with('#')).collect();
        for k in &kinds {
            assert!(
                comment.contains("on purpose") && comment.contains(k),
                "{name} breaks {k} and its comment does not say so"
            );
        }
        // --fix writes a pattern that passes, and keeps the comments
        let out = d.path().join(format!("{name}.toml"));
        tessera()
            .args(["check", "--fix", "-o"])
            .arg(&out)
            .arg(&path)
            .assert()
            .code(0);
        assert!(
            broken(&out).is_empty(),
            "{name} still breaks {:?}",
            broken(&out)
        );
        let fixed = std::fs::read_to_string(&out).unwrap();
        assert!(fixed.contains("on purpose") && fixed.contains("round = \"auto\""));
        tessera().arg("check").arg(&out).assert().code(0);
        mended += 1;
    }
    assert_eq!(mended, 11, "the eleven Figure 5 fixtures");
}

#[test]
fn fix_says_what_it_cannot_mend_and_exits_1() {
    // the R9 curve's stroke caps read 0.968 mm, which no parameter of the
    // list changes
    let out = tessera()
        .args(["check", "--fix"])
        .arg(fixture("rule-r9-curve.toml"))
        .assert()
        .code(1);
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(text.contains("not fixed: 4 radius (limit 1 mm)"), "{text}");
    assert!(text.contains("try: "), "{text}");
    // with nothing mended, -o writes nothing: a copy of the input would
    // pass for a mended pattern
    let d = tempfile::tempdir().unwrap();
    let o = d.path().join("mended.toml");
    let out = tessera()
        .args(["check", "--fix", "-o"])
        .arg(&o)
        .arg(fixture("rule-r9-curve.toml"))
        .assert()
        .code(1);
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(text.contains("(no change helps)"), "{text}");
    assert!(text.contains("nothing written to"), "{text}");
    assert!(!o.exists(), "a file was written though no change helped");
    let out = tessera()
        .args(["check", "--fix", "--json", "-o"])
        .arg(&o)
        .arg(fixture("rule-r9-curve.toml"))
        .assert()
        .code(1);
    let j: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(j["written"], serde_json::Value::Null);
    assert!(!o.exists());
    // and a low relief is raised to two layers
    let d = tempfile::tempdir().unwrap();
    let low = d.path().join("low.toml");
    let src = std::fs::read_to_string(fixture("default.toml"))
        .unwrap()
        .replace("height = 2.0", "height = 0.3");
    std::fs::write(&low, src).unwrap();
    let out = tessera()
        .args(["check", "--fix"])
        .arg(&low)
        .assert()
        .code(0);
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(
        text.lines()
            .any(|l| l.starts_with("relief.height") && l.ends_with("0.4")),
        "{text}"
    );
}

/// What a sample of cargo-mutants found unchecked in `src/check`: where a
/// bed violation is placed, the tile a point on a tile's edge is in, and
/// islands one above the other.
#[test]
fn violations_sit_where_the_fault_is() {
    // a 222 mm square (fillets of 2 mm) on a 300 mm fabric from the
    // origin, one tile: the print's bounds are centred on the tile's
    // centre, and the bed violation is placed there
    let big = "[primitive]\nshape = \"square\"\nsize = 222.0\nfillet = 2.0\npaint = \"fill\"\n\n[tiling]\ncount = [1, 1]\nfabric = { shape = \"rect\", origin = [0.0, 0.0], size = [300.0, 300.0] }\n";
    let l = parse("check.toml", big).unwrap();
    let b = build(&l).unwrap();
    let r = report(big);
    let v = r.violations.iter().find(|v| v.kind == Kind::Bed).unwrap();
    let c = b.layout.tiles[0].bbox.center();
    assert!(
        (v.at[0] - c.x).abs() < 1e-6 && (v.at[1] - c.y).abs() < 1e-6,
        "{:?} vs {c}",
        v.at
    );
    // a point on a tile's lower left corner is in that tile
    let t = &b.layout.tiles[0].bbox;
    assert_eq!(tessera::check::tiles::tile_at(&b, t.min), Some(0));
    assert_eq!(tessera::check::tiles::tile_at(&b, t.max), Some(0));
    assert_eq!(
        tessera::check::tiles::tile_at(&b, t.min - glam::DVec2::splat(0.01)),
        None
    );
    // two 3 mm squares (wide enough not to be islands) one above the
    // other, 0.6 mm apart, in one tile: the gap between them is found
    // though their bounds do not overlap across
    let stacked = format!(
        "[primitive]\nshape = \"square\"\nsize = 3.0\npaint = \"fill\"\n\n[[rules]]\nrule = \"repeat\"\ncount = 2\noffset = [0.0, 3.6]\n{ONE_TILE}"
    );
    let m = measured(&report(&stacked), Kind::Gap);
    assert_eq!(m.len(), 1, "{m:?}");
    assert!((m[0] - 0.6).abs() < 1e-3, "{m:?}");
}

/// The check table lists the first violations and says how many more
/// there are; a short report has no such line.
#[test]
fn the_table_says_how_many_it_left_out() {
    let pair = "[primitive]\nshape = \"square\"\nsize = 10.0\nfillet = 1.5\npaint = \"fill\"\n\n[tiling]\ngap = 0.7\ncount = [3, 3]\n";
    let r = report(pair);
    let n = r.violations.len();
    assert!(n > 3, "{}", r.table(0));
    let t = r.table(2);
    assert!(t.contains(&format!("... and {} more", n - 2)), "{t}");
    assert!(!r.table(0).contains("more ("), "{}", r.table(0));
    assert!(!r.table(n).contains("more ("));
}

/// `check --fix` on tiles 0.7 mm apart at their seams raises the gap to
/// what the seams need, to a tenth of a millimetre up: 0.7 + (1.0 − 0.7)
/// = 1.0 mm; its table counts the gap faults before (the four seams side
/// by side and the diagonals, as the check counts them) and after (none).
#[test]
fn fix_raises_a_seam_gap_to_what_the_seams_need() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("seams.toml");
    std::fs::write(
        &p,
        "[primitive]\nshape = \"square\"\nsize = 10.0\nfillet = 1.5\npaint = \"fill\"\n\n[tiling]\ngap = 0.7\ncount = [2, 2]\n",
    )
    .unwrap();
    let before = report(&std::fs::read_to_string(&p).unwrap());
    let gaps = before.count(Kind::Gap);
    assert!(gaps >= 4);
    let out = d.path().join("fixed.toml");
    let o = tessera()
        .args(["check", "--fix", "-o"])
        .arg(&out)
        .arg(&p)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(o.status.code(), Some(0), "{text}");
    let fixed = std::fs::read_to_string(&out).unwrap();
    assert!(
        fixed.contains("gap = 1.0") || fixed.contains("gap = 1\n"),
        "{fixed}"
    );
    // the per-kind row: gap faults before and none after
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("gap ") && !l.contains("tiling.gap"))
        .unwrap_or_else(|| panic!("no gap row in\n{text}"));
    let nums: Vec<usize> = row
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    assert_eq!(nums, [gaps, 0], "{row}");
}

#[test]
fn turned_and_mirrored_tiles_each_get_their_copy_of_a_tiles_violations() {
    // p6m lays its asymmetric F twelve ways (turned, and mirrored and
    // turned); with limits its fillets break, every whole tile breaks them
    // as often, and each violation lies on its own tile
    let text = std::fs::read_to_string(fixture("wallpaper-p6m.toml")).unwrap()
        + "\n[print]\nmin_radius = 2.0\n";
    let l = parse("check.toml", &text).unwrap_or_else(|e| panic!("{e}"));
    let b = build(&l).unwrap();
    let r = report(&text);
    let mut per_tile = std::collections::BTreeMap::new();
    for v in r.violations.iter().filter(|v| v.kind == Kind::Radius) {
        let t = v.tile.expect("each in a tile");
        let bb = &b.layout.tiles[t].bbox;
        assert!(
            v.at[0] >= bb.min.x - 1e-3
                && v.at[0] <= bb.max.x + 1e-3
                && v.at[1] >= bb.min.y - 1e-3
                && v.at[1] <= bb.max.y + 1e-3,
            "{:?} off tile {t}",
            v.at
        );
        *per_tile.entry(t).or_insert(0) += 1;
    }
    let whole: Vec<usize> = (0..b.layout.tiles.len())
        .filter(|&t| !b.layout.tiles[t].clipped)
        .collect();
    let turns: std::collections::BTreeSet<(u64, bool)> = whole
        .iter()
        .map(|&t| {
            let tile = &b.layout.tiles[t];
            (tile.rotation.rem_euclid(360.0).to_bits(), tile.mirrored)
        })
        .collect();
    assert!(turns.len() >= 6, "{} turns and mirrors", turns.len());
    let counts: std::collections::BTreeSet<i32> = whole
        .iter()
        .map(|t| per_tile.get(t).copied().unwrap_or(0))
        .collect();
    assert_eq!(counts.len(), 1, "violations per whole tile: {counts:?}");
    assert!(counts.iter().all(|&n| n > 0));
}
