//! The OpenSCAD/CGAL reference regression (scad-reference/).
//!
//! For every fixture in `scad-reference/manifest.toml`:
//! - the committed `.scad` is what tessera exports from the pattern now;
//! - tessera's mesh agrees with the committed reference STL on volume,
//!   area, bounding box, cross-sections and surface distance, within
//!   [`tessera::measure::compare::TOLERANCES`] (each tolerance is justified there);
//! - with openscad installed, the committed `.scad` re-renders to a mesh
//!   that agrees with the committed STL, so the references cannot go stale.
//!
//! A new fixture is a pattern `NAME.toml` in scad-reference/ and a run of
//! `scad-reference/regenerate`; this harness picks it up from the manifest.

mod common;

use std::path::PathBuf;

use tessera::measure::compare::{Comparison, TOLERANCES, compare};
use tessera::mesh::{Mesh, io};
use tessera::pattern::load;
use tessera::pipeline::Session;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scad-reference")
}

#[derive(serde::Deserialize)]
struct Manifest {
    openscad: String,
    date: String,
    fixture: Vec<Fixture>,
}

#[derive(serde::Deserialize)]
struct Fixture {
    name: String,
    pattern: String,
    scad: String,
    stl: String,
    command: String,
}

fn manifest() -> Manifest {
    let text = std::fs::read_to_string(dir().join("manifest.toml")).unwrap();
    toml::from_str(&text).unwrap_or_else(|e| panic!("scad-reference/manifest.toml: {e}"))
}

/// Compare two meshes of one fixture; the error names the fixture, each
/// failing metric and both values.
fn agree(
    fixture: &str,
    what: &str,
    ours: &Mesh,
    reference: &Mesh,
    chord: f64,
) -> Result<(), String> {
    let c: Comparison = compare(ours, reference, chord, &TOLERANCES);
    if c.ok() {
        return Ok(());
    }
    let lines: Vec<String> = c
        .failures()
        .map(|r| {
            format!(
                "{fixture}: {what}: {} is {} against the reference's {} (difference {}, limit {})",
                r.metric, r.tessera, r.reference, r.difference, r.limit
            )
        })
        .collect();
    Err(format!("{}\n{c}", lines.join("\n")))
}

/// Run `f` on every fixture and report all failures together.
fn each(f: impl Fn(&Fixture) -> Result<(), String>) {
    let m = manifest();
    assert!(!m.fixture.is_empty(), "the manifest lists no fixtures");
    let errors: Vec<String> = m.fixture.iter().filter_map(|x| f(x).err()).collect();
    assert!(errors.is_empty(), "{}", errors.join("\n\n"));
}

#[test]
fn the_manifest_covers_every_pattern_and_file() {
    let m = manifest();
    assert!(m.openscad.starts_with("OpenSCAD version"), "{}", m.openscad);
    assert!(m.date.len() >= 10);
    let mut patterns: Vec<String> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".toml") && n != "manifest.toml")
        .collect();
    patterns.sort();
    let listed: Vec<String> = m.fixture.iter().map(|f| f.pattern.clone()).collect();
    assert_eq!(patterns, listed, "run scad-reference/regenerate");
    for f in &m.fixture {
        for file in [&f.scad, &f.stl] {
            assert!(dir().join(file).is_file(), "{}: {file} is missing", f.name);
        }
        assert!(f.command.contains(&f.scad) && f.command.contains(&f.stl));
    }
}

#[test]
fn the_committed_scad_is_what_tessera_exports() {
    each(|f| {
        let l = load::load(Some(&dir().join(&f.pattern))).map_err(|e| e.to_string())?;
        let now = Session::loaded(l).scad().map_err(|e| e.to_string())?;
        let committed = std::fs::read_to_string(dir().join(&f.scad)).unwrap();
        if now == committed {
            Ok(())
        } else {
            let line = now
                .lines()
                .zip(committed.lines())
                .position(|(a, b)| a != b)
                .map_or(
                    now.lines().count().min(committed.lines().count()) + 1,
                    |i| i + 1,
                );
            Err(format!(
                "{}: the export differs from {} from line {line}; run scad-reference/regenerate",
                f.name, f.scad
            ))
        }
    });
}

#[test]
fn tessera_meshes_agree_with_the_openscad_references() {
    each(|f| {
        let l = load::load(Some(&dir().join(&f.pattern))).map_err(|e| e.to_string())?;
        let pattern = l.pattern.clone();
        let mut s = Session::loaded(l);
        let b = s.located(Session::built).map_err(|e| e.to_string())?;
        let ours = s.located(Session::mesh).map_err(|e| e.to_string())?;
        let reference = io::read(&dir().join(&f.stl)).map_err(|e| e.to_string())?;
        let chord = tessera::export::scad::chord_tolerance(&pattern, &b);
        agree(
            &f.name,
            "tessera against OpenSCAD",
            &ours,
            &reference,
            chord,
        )
    });
}

