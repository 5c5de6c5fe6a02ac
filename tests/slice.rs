//! The slicer and its G-code, read back with the gcode crate.

use glam::DVec3;

mod common;
use common::cuboid;
use tessera::mesh::Mesh;
use tessera::profile::Profiles;
use tessera::slice::{Settings, gcode, layers};

#[test]
fn a_20mm_cube_slices_into_20mm_squares_on_every_layer() {
    let m = cuboid(DVec3::ZERO, DVec3::splat(20.0));
    let s = Settings::default();
    let ls = layers(&m, &s);
    assert_eq!(ls.len(), 100);
    for l in &ls {
        let a: f64 = l.region.iter().map(|p| p.area_mm2()).sum();
        assert!((a - 400.0).abs() < 1e-6, "layer at {}: {a}", l.z);
        assert_eq!(l.region.len(), 1);
    }
    assert!((ls[99].z - 20.0).abs() < 1e-9);
}

#[test]
fn a_relief_turned_by_90_degrees_has_the_same_area_on_every_layer() {
    let l = tessera::pattern::load::load(Some(
        &std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scad-reference/swirl-2x2.toml"),
    ))
    .unwrap();
    let m = tessera::pipeline::Session::loaded(l).mesh().unwrap();
    let mut r = (*m).clone();
    for v in &mut r.vertices {
        *v = DVec3::new(-v.y, v.x, v.z);
    }
    let s = Settings::default();
    let (a, b) = (layers(&m, &s), layers(&r, &s));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        let (ax, ay): (f64, f64) = (
            x.region.iter().map(|p| p.area_mm2()).sum(),
            y.region.iter().map(|p| p.area_mm2()).sum(),
        );
        // the cut points round to micrometres differently once turned
        assert!(ax > 0.0 && ((ax - ay) / ax).abs() < 1e-5, "{ax} vs {ay}");
    }
}

/// A G-code program as moves and commands; lines the gcode crate cannot
/// read must be one of the firmware's text commands.
#[derive(Debug, Default)]
struct Machine {
    x: f64,
    y: f64,
    z: f64,
    e: f64,
    /// (line, x, y, z, e, retract?) after every G0/G1.
    moves: Vec<(usize, f64, f64, f64, f64, bool)>,
    /// The lines that set E (`G92 E…`).
    resets: Vec<usize>,
    /// E words are each move's own (after `M83`), not the total.
    relative_e: bool,
    /// Lines that extrude while moving in XY.
    extrusions: Vec<(usize, f64)>,
    /// (line, M number, S value).
    temps: Vec<(usize, u32, f64)>,
    text: Vec<(usize, String)>,
    layers: Vec<usize>,
}

fn run(src: &str) -> Machine {
    use ::gcode::{Code, Value};
    let mut m = Machine::default();
    for (i, raw) in src.lines().enumerate() {
        if raw.starts_with(";LAYER:") {
            m.layers.push(i);
        }
        let line = raw.split(';').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let prog = match ::gcode::parse(line) {
            Ok(p) => p,
            Err(_) => {
                assert!(
                    ["M117 ", "M0 ", "PAUSE", "M862.3", "G28 W"]
                        .iter()
                        .any(|p| line.starts_with(p)),
                    "line {}: {line:?} is not G-code",
                    i + 1
                );
                m.text.push((i, line.to_string()));
                continue;
            }
        };
        for block in &prog.blocks {
            for code in &block.codes {
                let arg = |args: &[::gcode::Argument], c: char| {
                    args.iter()
                        .find(|a| a.letter == c)
                        .and_then(|a| match a.value {
                            Value::Literal(v) => Some(v as f64),
                            _ => None,
                        })
                };
                match code {
                    Code::General(g) if g.number.major() <= 1 => {
                        let (x0, y0, e0) = (m.x, m.y, m.e);
                        if let Some(v) = arg(&g.args, 'X') {
                            m.x = v;
                        }
                        if let Some(v) = arg(&g.args, 'Y') {
                            m.y = v;
                        }
                        if let Some(v) = arg(&g.args, 'Z') {
                            m.z = v;
                        }
                        let retract = raw.contains("; retract");
                        // (e is the total so far either way)
                        if let Some(v) = arg(&g.args, 'E') {
                            m.e = if m.relative_e { m.e + v } else { v };
                        }
                        if m.e > e0 && (m.x, m.y) != (x0, y0) {
                            m.extrusions.push((i, m.z));
                        }
                        m.moves.push((i, m.x, m.y, m.z, m.e, retract));
                    }
                    Code::General(g) if g.number.major() == 92 => {
                        if let Some(v) = arg(&g.args, 'E') {
                            m.e = v;
                            m.resets.push(i);
                        }
                    }
                    Code::Miscellaneous(c) if [82, 83].contains(&c.number.major()) => {
                        m.relative_e = c.number.major() == 83;
                    }
                    Code::Miscellaneous(c) if [104, 109, 140, 190].contains(&c.number.major()) => {
                        if let Some(s) = arg(&c.args, 'S') {
                            m.temps.push((i, c.number.major(), s));
                        }
                    }
                    Code::Miscellaneous(c)
                        if c.number.major() == 0
                            || c.number.major() == 601
                            || c.number.major() == 226 =>
                    {
                        m.text.push((i, line.to_string()));
                    }
                    _ => {}
                }
            }
        }
    }
    m
}

fn slice_pattern(name: &str, material: &str, printer: &str, s: &Settings) -> gcode::Output {
    let l = tessera::pattern::load::load(Some(
        &std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(name),
    ))
    .unwrap();
    let m = tessera::pipeline::Session::loaded(l).mesh().unwrap();
    let p = Profiles::load(&[]).unwrap();
    gcode::slice(
        &m,
        s,
        p.material(material, "t").unwrap(),
        p.printer(printer, "t").unwrap(),
        name,
        &|_, _| {},
    )
    .unwrap()
}

