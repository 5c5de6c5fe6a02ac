//! How much the print stiffens the fabric, end to end: the cantilever
//! helper and the fabric profile it writes, the figures in `info
//! --metrics`, a sweep's columns and the `flex` check with its fix. The
//! model's own rules (springs in series along a strip, strips in
//! parallel) are worked out by hand in `src/measure/flex.rs`.

mod common;

use common::fixture;

use std::path::{Path, PathBuf};

use common::tessera;

/// Sharp 8 mm squares on a 10 mm pitch, 2 mm high, of PLA on `fabric`,
/// a 100 × 100 mm fabric: 10 × 10 tiles (whose sharp corners break the
/// radius limit, a check of another kind).
fn squares(dir: &Path, fabric: &str, extra: &str) -> PathBuf {
    // a file of its own for each variant
    let p = dir.join(format!("squares-{fabric}-{}.toml", extra.len()));
    std::fs::write(
        &p,
        format!(
            "[primitive]\nshape = \"square\"\nsize = 8.0\npaint = \"fill\"\n\n\
             [tiling]\ngap = 2.0\n\n[tiling.fabric]\nshape = \"rect\"\norigin = [0.0, 0.0]\nsize = [100.0, 100.0]\n\n\
             [relief]\nheight = 2.0\n\n[print]\nmaterial = \"pla\"\nfabric = \"{fabric}\"\n{extra}"
        ),
    )
    .unwrap();
    p
}

fn metrics(p: &Path, profiles: Option<&Path>) -> serde_json::Value {
    let mut c = tessera();
    if let Some(d) = profiles {
        c.env("TESSERA_PROFILES", d);
    }
    let out = c
        .args(["info", "--metrics", "--json"])
        .arg(p)
        .assert()
        .success();
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    v["metrics"].clone()
}

#[test]
fn the_cantilever_helper_writes_a_fabric_profile_that_patterns_use() {
    // 150 g/m², overhang 50 mm: c = 2.5 cm, G = 9.81e-3 · 150 · 2.5³
    let out = tessera()
        .args(["fabric", "--overhang", "50", "--weight", "150"])
        .assert()
        .success();
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(text.contains("= 22.99 µN·m"), "{text}");
    let d = tempfile::tempdir().unwrap();
    let fabrics = d.path().join("profiles/fabrics");
    std::fs::create_dir_all(&fabrics).unwrap();
    let f = fabrics.join("shirting.toml");
    tessera()
        .args([
            "fabric",
            "--overhang",
            "50",
            "--weight",
            "150",
            "--thickness",
            "0.3",
            "-o",
        ])
        .arg(&f)
        .assert()
        .success();
    // never over a file that is there
    tessera()
        .args(["fabric", "--overhang", "40", "--weight", "150", "-o"])
        .arg(&f)
        .assert()
        .code(2);
    let profile = std::fs::read_to_string(&f).unwrap();
    assert!(
        profile.contains("name = \"shirting\"") && profile.contains("rigidity = 22.99"),
        "{profile}"
    );
    let listed = tessera()
        .env("TESSERA_PROFILES", d.path().join("profiles"))
        .arg("profiles")
        .assert()
        .success();
    let listed = String::from_utf8_lossy(&listed.get_output().stdout).to_string();
    assert!(
        listed.contains("shirting") && listed.contains("denim"),
        "{listed}"
    );
    // the pattern's figures are against it: 10 × 10 squares of 8 mm, 2 mm
    // of PLA (E h³ / 12 = 2333 N·mm, 100 000 times the fabric): the rows
    // of tiles bend at their gaps alone, 8/10 of the strips at about
    // p / g = 5 times the fabric, the rest at 1: about ×4.2 along x and y
    let m = metrics(
        &squares(d.path(), "shirting", ""),
        Some(&d.path().join("profiles")),
    );
    let flex = &m["flex"];
    assert_eq!(flex["fabric_rigidity"], 22.99);
    assert_eq!(flex["modulus"], 3500.0);
    for k in [0, 2] {
        let r = flex["ratios"][k].as_f64().unwrap();
        assert!((r / 4.2 - 1.0).abs() < 0.02, "{flex}");
    }
    // 10 of the 50 fold lines in 100 mm along each axis run down a gap
    // (one every 0.5 mm: 4 of each 20 in the 2 mm gaps)
    let free = flex["free_fold"][0].as_f64().unwrap();
    assert!((free - 0.2).abs() < 0.02, "{flex}");
    // lock-up at pitch × h / g = 10 × 2 / 2
    assert_eq!(flex["lockup_radius"][0], 10.0);
    assert_eq!(flex["lockup_radius"][1], 10.0);
    // the diagonals cross gaps in series more often: softer
    assert!(flex["ratios"][1].as_f64().unwrap() < flex["ratios"][0].as_f64().unwrap());
}

#[test]
fn info_shows_the_figures_and_a_polar_plot_or_what_it_needs() {
    let d = tempfile::tempdir().unwrap();
    let p = squares(d.path(), "denim", "");
    let out = tessera()
        .args(["info", "--metrics"])
        .arg(&p)
        .assert()
        .success();
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(text.contains("stiffening       ×"), "{text}");
    assert!(
        text.contains("lock-up radius   10.0 mm along x, 10.0 mm along y"),
        "{text}"
    );
    assert!(text.contains("stiffening by direction"), "{text}");
    let plot: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("stiffening by direction"))
        .skip(1)
        .take(6)
        .collect();
    assert_eq!(plot.len(), 6, "{text}");
    assert!(plot.iter().all(|l| {
        l.trim()
            .chars()
            .all(|c| ('\u{2800}'..='\u{28ff}').contains(&c))
    }));
    // without a fabric: what to name, and no figures in the JSON
    let out = tessera()
        .args(["info", "--metrics"])
        .arg(fixture("default.toml"))
        .assert()
        .success();
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(text.contains("[print] fabric = \"denim\""), "{text}");
    let m = metrics(&fixture("default.toml"), None);
    assert!(m.get("flex").is_none(), "{m}");
}