#[test]
fn the_references_re_render_from_their_scad() {
    let Some(exe) = common::openscad("the_references_re_render_from_their_scad") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    each(|f| {
        let out = tmp.path().join(&f.stl);
        tessera::export::openscad::render(&exe, &dir().join(&f.scad), &out, |_| true)
            .map_err(|e| format!("{}: {e}", f.name))?;
        let fresh = io::read(&out).map_err(|e| e.to_string())?;
        let committed = io::read(&dir().join(&f.stl)).map_err(|e| e.to_string())?;
        // the same program both times: no chord allowance
        agree(
            &f.name,
            "re-rendered against committed",
            &fresh,
            &committed,
            0.0,
        )
    });
}

fn tessera() -> assert_cmd::Command {
    common::tessera()
}

fn fixture(name: &str) -> PathBuf {
    dir().join(name)
}

#[test]
fn crosscheck_agrees_on_a_fixture() {
    if common::openscad("crosscheck_agrees_on_a_fixture").is_none() {
        return;
    }
    let (text, err) = common::crosscheck_agrees(&fixture("mirror-skew-loft.toml"));
    for metric in ["volume", "surface area", "bbox", "section z=", "distance"] {
        assert!(text.contains(metric), "{metric} missing:\n{text}");
    }
    assert!(err.contains("rendering with OpenSCAD"), "{err}");
}

#[test]
fn crosscheck_against_another_mesh_disagrees_with_exit_1() {
    // the swirl's reference is not the loft's mesh: every metric fails
    let out = tessera()
        .args(["crosscheck", "--json", "--reference"])
        .arg(fixture("swirl-2x2.stl"))
        .arg(fixture("mirror-skew-loft.toml"))
        .assert()
        .code(1);
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(v["agree"], false);
    let rows = v["comparison"]["rows"].as_array().unwrap();
    assert!(rows.len() >= 9);
    assert!(
        rows.iter()
            .any(|r| r["metric"] == "volume (mm³)" && r["ok"] == false)
    );
    // and against its own reference it agrees, without running openscad
    tessera()
        .args(["crosscheck", "--reference"])
        .arg(fixture("mirror-skew-loft.stl"))
        .arg(fixture("mirror-skew-loft.toml"))
        .env(tessera::export::openscad::ENV, "/nonexistent/openscad")
        .assert()
        .code(0);
}

#[test]
fn crosscheck_without_openscad_says_how_to_install_it() {
    let out = tessera()
        .arg("crosscheck")
        .arg(fixture("swirl-2x2.toml"))
        .env(tessera::export::openscad::ENV, "/nonexistent/openscad")
        .assert()
        .code(3);
    let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        err.contains("OpenSCAD is not installed") && err.contains("apt-get install openscad"),
        "{err}"
    );
}

#[test]
fn scad_export_refuses_what_openscad_cannot_build() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("chamfer.toml");
    std::fs::write(
        &p,
        "[primitive]\nshape = \"square\"\nsize = 10.0\npaint = \"fill\"\n\n[tiling]\ncount = [2, 1]\n\n[relief]\nkind = \"loft\"\nchamfer = 0.5\n",
    )
    .unwrap();
    let out_file = tmp.path().join("out.scad");
    let out = tessera()
        .args(["export", "--format", "scad", "-o"])
        .arg(&out_file)
        .arg(&p)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        err.contains("chamfer.toml:")
            && err.contains("SCAD export cannot build a loft with `chamfer`")
            && err.contains("relief.chamfer")
            && err.contains("help:"),
        "{err}"
    );
    assert!(!out_file.exists(), "no partial output");
}

/// `crosscheck` says before it starts how long OpenSCAD will take, and
/// Ctrl-C ends it cleanly: OpenSCAD stopped, the scratch folder gone,
/// exit 130 with a line saying what was stopped. The default takes
/// OpenSCAD many minutes, so it is stopped long before it ends.
#[test]
fn crosscheck_estimates_its_time_and_stops_on_ctrl_c() {
    use std::io::{BufRead, BufReader};
    use std::process::{Command, Stdio};
    if common::openscad("crosscheck_estimates_its_time_and_stops_on_ctrl_c").is_none() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_tessera"))
        .arg("crosscheck")
        .arg(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/default.toml"))
        .env("TMPDIR", tmp.path())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut first = String::new();
    err.read_line(&mut first).unwrap();
    // 11,551 vertices: about 12 minutes by the fit (737 s measured)
    assert!(
        first.starts_with("rendering with OpenSCAD/CGAL: ") && first.contains(" min expected"),
        "{first}"
    );
    // OpenSCAD is running in the scratch folder
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let scratch: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
    assert_eq!(scratch.len(), 1, "one scratch folder while it runs");
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGINT);
    }
    let status = child.wait().unwrap();
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut err, &mut rest).unwrap();
    assert_eq!(status.code(), Some(130), "{rest}");
    assert!(
        rest.contains("interrupted: OpenSCAD was stopped after"),
        "{rest}"
    );
    assert_eq!(
        std::fs::read_dir(tmp.path()).unwrap().count(),
        0,
        "the scratch folder is removed"
    );
}