#[test]
fn the_gcode_keeps_to_the_bed_rises_and_pauses_as_the_paper_does() {
    let s = Settings {
        pause_at: vec![1.6],
        ..Settings::default()
    };
    let prof = Profiles::load(&[]).unwrap();
    let mat = prof.material("pla", "t").unwrap();
    let prn = prof.printer("generic-marlin", "t").unwrap();
    let o = slice_pattern(
        "scad-reference/mirror-skew-loft.toml",
        "pla",
        "generic-marlin",
        &s,
    );
    let m = run(&o.gcode());
    // inside the bed
    for &(i, x, y, z, _, _) in &m.moves {
        assert!(
            x >= 0.0 && x <= prn.bed[0] && y >= 0.0 && y <= prn.bed[1],
            "line {i}: {x}, {y}"
        );
        assert!(z >= 0.0 && z <= prn.max_height);
    }
    // two pauses: after the adhesion layer (1.0 mm) and at 1.6 mm
    assert_eq!(o.pauses.len(), 2);
    let pauses: Vec<usize> = m
        .text
        .iter()
        .filter(|(_, t)| t.starts_with("M0"))
        .map(|t| t.0)
        .collect();
    assert_eq!(pauses.len(), 2, "{:?}", m.text);
    // the layers before each pause end at or below its height
    for (k, &(layer, h)) in o.pauses.iter().enumerate() {
        let z_top = 0.2 + 0.2 * layer as f64;
        assert!(
            z_top <= h + 1e-6 && z_top + 0.2 > h + 1e-6,
            "pause {k} after layer {layer} for {h}"
        );
    }
    for &p in &pauses {
        // before: retracted, lifted by pause_lift, parked
        let before: Vec<_> = m.moves.iter().filter(|mv| mv.0 < p).collect();
        let last = before.last().unwrap();
        assert_eq!((last.1, last.2), (prn.park[0], prn.park[1]), "parked");
        let printing_z = m.extrusions.iter().rev().find(|x| x.0 < p).unwrap().1;
        assert!(
            last.3 >= printing_z + prn.pause_lift - 1e-3,
            "lifted: {} vs {}",
            last.3,
            printing_z
        );
        // after: the first move that changes Z comes after one that changes XY
        let after: Vec<_> = m.moves.iter().filter(|mv| mv.0 > p).collect();
        let first_xy = after
            .iter()
            .position(|mv| (mv.1, mv.2) != (last.1, last.2))
            .unwrap();
        let first_down = after.iter().position(|mv| mv.3 < last.3 - 1e-6).unwrap();
        assert!(first_xy < first_down, "XY before Z after the pause");
        // standby and reheat from the profile
        assert!(m.temps.iter().any(|t| t.0 < p
            && t.0 > p - 10
            && t.1 == 104
            && t.2 == mat.standby_temperature.unwrap()));
        assert!(
            m.temps
                .iter()
                .any(|t| t.0 > p && t.1 == 109 && t.2 == mat.nozzle_temperature)
        );
    }
    // Z rises layer by layer (hops and the pause lifts come back down)
    let mut layer_z = Vec::new();
    for w in m.layers.windows(2) {
        let zs: Vec<f64> = m
            .moves
            .iter()
            .filter(|mv| mv.0 > w[0] && mv.0 < w[1] && !mv.5)
            .map(|mv| mv.3)
            .collect();
        layer_z.push(zs.iter().copied().fold(f64::INFINITY, f64::min));
    }
    assert!(layer_z.windows(2).all(|w| w[1] > w[0]), "{layer_z:?}");
    // every layer after a pause is raised by the fabric thickness
    let first_after = o.pauses[0].0 + 1;
    let nominal = 0.2 + 0.2 * first_after as f64;
    assert!(
        (layer_z[first_after] - (nominal + s.fabric_thickness)).abs() < 1e-3,
        "{} vs {}",
        layer_z[first_after],
        nominal
    );
    // temperatures from the profile
    assert!(
        m.temps
            .iter()
            .any(|t| t.1 == 190 && t.2 == mat.first_layer_bed_temperature)
    );
    assert!(
        m.temps
            .iter()
            .any(|t| t.1 == 109 && t.2 == mat.first_layer_nozzle_temperature)
    );
    // E (the total so far) falls only in retractions (and where G92 sets
    // it again, at every layer)
    let mut e = 0.0;
    let mut last = 0;
    for &(i, _, _, _, ee, retract) in &m.moves {
        if m.resets.iter().any(|&r| r > last && r < i) {
            e = 0.0;
        }
        last = i;
        if ee < e - 1e-4 {
            assert!(retract, "E fell at line {i} outside a retraction");
        }
        e = ee;
    }
    // header numbers
    assert!(
        o.gcode().contains("; estimated printing time")
            && o.gcode().contains("; filament used [g]")
    );
    assert!(o.time > 0.0 && o.filament > 0.0);
}

/// A cube `size` mm on a side in PLA on the generic printer, pausing after
/// the first layer under no fabric: the output, the PLA profile, and the
/// plastic extruded (the filament less the prime after the pause), mm³.
fn slice_cube(
    size: f64,
    density: f64,
) -> (gcode::Output, Settings, tessera::profile::Material, f64) {
    let m = cuboid(DVec3::ZERO, DVec3::splat(size));
    let s = Settings {
        density,
        adhesion_height: 0.2,
        fabric_thickness: 0.0,
        ..Settings::default()
    };
    let p = Profiles::load(&[]).unwrap();
    let (mat, prn) = (
        p.material("pla", "t").unwrap(),
        p.printer("generic-marlin", "t").unwrap(),
    );
    let o = gcode::slice(&m, &s, mat, prn, "cube", &|_, _| {}).unwrap();
    let area = std::f64::consts::PI * (prn.filament_diameter * 0.5).powi(2);
    let volume = (o.filament - 3.0) * area / mat.flow;
    (o, s, mat.clone(), volume)
}

