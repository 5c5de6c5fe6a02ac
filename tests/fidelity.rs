//! How well the slicer's beads fill the part, held on fixtures whose
//! strokes are a few beads wide: rings of 0.5–3 mm walls, a tapering
//! wedge, a zigzag band, the swirl and the default pattern. Measured on
//! the plan (`slice::report`), as `tessera slice --report` prints it.
//!
//! Above the fabric: over-fill ≤ 2 %, voids ≤ 3.5 % (round bead ends
//! leave some, and so does the G-code's resolution: each move a chord
//! within 0.0125 mm of the beads' path, at one width within 0.03 mm of
//! theirs or a footprint within 0.03 mm² of theirs; the swirl's voids
//! were 2.6 % before the paths were simplified to a third of the moves),
//! volume within 3 %. The first layer on the fabric is fed more on
//! purpose (the material's fabric flow): its volume is held to that flow.

mod common;

use tessera::mesh::{Mesh, prism, shapes};
use tessera::profile::Profiles;
use tessera::slice::report::{Fit, plan_fits};
use tessera::slice::{Settings, Walls, plan};

fn pattern_mesh(name: &str) -> (Mesh, tessera::pattern::Print) {
    let l = tessera::pattern::load::load(Some(
        &std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(name),
    ))
    .unwrap();
    let print = l.pattern.print.clone();
    let mut s = tessera::pipeline::Session::loaded(l);
    (std::sync::Arc::unwrap_or_clone(s.mesh().unwrap()), print)
}

/// (over-fill, voids, volume) above the fabric, and the fabric layer's fit.
fn measure(m: &Mesh, s: &Settings) -> (Fit, Fit) {
    let prof = Profiles::load(&[]).unwrap();
    let (mat, prn) = (
        prof.material("pla", "t").unwrap(),
        prof.printer("generic-marlin", "t").unwrap(),
    );
    let p = plan::plan(m, s, mat, prn, &|_, _| {}).unwrap();
    let fits = plan_fits(&p);
    let first = p.pauses[0].after_layer + 1;
    assert!(p.layers[first].on_fabric);
    let mut above = Fit::default();
    for f in &fits[first + 1..] {
        above.add(f);
    }
    (above, fits[first])
}

fn check(name: &str, m: &Mesh, s: &Settings) {
    let (above, fabric) = measure(m, s);
    let (o, v, vol) = (
        above.overfill_ratio(),
        above.void_ratio(),
        above.volume_ratio(),
    );
    eprintln!(
        "{name}: over-fill {:.2} %, voids {:.2} %, volume × {vol:.3}",
        o * 100.0,
        v * 100.0
    );
    assert!(o <= 0.02, "{name}: over-fill {:.2} %", o * 100.0);
    assert!(v <= 0.035, "{name}: voids {:.2} %", v * 100.0);
    assert!((vol - 1.0).abs() <= 0.03, "{name}: volume × {vol:.3}");
    // PLA's fabric flow is 1.15: the layer on the fabric gets 15 % more,
    // on the same beads
    let want = 1.15;
    assert!(
        (fabric.volume_ratio() / want - 1.0).abs() <= 0.03,
        "{name}: the fabric layer's volume × {:.3}, want × {want}",
        fabric.volume_ratio()
    );
    assert!(
        fabric.overfill_ratio() <= 0.02 && fabric.void_ratio() <= 0.035,
        "{name}: {fabric:?}"
    );
}

/// Prisms 1.4 mm high, pausing at 0.4 mm: layers 3–6 are above the fabric,
/// and every layer is a top or bottom layer (a thin relief texture), so
/// there is no sparse infill, which leaves voids on purpose.
fn prism_settings() -> Settings {
    Settings {
        adhesion_height: 0.4,
        fabric_thickness: 0.5,
        ..Settings::default()
    }
}

#[test]
fn rings_of_half_a_millimetre_to_three_are_filled() {
    for wall in [0.5, 0.6, 1.0, 2.0, 3.0] {
        check(
            &format!("ring {wall} mm"),
            &prism(&shapes::ring(10.0, wall), 1.4),
            &prism_settings(),
        );
    }
}

#[test]
fn a_wedge_and_a_zigzag_band_are_filled() {
    check(
        "wedge 0.3–3 mm",
        &prism(&shapes::wedge(30.0, 0.3, 3.0), 1.4),
        &prism_settings(),
    );
    check(
        "zigzag 1.6 mm",
        &prism(&shapes::zigzag(1.6, 8.0, 4.0, 4), 1.4),
        &prism_settings(),
    );
}

#[test]
fn the_swirl_and_the_default_pattern_are_filled() {
    for name in ["fixtures/swirl-4x4.toml", "fixtures/default.toml"] {
        let (m, print) = pattern_mesh(name);
        let prn = Profiles::load(&[])
            .unwrap()
            .printer("generic-marlin", "t")
            .unwrap()
            .clone();
        check(name, &m, &Settings::for_print(Some(&print), &prn));
    }
}