/// The flex violations `check --json` finds in `p` with `args`.
fn flex_count(p: &Path, args: &[&str]) -> usize {
    let out = tessera()
        .args(["check", "--json"])
        .args(args)
        .arg(p)
        .assert();
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    v["violations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["kind"] == "flex")
        .count()
}

#[test]
fn the_flex_check_names_the_direction_and_the_fix_meets_it() {
    let d = tempfile::tempdir().unwrap();
    // ×4.2 against at most ×3
    let p = squares(d.path(), "denim", "max_stiffness = 3.0\n");
    let out = tessera().args(["check", "--json"]).arg(&p).assert().code(1);
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let flex: Vec<&serde_json::Value> = v["violations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["kind"] == "flex")
        .collect();
    assert_eq!(flex.len(), 1, "{v}");
    assert_eq!(flex[0]["limit"], 3.0);
    assert!(
        flex[0]["message"].as_str().unwrap().contains("bent along"),
        "{v}"
    );
    // the same from the command line, and within a looser limit none
    // (the squares' sharp corners break the radius limit, which is
    // another kind)
    let p0 = squares(d.path(), "denim", "");
    assert_eq!(flex_count(&p0, &["--max-stiffness", "3"]), 1);
    assert_eq!(flex_count(&p0, &["--max-stiffness", "5"]), 0);
    // --fix: the height does not help rigid tiles (their gaps bend), a
    // wider gap does: 4 mm, 8/12 of the strips at 12/4 = 3 … about ×2.3
    let out = tessera()
        .args(["check", "--fix", "--json"])
        .arg(&p)
        .assert();
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let changes = v["changes"].as_array().unwrap();
    assert!(
        changes
            .iter()
            .any(|c| c["key"] == "tiling.gap" && c["after"] == "4"),
        "{v}"
    );
    assert!(
        v["violations"]
            .as_array()
            .unwrap()
            .iter()
            .all(|x| x["kind"] != "flex"),
        "{v}"
    );
    // refused where it cannot be measured
    let p = squares(d.path(), "denim", "max_stiffness = 0.5\n");
    tessera().arg("check").arg(&p).assert().code(2);
    tessera()
        .args(["check", "--max-stiffness", "3"])
        .arg(fixture("default.toml"))
        .assert()
        .code(2);
}

#[test]
fn a_sweep_has_the_stiffening_columns() {
    let d = tempfile::tempdir().unwrap();
    let p = squares(d.path(), "denim", "");
    let csv = d.path().join("out.csv");
    tessera()
        .arg("sweep")
        .arg(&p)
        .args(["--set", "tiling.gap=1,4", "-o"])
        .arg(&csv)
        .assert()
        .success();
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    let col = |name: &str| lines[0].iter().position(|c| *c == name).unwrap();
    let (s0, soft, lock) = (col("stiffening_0"), col("softest_deg"), col("lockup_x_mm"));
    let r: Vec<f64> = lines[1..].iter().map(|l| l[s0].parse().unwrap()).collect();
    // a wider gap, a softer print: 1 mm gaps stiffen more than 4 mm ones
    assert!(r[0] > r[1], "{text}");
    assert!(!lines[1][soft].is_empty());
    // lock-up p h / g: 9 × 2 / 1 and 12 × 2 / 4
    let l: Vec<f64> = lines[1..]
        .iter()
        .map(|l| l[lock].parse().unwrap())
        .collect();
    assert!(
        (l[0] - 18.0).abs() < 1e-6 && (l[1] - 6.0).abs() < 1e-6,
        "{text}"
    );
}

/// The fabric profile's thickness raises the print after the pause
/// (denim's 1 mm), unless the pattern gives its own; an unknown fabric
/// is refused before any G-code is written.
#[test]
fn a_fabric_profile_s_thickness_raises_the_print_unless_the_pattern_says() {
    let d = tempfile::tempdir().unwrap();
    let header = |p: &Path| {
        let g = d.path().join("out.gcode");
        tessera()
            .arg("slice")
            .arg(p)
            .arg("-o")
            .arg(&g)
            .assert()
            .success();
        let text = std::fs::read_to_string(&g).unwrap();
        text.lines()
            .find_map(|l| l.strip_prefix("; fabric_thickness = ").map(str::to_string))
            .unwrap()
    };
    assert_eq!(header(&squares(d.path(), "denim", "")), "1.0");
    assert_eq!(
        header(&squares(d.path(), "denim", "fabric_thickness = 0.7\n")),
        "0.7"
    );
    let g = d.path().join("never.gcode");
    let out = tessera()
        .arg("slice")
        .arg(squares(d.path(), "silk", ""))
        .arg("-o")
        .arg(&g)
        .assert()
        .code(2);
    let e = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        e.contains("unknown fabric profile \"silk\"") && e.contains("denim"),
        "{e}"
    );
    assert!(!g.exists());
}