#[test]
fn a_solid_cube_extrudes_its_volume() {
    // 50 layers of 10 × 10 × 0.2 = 20 mm³ each, the beads tiling every
    // layer; the layer on the fabric (the second: the pause is after the
    // first) is fed 1.15 times: 49 × 20 + 20 × 1.15 = 1003 mm³. Held to
    // 0.2 %: a layer lost is 2 %, the fabric's extra flow 0.3 %
    let (o, _, mat, volume) = slice_cube(10.0, 1.0);
    assert_eq!(o.layers, 50);
    let expected = 49.0 * 20.0 + 20.0 * mat.fabric_layer_flow;
    assert!((expected - 1003.0).abs() < 1e-9);
    assert!(
        (volume / expected - 1.0).abs() < 0.002,
        "{volume} mm³ for the {expected} mm³ worked out"
    );
}

#[test]
fn a_sparse_cube_extrudes_its_walls_skins_and_infill() {
    // the known answer, worked out from the settings: two wall loops, solid
    // skins on the bottom 3 and top 4 layers, 20 % lines between
    let (o, s, mat, volume) = slice_cube(20.0, Settings::default().density);
    let (h, w) = (s.layer_height, s.width);
    let sp = w - h * (1.0 - std::f64::consts::FRAC_PI_4);
    let bead = h * sp;
    let walls: f64 = (0..s.perimeters)
        .map(|k| 4.0 * (20.0 - 2.0 * (w * 0.5 + sp * k as f64)) * bead)
        .sum();
    let inset = w * 0.5 + sp * (s.perimeters - 1) as f64 + sp * 0.5 - w * s.infill_overlap;
    let core = (20.0 - 2.0 * inset).powi(2) * h;
    let n = 100;
    let solid = (s.bottom_layers + s.top_layers) as usize;
    let layer = |i: usize, skin: bool| {
        let v = walls + core * if skin { 1.0 } else { s.density };
        // the first layer on the fabric (after the pause) has more flow
        if i == 1 { v * mat.fabric_layer_flow } else { v }
    };
    let expected: f64 = (0..n)
        .map(|i| {
            layer(
                i,
                i < s.bottom_layers as usize || i >= n - s.top_layers as usize,
            )
        })
        .sum();
    assert_eq!(o.layers, n);
    assert!(solid < n);
    // well below the solid cube's 8000 mm³
    assert!(volume < 0.5 * 8000.0, "{volume}");
    // held to 1 % (it comes out 0.6 % over): a skin layer lost is
    // core / expected, about 2 %
    assert!(core / expected > 0.015);
    assert!(
        (volume / expected - 1.0).abs() < 0.01,
        "{volume:.1} mm³ extruded, {expected:.1} mm³ expected"
    );
}

/// Total length, mm, of each kind of path.
fn lengths(paths: &[tessera::slice::toolpath::Path]) -> Vec<(&'static str, f64, usize)> {
    let mut out: Vec<(&'static str, f64, usize)> = Vec::new();
    for p in paths {
        match out.iter_mut().find(|x| x.0 == p.role.tag()) {
            Some(x) => {
                x.1 += p.length();
                x.2 += 1;
            }
            None => out.push((p.role.tag(), p.length(), 1)),
        }
    }
    out.sort_by(|a, b| a.0.cmp(b.0));
    out
}

fn pattern_mesh(name: &str) -> Mesh {
    let l = tessera::pattern::load::load(Some(
        &std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(name),
    ))
    .unwrap();
    let m = tessera::pipeline::Session::loaded(l).mesh().unwrap();
    std::sync::Arc::unwrap_or_clone(m)
}

#[test]
fn layers_that_agree_share_walls_and_print_as_if_each_had_its_own() {
    for walls in [
        tessera::slice::Walls::Classic,
        tessera::slice::Walls::Variable,
    ] {
        shared_shells_print_as_their_own(walls);
    }
}

fn shared_shells_print_as_their_own(walls: tessera::slice::Walls) {
    use tessera::slice::paths::{all_paths, layer_paths, runs};
    let s = Settings {
        walls,
        ..Settings::default()
    };
    // beside the comparison of shared and own shells below, which trusts
    // the shell, the walls of a 20 mm square worked out by hand: with a
    // footprint s = w − h(1 − π/4) = 0.40708 mm, variable loops' centres
    // lie s/2 and 3s/2 inside (4(20 − s) + 4(20 − 3s) = 153.486 mm), and
    // classic ones w/2 and w/2 + s (4(20 − w) + 4(20 − w − 2s) = 153.144
    // mm), on every layer, shared or not
    let (w, h) = (s.width, s.layer_height);
    let sp = w - h * (1.0 - std::f64::consts::FRAC_PI_4);
    let want = match walls {
        tessera::slice::Walls::Classic => 4.0 * (20.0 - w) + 4.0 * (20.0 - w - 2.0 * sp),
        tessera::slice::Walls::Variable => 4.0 * (20.0 - sp) + 4.0 * (20.0 - 3.0 * sp),
    };
    let square = layers(&cuboid(DVec3::ZERO, DVec3::new(20.0, 20.0, 2.0)), &s);
    for (i, paths) in all_paths(&square, &s, &|_, _| {}).iter().enumerate() {
        let wall: f64 = paths
            .iter()
            .filter(|p| p.role.is_wall())
            .map(|p| p.length())
            .sum();
        assert!(
            (wall - want).abs() < 1e-2,
            "layer {i}: {wall} mm of walls, not {want}"
        );
    }
    // variable walls open the region by whole beads: where a part is within
    // a few µm of two beads thick, a loop grows or loses a stretch there
    let wall_tol: f64 = match walls {
        tessera::slice::Walls::Classic => 5e-3,
        tessera::slice::Walls::Variable => 2e-2,
    };
    // an extruded relief: every layer but the first (thinner or not) is one run
    let swirl = layers(&pattern_mesh("scad-reference/swirl-2x2.toml"), &s);
    let r = runs(&swirl);
    let distinct = r.iter().enumerate().filter(|(i, f)| i == *f).count();
    assert!(distinct <= 2, "{r:?}");
    let shared = all_paths(&swirl, &s, &|_, _| {});
    for (i, got) in shared.iter().enumerate() {
        let own = layer_paths(&swirl, i, &s);
        let (a, b) = (lengths(got), lengths(&own));
        assert_eq!(a.len(), b.len(), "layer {i}: {a:?} vs {b:?}");
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.0, y.0, "layer {i}");
            // the same loops to 0.5 % (an inset pinches where a part
            // narrows, so µm move it more there); a short line of fill may come or
            // go where it grazes an edge a few µm away
            let tol = if x.0.starts_with("WALL") {
                assert_eq!(x.2, y.2, "layer {i}: {x:?} vs {y:?}");
                wall_tol
            } else {
                wall_tol.max(1e-2)
            };
            assert!((x.1 / y.1 - 1.0).abs() < tol, "layer {i}: {x:?} vs {y:?}");
        }
    }
    // a tapered loft changes on every layer: no layer shares
    let loft = layers(&pattern_mesh("scad-reference/mirror-skew-loft.toml"), &s);
    let r = runs(&loft);
    assert!(loft.len() > 5);
    assert!(r.iter().enumerate().all(|(i, f)| i == *f), "{r:?}");
}