#[test]
fn classic_walls_overfill_thin_rings_as_measured_before() {
    // the measure can fail: fixed-width walls put two overlapping loops in
    // a 0.6 mm ring (the 43 % the issue measured)
    let s = Settings {
        walls: Walls::Classic,
        ..prism_settings()
    };
    let (above, _) = measure(&prism(&shapes::ring(10.0, 0.6), 1.4), &s);
    assert!(above.overfill_ratio() > 0.3, "{above:?}");
}

#[test]
fn no_bead_is_wider_or_narrower_than_its_bounds() {
    let s = prism_settings();
    let prof = Profiles::load(&[]).unwrap();
    let (mat, prn) = (
        prof.material("pla", "t").unwrap(),
        prof.printer("generic-marlin", "t").unwrap(),
    );
    for m in [
        prism(&shapes::wedge(30.0, 0.05, 3.0), 2.0),
        prism(&shapes::ring(10.0, 0.8), 2.0),
    ] {
        let p = plan::plan(&m, &s, mat, prn, &|_, _| {}).unwrap();
        for l in &p.layers {
            for st in &l.steps {
                for w in &st.path.widths {
                    let foot = w - (l.height * (1.0 - std::f64::consts::FRAC_PI_4));
                    assert!(foot >= s.min_width - 1e-9, "{foot} < {}", s.min_width);
                    // up to 4 % over, where a count of beads would
                    // otherwise flicker (walls::SPLIT_SLACK)
                    assert!(
                        foot <= s.max_width * 1.04 + 1e-9,
                        "{foot} > {}",
                        s.max_width
                    );
                }
            }
        }
    }
    let wedge = plan::plan(
        &prism(&shapes::wedge(30.0, 0.05, 3.0), 2.0),
        &s,
        mat,
        prn,
        &|_, _| {},
    )
    .unwrap();
    assert!(
        wedge.left_out() > 0.0,
        "the tip thinner than 0.1 mm is counted"
    );
}

#[test]
fn slice_report_prints_the_fit_per_layer_and_in_total() {
    let d = tempfile::tempdir().unwrap();
    let fixture =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/rule-r1-replace.toml");
    let out = d.path().join("o.gcode");
    let run = |walls: &str| {
        let o = common::tessera()
            .arg("slice")
            .arg(&fixture)
            .args(["--walls", walls, "--report", "-o"])
            .arg(&out)
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        (
            String::from_utf8(o).unwrap(),
            std::fs::read_to_string(&out).unwrap(),
        )
    };
    let (report, variable) = run("variable");
    assert!(report.contains("over-fill"), "{report}");
    let total = report
        .lines()
        .skip_while(|l| !l.starts_with("above the fabric"))
        .nth(1)
        .unwrap_or_else(|| panic!("{report}"));
    // region, beads, over-fill %, voids %, volume, left out
    let nums: Vec<f64> = total
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    assert_eq!(nums.len(), 6, "{total}");
    assert!(nums[0] > 0.0 && nums[1] > 0.0);
    assert!(nums[2] <= 2.0 && nums[3] <= 3.0, "{total}");
    assert!((nums[4] - 1.0).abs() <= 0.03, "{total}");
    // one row per layer, numbered from 1 as every screen numbers them
    let layers = variable.matches(";LAYER:").count();
    for i in 1..=layers {
        assert!(
            report
                .lines()
                .any(|l| l.trim_start().starts_with(&format!("{i} "))),
            "layer {i}"
        );
    }
    let (_, classic) = run("classic");
    assert_ne!(variable, classic, "--walls changes the walls");
    assert!(variable.contains("walls = \"variable\"") && classic.contains("walls = \"classic\""));
}

#[test]
fn the_same_mesh_slices_to_the_same_gcode_every_time() {
    // a segment Voronoi whose beach line had random levels gave different
    // axes (and G-code) on near-degenerate parts from call to call
    // (the 4 × 4 swirl had a few such parts in every layer)
    let (m, print) = pattern_mesh("fixtures/swirl-4x4.toml");
    let prof = Profiles::load(&[]).unwrap();
    let (mat, prn) = (
        prof.material("pla", "t").unwrap(),
        prof.printer("generic-marlin", "t").unwrap(),
    );
    let s = Settings::for_print(Some(&print), prn);
    // (all but the first line, which holds the clock's time unless
    // SOURCE_DATE_EPOCH is set: tests/slice.rs holds that one)
    let body = |g: String| g.split_once('\n').map(|x| x.1.to_string()).unwrap();
    let first = body(
        tessera::slice::gcode::slice(&m, &s, mat, prn, "t", &|_, _| {})
            .unwrap()
            .gcode(),
    );
    for _ in 0..2 {
        let again = body(
            tessera::slice::gcode::slice(&m, &s, mat, prn, "t", &|_, _| {})
                .unwrap()
                .gcode(),
        );
        assert!(
            again == first,
            "the G-code changed between two slices of one mesh"
        );
    }
}
