//! The 3MF route: the package tessera writes holds its own mesh, and
//! PrusaSlicer, given the package alone, pauses once for the fabric, after
//! the last layer at or below the adhesion height.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::tessera;

/// The default pattern on a 50 × 50 mm fabric: one tile, 2 mm high, a
/// pause at 1 mm (the adhesion height).
fn one_tile(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/default.toml"
    ))
    .unwrap()
    .replace("size = [150.0, 150.0]", "size = [50.0, 50.0]");
    assert!(text.contains("size = [50.0, 50.0]"));
    let p = dir.join("one.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// tessera's relief mesh of a pattern file.
fn relief(pattern: &Path) -> tessera::mesh::Mesh {
    let l = tessera::pattern::load::load(Some(pattern)).unwrap();
    let m = tessera::pipeline::Session::loaded(l).mesh().unwrap();
    std::sync::Arc::unwrap_or_clone(m)
}

fn export(pattern: &Path, out: &Path) {
    tessera()
        .args(["export", "--format", "3mf", "-o"])
        .arg(out)
        .arg(pattern)
        .assert()
        .success();
}

fn entry(package: &Path, name: &str) -> String {
    let mut z = zip::ZipArchive::new(std::fs::File::open(package).unwrap()).unwrap();
    let mut s = String::new();
    z.by_name(name).unwrap().read_to_string(&mut s).unwrap();
    s
}

/// The vertices and triangles of a 3MF model part, read with an XML
/// reader of the test's own.
fn model_mesh(xml: &str) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    use quick_xml::events::Event;
    let mut r = quick_xml::Reader::from_str(xml);
    let (mut v, mut t) = (Vec::new(), Vec::new());
    loop {
        match r.read_event().unwrap() {
            Event::Empty(e) => {
                let get = |k: &str| -> String {
                    let a = e.try_get_attribute(k).unwrap().unwrap();
                    a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                        .unwrap()
                        .into_owned()
                };
                match e.name().0 {
                    "vertex" => v.push(["x", "y", "z"].map(|k| get(k).parse::<f64>().unwrap())),
                    "triangle" => {
                        t.push(["v1", "v2", "v3"].map(|k| get(k).parse::<usize>().unwrap()))
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    (v, t)
}

/// The signed volume of a triangle mesh (the divergence theorem).
fn volume(v: &[[f64; 3]], t: &[[usize; 3]]) -> f64 {
    t.iter()
        .map(|&[a, b, c]| {
            let (p, q, r) = (v[a], v[b], v[c]);
            (p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0])
                + p[2] * (q[0] * r[1] - q[1] * r[0]))
                / 6.0
        })
        .sum()
}

#[test]
fn the_package_holds_tessera_s_mesh_and_one_pause_per_height() {
    let dir = tempfile::tempdir().unwrap();
    let pattern = one_tile(dir.path());
    let out = dir.path().join("one.3mf");
    export(&pattern, &out);
    let m = relief(&pattern);
    let (v, t) = model_mesh(&entry(&out, "3D/3dmodel.model"));
    assert_eq!((v.len(), t.len()), (m.vertices.len(), m.triangles.len()));
    // coordinates kept to 0.1 µm: the volume to a millionth
    let (got, want) = (volume(&v, &t), m.volume());
    assert!(want > 100.0);
    assert!((got - want).abs() <= 1e-6 * want, "{got} vs {want} mm³");
    let p = entry(&out, tessera::export::threemf::PRUSA_PAUSES);
    assert_eq!(p.matches("<code ").count(), 1, "{p}");
    assert!(p.contains(r#"print_z="1.001" type="1""#), "{p}");
    // a second height from pause_at: two pauses, in height order
    let two = dir.path().join("two.toml");
    let text = std::fs::read_to_string(&pattern).unwrap() + "pause_at = [0.6]\n";
    std::fs::write(&two, text).unwrap();
    let out2 = dir.path().join("two.3mf");
    export(&two, &out2);
    let p = entry(&out2, tessera::export::threemf::PRUSA_PAUSES);
    let z: Vec<&str> = p
        .match_indices("print_z=\"")
        .map(|(i, _)| &p[i + 9..i + 14])
        .collect();
    assert_eq!(z, ["0.601", "1.001"], "{p}");
    assert!(p.contains("Lay fabric 1 of 2 (0.5 mm)"), "{p}");
}

#[test]
fn a_pause_above_the_model_is_a_located_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let pattern = one_tile(dir.path());
    let text = std::fs::read_to_string(&pattern)
        .unwrap()
        .replace("adhesion_height = 1.0", "adhesion_height = 2.5");
    std::fs::write(&pattern, text).unwrap();
    let out = dir.path().join("high.3mf");
    let a = tessera()
        .args(["export", "--format", "3mf", "-o"])
        .arg(&out)
        .arg(&pattern)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&a.get_output().stderr).into_owned();
    assert!(err.contains("one.toml:"), "{err}");
    assert!(err.contains("adhesion_height"), "{err}");
    assert!(
        err.contains("help: a height above 0 and below 2.00 mm"),
        "{err}"
    );
    assert!(!out.exists());
}

fn have_prusa_slicer(test: &str) -> bool {
    common::have(
        "prusa-slicer",
        "--help",
        "TESSERA_REQUIRE_PRUSASLICER",
        test,
        "prusa-slicer not found; install it to run the 3MF route's test",
    )
}

/// PrusaSlicer slices the package with its own defaults (layers of 0.2 mm
/// here) and pauses with its default pause command, M601, once: after the
/// layer at 1.0 mm, the adhesion height, before the layer at 1.2 mm. Its
/// reading of the model's volume is tessera's.
#[test]
fn prusa_slicer_pauses_once_after_the_adhesion_layer() {
    if !have_prusa_slicer("prusa_slicer_pauses_once_after_the_adhesion_layer") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let pattern = one_tile(dir.path());
    let out = dir.path().join("one.3mf");
    export(&pattern, &out);
    let want = relief(&pattern).volume();
    let info = Command::new("prusa-slicer")
        .arg("--info")
        .arg(&out)
        .output()
        .unwrap();
    let info = String::from_utf8_lossy(&info.stdout).into_owned();
    let got: f64 = info
        .lines()
        .find_map(|l| l.trim().strip_prefix("volume = "))
        .unwrap_or_else(|| panic!("no volume in\n{info}"))
        .trim()
        .parse()
        .unwrap();
    // PrusaSlicer keeps vertices as 32-bit floats
    assert!(
        (got - want).abs() <= 1e-5 * want,
        "PrusaSlicer {got} vs tessera {want} mm³"
    );
    let gcode = dir.path().join("one.gcode");
    let o = Command::new("prusa-slicer")
        .args([
            "--export-gcode",
            "--layer-height",
            "0.2",
            "--first-layer-height",
            "0.2",
            "--output",
        ])
        .arg(&gcode)
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let g = std::fs::read_to_string(&gcode).unwrap();
    let lines: Vec<&str> = g.lines().collect();
    let at: Vec<usize> = (0..lines.len())
        .filter(|&i| lines[i].trim() == "M601")
        .collect();
    assert_eq!(at.len(), 1, "M601 {} times", at.len());
    let z = |l: &&str| l.strip_prefix(";Z:").map(|v| v.parse::<f64>().unwrap());
    let before = lines[..at[0]].iter().filter_map(z).collect::<Vec<_>>();
    let after = lines[at[0]..].iter().filter_map(z).next();
    // the pause follows the layer change to 1.2: the layer at 1.0 is done,
    // the layer at 1.2 not begun (no extrusion between)
    let last = *before.last().unwrap();
    assert!(
        (last - 1.2).abs() < 1e-9,
        "the pause comes at the layer at {last}"
    );
    assert_eq!(
        before.iter().filter(|&&z| z <= 1.0 + 1e-9).count(),
        5,
        "{before:?}"
    );
    assert!(after.is_none_or(|z| z > 1.2));
    let start = lines[..at[0]]
        .iter()
        .rposition(|l| l.starts_with(";Z:"))
        .unwrap();
    let extruding = lines[start..at[0]]
        .iter()
        .any(|l| l.starts_with("G1 ") && l.contains(" X") && l.contains(" E"));
    assert!(!extruding, "{:?}", &lines[start..at[0]]);
    assert!(
        lines[at[0] - 1].contains("Lay the fabric (0.5 mm), then resume"),
        "{}",
        lines[at[0] - 1]
    );
}