fn tessera() -> assert_cmd::Command {
    common::tessera()
}

#[test]
fn bad_slicing_input_is_exit_2_with_no_gcode() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out.gcode");
    let fixture = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scad-reference/mirror-skew-loft.toml");
    // a pause above the top
    let o = tessera()
        .arg("slice")
        .arg(&fixture)
        .args(["--pause-at", "50", "-o"])
        .arg(&out)
        .assert()
        .code(2);
    assert!(String::from_utf8_lossy(&o.get_output().stderr).contains("above the top of the model"));
    // an unknown profile
    let o = tessera()
        .arg("slice")
        .arg(&fixture)
        .args(["--material", "wood", "-o"])
        .arg(&out)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&o.get_output().stderr).to_string();
    assert!(
        err.contains("unknown material profile") && err.contains("pla, "),
        "{err}"
    );
    // a profile with a missing field, in a user folder
    let dir = tmp.path().join("profiles/materials");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("petg.toml"),
        "name = \"petg\"\nnozzle_temperature = 240\n",
    )
    .unwrap();
    let o = tessera()
        .arg("slice")
        .arg(&fixture)
        .args(["--material", "petg", "-o"])
        .arg(&out)
        .env("TESSERA_PROFILES", tmp.path().join("profiles"))
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&o.get_output().stderr).to_string();
    assert!(
        err.contains("petg.toml:") && err.contains("missing field"),
        "{err}"
    );
    // a mesh larger than the bed
    let big = tmp.path().join("big.stl");
    tessera::mesh::io::write(
        &cuboid(DVec3::ZERO, DVec3::new(300.0, 10.0, 5.0)),
        &big,
        false,
        "big",
    )
    .unwrap();
    let o = tessera()
        .arg("slice")
        .arg(&big)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(2);
    assert!(String::from_utf8_lossy(&o.get_output().stderr).contains("larger than the"));
    // an open mesh
    let mut open = cuboid(DVec3::ZERO, DVec3::splat(10.0));
    open.triangles.pop();
    let f = tmp.path().join("open.stl");
    tessera::mesh::io::write(&open, &f, false, "open").unwrap();
    let o = tessera()
        .arg("slice")
        .arg(&f)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&o.get_output().stderr);
    assert!(err.contains("cannot be sliced"), "{err}");
    // it says what is open and where
    assert!(
        err.contains("open edges") && err.contains("the first open edge is near ("),
        "{err}"
    );
    assert!(err.contains("help: the surface has holes"), "{err}");
    assert!(!out.exists(), "no partial G-code");
    // and a good run writes it, with a summary
    let o = tessera()
        .arg("slice")
        .arg(&fixture)
        .args(["--material", "tpu", "--printer", "klipper", "-o"])
        .arg(&out)
        .assert()
        .success();
    assert!(String::from_utf8_lossy(&o.get_output().stdout).contains("1 pause(s)"));
    let g = std::fs::read_to_string(&out).unwrap();
    assert!(g.lines().any(|l| l == "PAUSE"), "Klipper pauses with PAUSE");
}

#[test]
fn the_layer_view_reads_the_gcode_back() {
    let s = Settings::default();
    let o = slice_pattern(
        "scad-reference/mirror-skew-loft.toml",
        "pla",
        "prusa-mk3s",
        &s,
    );
    let t = tessera::slice::read::read(&o.gcode());
    assert_eq!(t.layers.len(), o.layers);
    assert_eq!(
        t.pauses_after,
        o.pauses.iter().map(|p| p.0).collect::<Vec<_>>()
    );
    assert!(
        t.layers
            .iter()
            .all(|l| !l.paths.is_empty() && l.extruded > 0.0)
    );
    // the prusa profile pauses with M601
    assert!(o.gcode().lines().any(|l| l.starts_with("M601")));
    // layer z: the layer after the pause is raised by the fabric
    let k = o.pauses[0].0;
    assert!((t.layers[k + 1].z - t.layers[k].z - 0.2 - s.fabric_thickness).abs() < 1e-3);
    let fixture = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scad-reference/mirror-skew-loft.toml");
    let out = tessera()
        .arg("layers")
        .arg(&fixture)
        .args(["--width", "40", "--height", "12"])
        .assert()
        .success();
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(text.contains("first layer on the fabric"), "{text}");
    tessera()
        .arg("layers")
        .arg(&fixture)
        .args(["--layer", "999"])
        .assert()
        .code(2);
}

