//! tessera's G-code through Klipper's own host software in batch mode
//! (`../shared/klipper/check`: Klipper's parser, kinematics and move
//! checks, with `[gcode_arcs]` and `[exclude_object]` in its printer
//! config): the swirl, a garment piece and two pieces in one print (their
//! objects named after them), the wallpaper group p4g and a hat tiling
//! (its tiles turned six ways and mirrored) for the `klipper` profile, arcs off and on. The kit needs gcc, and a Python venv from PyPI on first
//! use. Where it is not beside the project the test says that it skipped,
//! unless `TESSERA_REQUIRE_KLIPPER=1` (`.ci/run` sets it when the kit is
//! there).

mod common;

use std::path::PathBuf;

fn kit() -> Option<PathBuf> {
    let check = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/klipper/check");
    if check.is_file() {
        return Some(check);
    }
    assert!(
        !common::required("TESSERA_REQUIRE_KLIPPER"),
        "TESSERA_REQUIRE_KLIPPER=1 but {} is not there",
        check.display()
    );
    common::skipped(
        "klipper",
        "../shared/klipper/check is not beside the project",
    );
    None
}

#[test]
fn klipper_takes_the_swirl_and_a_garment_piece_with_arcs_off_and_on() {
    let Some(check) = kit() else { return };
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    // and a wallpaper group's copies, turned and mirrored, each an object
    for fixture in [
        "swirl-4x4",
        "piece-pocket",
        "piece-skirt-pair",
        "wallpaper-p4g",
        "hat",
    ] {
        for arcs in ["--no-arcs", "--arcs"] {
            let out = dir.path().join(format!("{fixture}{arcs}.gcode"));
            common::tessera()
                .arg("slice")
                .arg(
                    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                        .join("fixtures")
                        .join(format!("{fixture}.toml")),
                )
                .args(["--printer", "klipper", arcs, "-o"])
                .arg(&out)
                .assert()
                .success();
            files.push(out);
        }
    }
    // the arcs are there to be checked
    let with_arcs = std::fs::read_to_string(&files[1]).unwrap();
    assert!(
        with_arcs
            .lines()
            .any(|l| l.starts_with("G2 ") || l.starts_with("G3 "))
    );
    let o = std::process::Command::new("bash")
        .arg(&check)
        .args(&files)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.status.success(), "klipper check failed:\n{text}");
    let all = format!("klipper-check: OK {0}/{0}", files.len());
    assert!(text.contains(&all), "{text}");
}