/// Two meshes as one file.
fn joined(a: &Mesh, b: &Mesh) -> Mesh {
    let mut m = a.clone();
    let off = m.vertices.len() as u32;
    m.vertices.extend(&b.vertices);
    m.triangles.extend(
        b.triangles
            .iter()
            .map(|t| [t[0] + off, t[1] + off, t[2] + off]),
    );
    m
}

/// Closed meshes of touching bodies slice: two boxes face to face (the
/// shared face twice, opposite ways) and two sharing one edge. Each
/// layer is their union, the G-code rises layer by layer, stays on the
/// bed and never extrudes a negative amount on a move. (An open box is
/// still refused: see the bad slicing input above.)
#[test]
fn closed_meshes_of_touching_bodies_slice() {
    let tmp = tempfile::tempdir().unwrap();
    let a = cuboid(DVec3::ZERO, DVec3::splat(10.0));
    let face = joined(
        &a,
        &cuboid(DVec3::new(10.0, 0.0, 0.0), DVec3::new(20.0, 10.0, 10.0)),
    );
    let edge = joined(
        &a,
        &cuboid(DVec3::new(10.0, 10.0, 0.0), DVec3::new(20.0, 20.0, 10.0)),
    );
    for (name, m, area) in [("face", face, 200.0), ("edge", edge, 200.0)] {
        let f = tmp.path().join(format!("{name}.stl"));
        tessera::mesh::io::write(&m, &f, false, name).unwrap();
        let (read, imp) = tessera::mesh::io::import(&f).unwrap();
        assert!(
            imp.repaired.closed && !imp.repaired.watertight,
            "{name}: {}",
            imp.repaired
        );
        let s = Settings::default();
        for l in layers(&read, &s).iter().skip(1) {
            let got: f64 = l.region.iter().map(|p| p.area_mm2()).sum();
            assert!(
                (got - area).abs() < 0.5,
                "{name}: layer at {} has {got} mm²",
                l.z
            );
        }
        // info says what the slicer will do with it: closed, touching,
        // sliceable (not a bare "NOT watertight")
        let info = tessera().arg("info").arg(&f).assert().success();
        let info = String::from_utf8_lossy(&info.get_output().stdout).to_string();
        assert!(
            info.contains("closed, sliceable: bodies touching at")
                && !info.contains("NOT watertight"),
            "{name}: {info}"
        );
        let out = tmp.path().join(format!("{name}.gcode"));
        let o = tessera()
            .arg("slice")
            .arg(&f)
            .arg("-o")
            .arg(&out)
            .assert()
            .success();
        let _ = o;
        let g = std::fs::read_to_string(&out).unwrap();
        let (mut z, mut e, mut top) = (0.0f64, 0.0f64, 0.0f64);
        // E words are each move's own after M83
        let relative = g.lines().any(|l| l.starts_with("M83"));
        for line in g.lines().filter(|l| {
            // (G92 E0 sets E to 0 again at every layer)
            l.starts_with("G1") || l.starts_with("G0") || l.starts_with("G92")
        }) {
            let word = |c: char| {
                line.split_whitespace()
                    .find_map(|w| w.strip_prefix(c).and_then(|v| v.parse::<f64>().ok()))
            };
            if let Some(nz) = word('Z') {
                z = nz;
            }
            if line.starts_with("G92") {
                e = word('E').unwrap_or(e);
                continue;
            }
            if let (Some(x), Some(y)) = (word('X'), word('Y')) {
                assert!(
                    (0.0..=220.0).contains(&x) && (0.0..=220.0).contains(&y),
                    "{name}: {line}"
                );
                if let Some(ne) = word('E') {
                    let de = if relative { ne } else { ne - e };
                    assert!(de >= -1e-9, "{name}: a negative extrusion: {line}");
                    top = top.max(z);
                }
            }
            if let Some(ne) = word('E') {
                e = if relative { e + ne } else { ne };
            }
        }
        assert!(top > 9.0, "{name}: the print reached {top} mm");
    }
}

#[test]
fn the_layers_either_side_of_the_fabric_are_solid() {
    use tessera::slice::paths::layer_paths;
    use tessera::slice::toolpath::Role;
    // a 30 mm cube at 0.2 mm: 150 layers; the pause after z = 15 mm falls
    // between layers 74 (top 15.0) and 75. With 4 top and 3 bottom layers
    // (the defaults) layers 71–74 are the top under the fabric and 75–77
    // the bottom on it, solid; 70 and 78, like the middle of either half,
    // are sparse
    let m = cuboid(DVec3::ZERO, DVec3::splat(30.0));
    let s = Settings {
        adhesion_height: 15.0,
        ..Settings::default()
    };
    assert_eq!((s.top_layers, s.bottom_layers), (4, 3));
    let ls = layers(&m, &s);
    assert!((ls[74].z - 15.0).abs() < 1e-9 && ls[75].z > 15.0);
    let sparse = |i: usize| {
        layer_paths(&ls, i, &s)
            .iter()
            .any(|p| p.role == Role::Sparse)
    };
    for (i, l) in ls.iter().enumerate().take(78).skip(71) {
        assert!(!sparse(i), "layer {i} (z {}) is not solid", l.z);
    }
    for i in [30, 70, 78, 120] {
        assert!(sparse(i), "layer {i} (z {}) has no sparse infill", ls[i].z);
    }
}

/// The header as a printer host reads it (Moonraker's expressions, redone
/// here): on the klipper profile a picture at each of its thumbnail sizes,
/// each a PNG of that size showing the print, and the estimates under
/// PrusaSlicer's and Cura's names agreeing with the slice's own numbers.
#[test]
fn the_header_carries_pictures_and_estimates_a_host_can_read() {
    use base64::Engine;
    let o = slice_pattern(
        "fixtures/default.toml",
        "tpu",
        "klipper",
        &Settings::default(),
    );
    let g = o.gcode();
    let head: Vec<&str> = g.lines().take_while(|l| l.starts_with(';')).collect();
    let mut sizes = Vec::new();
    let mut i = 0;
    while i < head.len() {
        if let Some(rest) = head[i].strip_prefix("; thumbnail begin ") {
            let (wh, len) = rest.split_once(' ').unwrap();
            let (w, h) = wh.split_once('x').unwrap();
            let (w, h, len): (u32, u32, usize) =
                (w.parse().unwrap(), h.parse().unwrap(), len.parse().unwrap());
            let mut data = String::new();
            i += 1;
            while head[i] != "; thumbnail end" {
                assert!(head[i].len() <= 80, "{}", head[i]);
                data.push_str(head[i].strip_prefix("; ").unwrap());
                i += 1;
            }
            assert_eq!(data.len(), len, "the length a host checks");
            let png = base64::engine::general_purpose::STANDARD
                .decode(&data)
                .unwrap();
            assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
            let img = image::load_from_memory_with_format(&png, image::ImageFormat::Png)
                .unwrap()
                .to_rgba8();
            assert_eq!((img.width(), img.height()), (w, h));
            // the default's 3 × 3 tiles fill the picture: its middle row
            // crosses printed and empty pixels
            let row: Vec<u8> = (0..w).map(|x| img.get_pixel(x, h / 2).0[3]).collect();
            assert!(row.contains(&255) && row.contains(&0), "{row:?}");
            sizes.push((w, h));
        }
        i += 1;
    }
    assert_eq!(sizes, [(32, 32), (300, 300)]);
    let value = |key: &str| {
        head.iter()
            .find_map(|l| l.strip_prefix(key))
            .unwrap_or_else(|| panic!("no {key} in the header"))
            .trim()
            .to_string()
    };
    // "7h 2m 59s", as PrusaSlicer writes it: the seconds to the second
    let dhms = value("; estimated printing time (normal mode) = ");
    let mut secs = 0.0;
    for part in dhms.split(' ') {
        let (n, unit) = part.split_at(part.len() - 1);
        let n: f64 = n.parse().unwrap();
        secs += n * match unit {
            "d" => 86_400.0,
            "h" => 3600.0,
            "m" => 60.0,
            "s" => 1.0,
            u => panic!("unit {u} in {dhms}"),
        };
    }
    assert_eq!(secs, o.time.round(), "{dhms}");
    assert_eq!(value(";TIME:"), format!("{:.0}", o.time));
    let mm: f64 = value("; filament used [mm] = ").parse().unwrap();
    assert!((mm - o.filament).abs() <= 0.05);
    let m: f64 = value(";Filament used: ")
        .trim_end_matches('m')
        .parse()
        .unwrap();
    assert!((m * 1000.0 - o.filament).abs() <= 0.01);
    // a 1.75 mm filament: π × 0.875² mm² a millimetre
    let cm3: f64 = value("; filament used [cm3] = ").parse().unwrap();
    assert!((cm3 - o.filament * std::f64::consts::PI * 0.875 * 0.875 / 1000.0).abs() <= 0.005);
    let g: f64 = value("; filament used [g] = ").parse().unwrap();
    assert!((g - o.mass).abs() <= 0.005);
    assert_eq!(value(";LAYER_COUNT:"), o.layers.to_string());
    assert_eq!(value("; total layers count = "), o.layers.to_string());
    assert_eq!(value("; filament_type = "), "TPU");
    assert_eq!(value("; first_layer_temperature = "), "240");
    // a printer with no thumbnail sizes gets no pictures
    let plain = slice_pattern(
        "fixtures/default.toml",
        "tpu",
        "generic-marlin",
        &Settings::default(),
    );
    assert!(!plain.gcode().contains("thumbnail begin"));
}

/// Whether `q` is inside the convex polygon `poly` (either winding), or
/// within `slack` mm of it.
fn in_convex(poly: &[(f64, f64)], q: (f64, f64), slack: f64) -> bool {
    let n = poly.len();
    let area: f64 = (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            a.0 * b.1 - a.1 * b.0
        })
        .sum();
    (0..n).all(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
        let cross = ex * (q.1 - a.1) - ey * (q.0 - a.0);
        cross * area.signum() >= -slack * ex.hypot(ey)
    })
}

/// On the klipper profile every tile of the default is an object a host
/// may skip: defined once before the start G-code with a centre and an
/// outline that covers the tile, and in every layer printed within one
/// START/END pair, every extrusion inside it within the tile's outline.
/// generic-marlin labels nothing.
#[test]
fn klipper_gcode_labels_every_tile_and_the_labels_cover_the_tiles() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("k.gcode");
    tessera()
        .args([
            "slice",
            "fixtures/default.toml",
            "--printer",
            "klipper",
            "-o",
        ])
        .arg(&out)
        .assert()
        .success();
    let g = std::fs::read_to_string(&out).unwrap();
    let num = |v: &str| v.parse::<f64>().unwrap();
    let mut outlines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for l in g
        .lines()
        .filter(|l| l.starts_with("EXCLUDE_OBJECT_DEFINE "))
    {
        let name = l
            .split("NAME=")
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .to_string();
        let poly = l.split("POLYGON=").nth(1).unwrap();
        let pts: Vec<(f64, f64)> = poly
            .trim_matches(|c| c == '[' || c == ']')
            .split("],[")
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (num(x), num(y))
            })
            .collect();
        assert!(pts.len() >= 3 && pts.len() <= 16, "{l}");
        let c = l
            .split("CENTER=")
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap();
        let (cx, cy) = c.split_once(',').unwrap();
        assert!(
            in_convex(&pts, (num(cx), num(cy)), 0.0),
            "the centre is outside: {l}"
        );
        outlines.push((name, pts));
    }
    assert_eq!(outlines.len(), 9);
    // the definitions come before the start G-code's first move
    let first_define = g.find("EXCLUDE_OBJECT_DEFINE").unwrap();
    assert!(first_define < g.find("\nG28").unwrap());
    // the tiles' polygons, moved as the header says, inside their outlines
    let l =
        tessera::pattern::load::load(Some(std::path::Path::new("fixtures/default.toml"))).unwrap();
    let b = tessera::design::build(&l).unwrap();
    let offset = g
        .lines()
        .find_map(|l| l.strip_prefix("; model offset on the bed = "))
        .unwrap();
    let (ox, oy) = offset.split_once(", ").unwrap();
    let (ox, oy) = (num(ox), num(oy));
    for (t, (name, poly)) in b.layout.tiles.iter().zip(&outlines) {
        for p in &t.polygons {
            for q in &p.outer {
                let q = q.to_mm();
                // the offset is written to 1 µm
                assert!(
                    in_convex(poly, (q.x + ox, q.y + oy), 0.002),
                    "{name} leaves out {q}"
                );
            }
        }
    }
    // in every layer: each tile once, every extrusion inside a tile's pair
    // and within its outline (a bead's half-width of slack)
    let mut open: Option<usize> = None;
    let mut per_layer: Vec<Vec<usize>> = Vec::new();
    let (mut x, mut y) = (0.0, 0.0);
    let mut extrusions = 0;
    for line in g.lines() {
        if line.starts_with(";LAYER:") {
            assert!(open.is_none(), "an object open across a layer change");
            per_layer.push(Vec::new());
        } else if let Some(n) = line.strip_prefix("EXCLUDE_OBJECT_START NAME=") {
            assert!(open.is_none());
            let k = outlines.iter().position(|o| o.0 == n).unwrap();
            per_layer.last_mut().unwrap().push(k);
            open = Some(k);
        } else if let Some(n) = line.strip_prefix("EXCLUDE_OBJECT_END NAME=") {
            assert_eq!(open.map(|k| outlines[k].0.as_str()), Some(n));
            open = None;
        } else if line.starts_with("G1 ") || line.starts_with("G0 ") {
            let word = |c: char| {
                line.split(' ')
                    .find_map(|w| w.strip_prefix(c))
                    .map(|v| num(v.split(';').next().unwrap().trim()))
            };
            let (nx, ny) = (word('X').unwrap_or(x), word('Y').unwrap_or(y));
            let moves = nx != x || ny != y;
            if moves && word('E').is_some() && !per_layer.is_empty() {
                let k = open.unwrap_or_else(|| panic!("an extrusion outside every tile: {line}"));
                assert!(
                    in_convex(&outlines[k].1, (nx, ny), 0.3),
                    "{line} outside {}",
                    outlines[k].0
                );
                extrusions += 1;
            }
            (x, y) = (nx, ny);
        }
    }
    assert!(extrusions > 10_000);
    assert_eq!(per_layer.len(), 10);
    for (i, tiles) in per_layer.iter().enumerate() {
        let mut sorted = tiles.clone();
        sorted.sort();
        assert_eq!(sorted, (0..9).collect::<Vec<_>>(), "layer {i}: {tiles:?}");
    }
    let plain = d.path().join("m.gcode");
    tessera()
        .args([
            "slice",
            "fixtures/default.toml",
            "--printer",
            "generic-marlin",
            "-o",
        ])
        .arg(&plain)
        .assert()
        .success();
    assert!(
        !std::fs::read_to_string(&plain)
            .unwrap()
            .contains("EXCLUDE_OBJECT")
    );
}

/// A base plate under the whole fabric is no tile's: its layers print
/// with no object open, and each layer above it has every tile once.
#[test]
fn a_base_plate_is_no_tile_s_object() {
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("fixtures/default.toml")
        .unwrap()
        .replace(
            "height = 2.0",
            "height = 2.0\nbase = \"region\"\nbase_thickness = 0.6",
        );
    assert!(text.contains("base = \"region\""));
    let pattern = d.path().join("plate.toml");
    std::fs::write(&pattern, text).unwrap();
    let out = d.path().join("k.gcode");
    tessera()
        .args(["slice", "--printer", "klipper", "-o"])
        .arg(&out)
        .arg(&pattern)
        .assert()
        .success();
    let g = std::fs::read_to_string(&out).unwrap();
    let mut starts: Vec<usize> = Vec::new();
    for l in g.lines() {
        if l.starts_with(";LAYER:") {
            starts.push(0);
        } else if l.starts_with("EXCLUDE_OBJECT_START ") {
            *starts.last_mut().unwrap() += 1;
        }
    }
    // 0.6 mm of plate: layers 0 to 2; the 2 mm texture above: 10 more
    assert_eq!(starts, [0, 0, 0, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9]);
}

/// No move goes nowhere: every G0/G1 that names X or Y changes where the
/// head is as written (to the µm), extrudes, or moves Z.
#[test]
fn no_travel_goes_nowhere() {
    let o = slice_pattern(
        "fixtures/default.toml",
        "tpu",
        "generic-marlin",
        &Settings::default(),
    );
    let (mut x, mut y) = (f64::NAN, f64::NAN);
    let mut nowhere = Vec::new();
    for (i, line) in o.gcode().lines().enumerate() {
        let code = line.split(';').next().unwrap_or("").trim();
        if !(code.starts_with("G0 ") || code.starts_with("G1 ")) {
            continue;
        }
        let word = |c: char| {
            code.split(' ')
                .find_map(|w| w.strip_prefix(c))
                .map(|v| v.parse::<f64>().unwrap())
        };
        let (nx, ny) = (word('X'), word('Y'));
        if nx.is_none() && ny.is_none() {
            continue;
        }
        let (nx, ny) = (nx.unwrap_or(x), ny.unwrap_or(y));
        if nx == x && ny == y && word('E').is_none() && word('Z').is_none() {
            nowhere.push((i + 1, line.to_string()));
        }
        (x, y) = (nx, ny);
    }
    assert!(
        nowhere.is_empty(),
        "{} moves to where the head is, the first {:?}",
        nowhere.len(),
        nowhere.first()
    );
}

#[test]
fn e_is_relative_unless_the_printer_or_the_command_line_says_absolute() {
    let tmp = tempfile::tempdir().unwrap();
    // the default: a layer of it takes about a metre of filament
    let fixture =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/default.toml");
    let run = |args: &[&str]| {
        let out = tmp.path().join("e.gcode");
        tessera()
            .arg("slice")
            .arg(&fixture)
            .args(args)
            .arg("-o")
            .arg(&out)
            .assert()
            .success();
        std::fs::read_to_string(&out).unwrap()
    };
    // the words E of the moves that lay plastic
    let es = |g: &str| -> Vec<f64> {
        g.lines()
            .filter(|l| l.starts_with("G1 X") || l.starts_with("G2 ") || l.starts_with("G3 "))
            .filter_map(|l| {
                l.split_whitespace()
                    .find_map(|w| w.strip_prefix('E').map(|v| v.parse::<f64>().unwrap()))
            })
            .collect()
    };
    let rel = run(&[]);
    assert!(rel.contains("\nM83 ; relative E\n") && !rel.contains("\nM82"));
    let e = es(&rel);
    // each move's own filament: small, and written without the zero
    // before the point
    assert!(e.len() > 1000 && e.iter().all(|&v| v > 0.0 && v < 2.0));
    assert!(
        rel.lines()
            .any(|l| l.starts_with("G1 X") && l.contains(" E."))
    );
    assert!(!rel.lines().any(|l| l.contains(" E0.")));
    let abs = run(&["--absolute-e"]);
    assert!(abs.contains("\nM82 ; absolute E\n") && !abs.contains("\nM83"));
    // absolute: E climbs, and is set to 0 again (G92 E0) before it
    // reaches 10 mm (and a path more), many times a layer
    let e = es(&abs);
    assert!(e.windows(2).filter(|w| w[1] > w[0]).count() > e.len() / 2);
    let top = e.iter().cloned().fold(0.0, f64::max);
    assert!((9.0..40.0).contains(&top), "{top}");
    let layers = abs.lines().filter(|l| l.starts_with(";LAYER:")).count();
    assert!(abs.matches("\nG92 E0\n").count() > 10 * layers);
    // the same plastic either way
    let total = |g: &str, relative: bool| {
        let mut sum = 0.0;
        let mut last = 0.0;
        for l in g.lines() {
            if l.starts_with("G92 E0") {
                last = 0.0;
            }
            if !(l.starts_with("G1 ") || l.starts_with("G2 ") || l.starts_with("G3 ")) {
                continue;
            }
            if let Some(v) = l
                .split_whitespace()
                .find_map(|w| w.strip_prefix('E').map(|v| v.parse::<f64>().unwrap()))
            {
                let de = if relative { v } else { v - last };
                last = v;
                sum += de;
            }
        }
        sum
    };
    let (a, b) = (total(&rel, true), total(&abs, false));
    assert!((a - b).abs() < 1e-3 * a, "{a} against {b}");
}

#[test]
fn the_first_line_names_tessera_and_follows_source_date_epoch() {
    let tmp = tempfile::tempdir().unwrap();
    let fixture = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scad-reference/mirror-skew-loft.toml");
    let slice = |name: &str, epoch: &str| {
        let out = tmp.path().join(name);
        tessera()
            .env("SOURCE_DATE_EPOCH", epoch)
            .arg("slice")
            .arg(&fixture)
            .arg("-o")
            .arg(&out)
            .assert()
            .code(0);
        std::fs::read_to_string(&out).unwrap()
    };
    // the same inputs and stamp, the same bytes; the stamp in PrusaSlicer's
    // form, which printer hosts read the slicer's name and version from
    let a = slice("a.gcode", "1797550000");
    let b = slice("b.gcode", "1797550000");
    assert!(a == b, "two slices with one stamp differ");
    let mut lines = a.lines();
    assert_eq!(
        lines.next().unwrap(),
        format!(
            "; generated by tessera {} on 2026-12-17 at 23:26:40 UTC",
            env!("CARGO_PKG_VERSION")
        )
    );
    // the pattern's file name, not the folder it is in
    assert_eq!(lines.next().unwrap(), "; pattern: mirror-skew-loft.toml");
    assert!(!a.contains(&fixture.parent().unwrap().display().to_string()));
    let c = slice("c.gcode", "951782400");
    assert!(c.starts_with(&format!(
        "; generated by tessera {} on 2000-02-29 at 00:00:00 UTC\n",
        env!("CARGO_PKG_VERSION")
    )));
    // unset: the clock's time, in the same form
    let out = tmp.path().join("now.gcode");
    tessera()
        .env_remove("SOURCE_DATE_EPOCH")
        .arg("slice")
        .arg(&fixture)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(0);
    let now = std::fs::read_to_string(&out).unwrap();
    let first = now.lines().next().unwrap();
    let stamp = first
        .strip_prefix(&format!(
            "; generated by tessera {} on ",
            env!("CARGO_PKG_VERSION")
        ))
        .unwrap_or_else(|| panic!("{first}"));
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_secs();
    // (the year from the mean year's length: within one of the stamp's)
    let year = 1970 + secs / 31_556_952;
    let stamped: u64 = stamp[..4].parse().unwrap_or_else(|_| panic!("{first}"));
    assert!(
        stamped.abs_diff(year) <= 1 && stamp.ends_with(" UTC"),
        "{first}"
    );
    assert_eq!(stamp.len(), "2026-12-17 at 23:26:40 UTC".len(), "{first}");
    // a stamp that is not one: bad input, and no G-code
    let out = tmp.path().join("d.gcode");
    let o = tessera()
        .env("SOURCE_DATE_EPOCH", "yesterday")
        .arg("slice")
        .arg(&fixture)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&o.get_output().stderr).to_string();
    assert!(
        err.contains("SOURCE_DATE_EPOCH") && err.contains("help: "),
        "{err}"
    );
    assert!(!out.exists());
}
