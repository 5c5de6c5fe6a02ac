//! The slicer's G-code held to values worked out by hand: the pause
//! sequence of each flavour in order, extrusion per move, the fabric offset
//! on every layer, travel, and the time estimate.
//!
//! The G-code is read here by a reader of the test's own (words and their
//! numbers, and the comment), not by the slicer's.

use glam::{DVec2, DVec3};

mod common;
use tessera::mesh::Mesh;
use tessera::profile::{Flavour, Material, Printer, Profiles};
use tessera::slice::{Settings, gcode};

/// Boxes, outward, as one mesh.
fn boxes(parts: &[(DVec3, DVec3)]) -> Mesh {
    let mut m = Mesh {
        vertices: Vec::new(),
        triangles: Vec::new(),
    };
    for &(lo, hi) in parts {
        let base = m.vertices.len() as u32;
        m.vertices.extend((0..8).map(|i| common::corner(lo, hi, i)));
        for t in common::CUBE_FACES {
            m.triangles.push(t.map(|k| base + k));
        }
    }
    m
}

fn cube(size: f64, height: f64) -> Mesh {
    boxes(&[(DVec3::ZERO, DVec3::new(size, size, height))])
}

fn material(name: &str) -> Material {
    Profiles::load(&[])
        .unwrap()
        .material(name, "t")
        .unwrap()
        .clone()
}

fn printer(name: &str) -> Printer {
    Profiles::load(&[])
        .unwrap()
        .printer(name, "t")
        .unwrap()
        .clone()
}

/// One line of G-code: its words (letter, number), its command text for
/// lines that are not words (`PAUSE`, `M117 …`), and its comment.
#[derive(Clone, Debug)]
struct Line {
    no: usize,
    words: Vec<(char, f64)>,
    text: String,
    comment: String,
}

impl Line {
    fn get(&self, c: char) -> Option<f64> {
        self.words.iter().find(|w| w.0 == c).map(|w| w.1)
    }
    fn is(&self, c: char, n: f64) -> bool {
        self.words.first() == Some(&(c, n))
    }
    fn is_move(&self) -> bool {
        self.is('G', 0.0) || self.is('G', 1.0)
    }
}

fn parse(src: &str) -> Vec<Line> {
    src.lines()
        .enumerate()
        .map(|(no, raw)| {
            let (code, comment) = match raw.find(';') {
                Some(k) => (&raw[..k], raw[k + 1..].trim()),
                None => (raw, ""),
            };
            let code = code.trim();
            let mut words = Vec::new();
            // M117 and M0 carry a message, PAUSE is a macro: text, not words
            let is_text = code.starts_with("M117") || code.starts_with("M0 ") || code == "PAUSE";
            if !is_text {
                for w in code.split_whitespace() {
                    let mut ch = w.chars();
                    let letter = ch.next().unwrap();
                    match ch.as_str().parse::<f64>() {
                        Ok(v) => {
                            assert!(v.is_finite(), "line {}: {raw:?}", no + 1);
                            words.push((letter, v));
                        }
                        // a firmware's own word (M862.3 P "MK3S", G28 W);
                        // a move must be all numbers
                        Err(_) => {
                            assert!(
                                !(code.starts_with("G0 ") || code.starts_with("G1 ")),
                                "line {}: {raw:?}",
                                no + 1
                            );
                            words.clear();
                            break;
                        }
                    }
                }
            }
            Line {
                no,
                words,
                text: code.to_string(),
                comment: comment.to_string(),
            }
        })
        .collect()
}

fn slice(m: &Mesh, s: &Settings, mat: &Material, prn: &Printer) -> gcode::Output {
    gcode::slice(m, s, mat, prn, "test", &|_, _| {}).unwrap()
}

/// A 10 mm cube 2 mm high, pausing at 1 mm for 0.5 mm of fabric.
fn pause_settings() -> Settings {
    Settings {
        adhesion_height: 1.0,
        fabric_thickness: 0.5,
        ..Settings::default()
    }
}

/// What happens around a pause, in order, as the test names it.
#[derive(Debug, PartialEq)]
enum Step {
    Retract,
    Lift(f64),
    Park(f64, f64),
    Standby(f64),
    Message,
    Pause(String),
    ReheatWait(f64),
    /// The firmware's idle timeout set (seconds).
    IdleTimeout(f64),
    Unretract,
    Prime,
    Travel(f64, f64),
    Lower(f64),
    Extrude,
}

/// The steps from the pause comment to the first extrusion after it.
fn pause_steps(lines: &[Line], pause_cmd: &str) -> Vec<Step> {
    let start = lines
        .iter()
        .position(|l| l.comment.starts_with("PAUSE 1 of"))
        .expect("a pause");
    let mut steps = Vec::new();
    for l in &lines[start + 1..] {
        let step = if l.comment == "retract" {
            Step::Retract
        } else if l.comment == "unretract" {
            Step::Unretract
        } else if l.comment.starts_with("prime") {
            Step::Prime
        } else if l.text.starts_with("M117") {
            Step::Message
        } else if l.text == pause_cmd || (pause_cmd == "M0" && l.text.starts_with("M0 ")) {
            Step::Pause(pause_cmd.to_string())
        } else if l.is('M', 84.0) {
            Step::IdleTimeout(
                l.get('S')
                    .expect("M84 with S: never a bare M84 in the pause"),
            )
        } else if let Some(t) = l.text.strip_prefix("SET_IDLE_TIMEOUT TIMEOUT=") {
            Step::IdleTimeout(t.parse().unwrap())
        } else if l.is('M', 104.0) {
            Step::Standby(l.get('S').unwrap())
        } else if l.is('M', 109.0) {
            Step::ReheatWait(l.get('S').unwrap())
        } else if l.is_move() && l.get('Z').is_some() && l.get('X').is_none() {
            let z = l.get('Z').unwrap();
            if steps.iter().any(|s| matches!(s, Step::Travel(..))) {
                Step::Lower(z)
            } else {
                Step::Lift(z)
            }
        } else if l.is_move() && l.get('X').is_some() && l.get('E').is_none() {
            let (x, y) = (l.get('X').unwrap(), l.get('Y').unwrap());
            if steps.iter().any(|s| matches!(s, Step::Park(..))) {
                Step::Travel(x, y)
            } else {
                Step::Park(x, y)
            }
        } else if l.is_move() && l.get('X').is_some() && l.get('E').is_some() {
            steps.push(Step::Extrude);
            break;
        } else if l.text.is_empty() || l.is('M', 106.0) || l.is('G', 92.0) {
            continue; // comments, the fan, the layer's E set to 0
        } else {
            panic!("line {}: unexpected {:?} in the pause", l.no + 1, l.text);
        };
        steps.push(step);
    }
    steps
}

#[test]
fn the_pause_sequence_of_every_flavour_in_order() {
    let marlin = printer("generic-marlin");
    let rrf = Printer {
        name: "rrf".into(),
        flavour: Flavour::Rrf,
        pause_command: None,
        ..marlin.clone()
    };
    let m600 = Printer {
        name: "marlin-m600".into(),
        pause_command: Some("M600".into()),
        ..marlin.clone()
    };
    let cases = [
        (marlin.clone(), "M0"),
        (printer("prusa-mk3s"), "M601"),
        (printer("klipper"), "PAUSE"),
        (rrf, "M226"),
        (m600, "M600"),
    ];
    let mat = material("pla");
    let s = pause_settings();
    let mesh = cube(10.0, 2.0);
    for (prn, cmd) in &cases {
        let o = slice(&mesh, &s, &mat, prn);
        let lines = parse(&o.gcode());
        assert_eq!(
            lines
                .iter()
                .filter(|l| l.text == *cmd || (*cmd == "M0" && l.text.starts_with("M0 ")))
                .count(),
            1,
            "{}: exactly one pause command",
            prn.name
        );
        // the layers: 0.2 mm first, then 0.2 mm; the last at or below 1 mm
        // is the fifth (z 1.0), so the print pauses with the nozzle at 1.0
        // and lifts by pause_lift to 1.0 + lift. The next layer's nominal
        // top is 1.2, on 0.5 mm of fabric: 1.7.
        let lift = 1.0 + prn.pause_lift;
        let steps = pause_steps(&lines, cmd);
        let travel = steps
            .iter()
            .find_map(|s| match s {
                Step::Travel(x, y) => Some(Step::Travel(*x, *y)),
                _ => None,
            })
            .expect("a travel to the next layer's start");
        // the heaters and motors outlast the pause: the idle timeout is an
        // hour, put back after it (Klipper 600 s, Marlin 120 s, RRF 30 s)
        let restore = match prn.flavour {
            Flavour::Klipper => 600.0,
            Flavour::Marlin => 120.0,
            Flavour::Rrf => 30.0,
        };
        let want = vec![
            Step::Retract,
            Step::Lift(lift),
            Step::Park(prn.park[0], prn.park[1]),
            Step::IdleTimeout(3600.0),
            Step::Standby(170.0),
            Step::Message,
            Step::Pause(cmd.to_string()),
            Step::ReheatWait(215.0),
            Step::IdleTimeout(restore),
            Step::Unretract,
            Step::Prime,
            Step::Retract,
            travel,
            Step::Lower(1.7),
            Step::Unretract,
            Step::Extrude,
        ];
        assert_eq!(steps, want, "{}", prn.name);
        // the prime happens at the park position: no XY move between the
        // park and the prime
        let park_at = lines
            .iter()
            .position(|l| {
                l.is_move() && l.get('X') == Some(prn.park[0]) && l.get('Y') == Some(prn.park[1])
            })
            .unwrap();
        let prime_at = lines
            .iter()
            .position(|l| l.comment.starts_with("prime"))
            .unwrap();
        assert!(
            lines[park_at + 1..prime_at]
                .iter()
                .all(|l| l.get('X').is_none())
        );
    }

    // a material without a standby temperature keeps the nozzle hot: no
    // M104 or M109 between the pause and the next layer
    let mut hot = material("pla");
    hot.standby_temperature = None;
    let o = slice(&mesh, &s, &hot, &marlin);
    let steps = pause_steps(&parse(&o.gcode()), "M0");
    assert!(
        !steps
            .iter()
            .any(|s| matches!(s, Step::Standby(_) | Step::ReheatWait(_))),
        "{steps:?}"
    );
    assert_eq!(
        steps[..5],
        [
            Step::Retract,
            Step::Lift(31.0),
            Step::Park(0.0, 220.0),
            Step::IdleTimeout(3600.0),
            Step::Message
        ]
    );
    // the profile sets both timeouts
    let mut own = marlin.clone();
    own.pause_idle_timeout = 7200.0;
    own.idle_timeout = Some(300.0);
    let steps = pause_steps(&parse(&slice(&mesh, &s, &hot, &own).gcode()), "M0");
    let timeouts: Vec<&Step> = steps
        .iter()
        .filter(|s| matches!(s, Step::IdleTimeout(_)))
        .collect();
    assert_eq!(
        timeouts,
        [&Step::IdleTimeout(7200.0), &Step::IdleTimeout(300.0)]
    );
}

/// Every XY extrusion move: (layer, length, ΔE, feed mm/min), lengths
/// from the printed coordinates, ΔE from the printed E (absolute or
/// relative), the feed as a firmware keeps it (F is modal).
fn extrusions(src: &str) -> (Vec<(usize, f64, f64, f64)>, bool) {
    let mut out = Vec::new();
    let (mut x, mut y, mut e) = (0.0, 0.0, 0.0);
    let mut feed = f64::NAN;
    let mut relative = false;
    let mut layer = 0;
    let mut seen_m83 = false;
    for l in parse(src) {
        if let Some(n) = l.comment.strip_prefix("LAYER:") {
            layer = n.parse().unwrap();
        }
        if l.is('M', 83.0) {
            relative = true;
            seen_m83 = true;
        }
        if l.is('M', 82.0) {
            relative = false;
        }
        if l.is('G', 92.0) {
            e = l.get('E').unwrap_or(e);
        }
        if !l.is_move() {
            continue;
        }
        // F is written where it changes, not again on every move
        if let Some(f) = l.get('F') {
            assert!(
                !(l.get('E').is_some() && l.get('X').is_some() && f == feed),
                "F{f} repeated on an extrusion: {l:?}"
            );
            feed = f;
        }
        let (nx, ny) = (l.get('X').unwrap_or(x), l.get('Y').unwrap_or(y));
        if let Some(ne) = l.get('E') {
            let de = if relative { ne } else { ne - e };
            e = if relative { e + ne } else { ne };
            let d = DVec2::new(nx - x, ny - y).length();
            if d > 0.0 {
                assert!(feed.is_finite(), "an extrusion before any feed: {l:?}");
                out.push((layer, d, de, feed));
            }
        }
        x = nx;
        y = ny;
    }
    (out, seen_m83)
}

#[test]
fn every_move_extrudes_what_its_bead_needs() {
    // Bead of h = 0.2, w = 0.45 (Slic3r's rounded rectangle):
    //   A = h·(w − h·(1 − π/4)) = 0.2 · (0.45 − 0.042920) = 0.0814159 mm²
    // Filament 1.75 mm: π · 0.875² = 2.4052819 mm²
    //   E/mm = 0.0814159 / 2.4052819 = 0.0338488
    // with flow 0.95:                  0.0321564
    // the first layer on the fabric, × 1.15 more:  0.0369798
    const E_MM: f64 = 0.032_156_368;
    const E_FABRIC: f64 = 0.036_979_824;
    let mut mat = material("pla");
    mat.flow = 0.95;
    let prn = printer("generic-marlin");
    let s = Settings {
        density: 0.2,
        ..pause_settings()
    };
    let mesh = cube(20.0, 2.0);
    for relative in [false, true] {
        let s = Settings {
            relative_e: relative,
            ..s.clone()
        };
        let o = slice(&mesh, &s, &mat, &prn);
        let (moves, m83) = extrusions(&o.gcode());
        assert_eq!(m83, relative, "M83 with --relative-e only");
        let long: Vec<_> = moves.iter().filter(|m| m.1 >= 5.0).collect();
        assert!(long.len() > 50, "{} long moves", long.len());
        let fabric_layer = o.pauses[0].0 + 1;
        for &&(layer, d, de, f) in &long {
            let want = if layer == fabric_layer {
                E_FABRIC
            } else {
                E_MM
            };
            // within 0.05 % of the formula, and the last place of E
            // (0.0001 mm, each step between totals rounded to it)
            let got = de / d;
            assert!(
                (de - want * d).abs() < 5e-4 * want * d + 1e-4,
                "layer {layer}: ΔE/L = {got:.7}, want {want:.7} (relative {relative})"
            );
            // speeds: the first layer at 20 mm/s, the one on the fabric at
            // 10 mm/s, walls 45 mm/s and infill 80 mm/s elsewhere; none
            // reaches the volumetric cap of 15 mm³/s (194 mm/s here)
            let want_f = match layer {
                0 => vec![20.0 * 60.0],
                l if l == fabric_layer => vec![10.0 * 60.0],
                _ => vec![45.0 * 60.0, 80.0 * 60.0],
            };
            assert!(want_f.contains(&f), "layer {layer}: F{f}");
        }
        // the same values either way
        if relative {
            let abs = slice(
                &mesh,
                &Settings {
                    relative_e: false,
                    ..s.clone()
                },
                &mat,
                &prn,
            );
            let (a, _) = extrusions(&abs.gcode());
            assert_eq!(a.len(), moves.len());
            for (p, q) in a.iter().zip(&moves) {
                // (each a difference of two totals rounded to 0.0001 mm)
                assert!((p.2 - q.2).abs() < 1.01e-4, "{p:?} vs {q:?}");
            }
        }
    }
}

#[test]
fn every_layer_after_a_pause_is_raised_by_the_fabric() {
    // A 3 mm cube pausing at 1.0 and 2.0 mm on 0.5 mm fabric. Layer i's top
    // is 0.2 + 0.2·i, plus 0.5 for each pause before it: layers 0–4 as
    // they are, 5–9 (nominal 1.2–2.0) +0.5, 10–14 (2.2–3.0) +1.0.
    let s = Settings {
        adhesion_height: 1.0,
        pause_at: vec![2.0],
        fabric_thickness: 0.5,
        ..Settings::default()
    };
    let o = slice(
        &cube(10.0, 3.0),
        &s,
        &material("pla"),
        &printer("generic-marlin"),
    );
    assert_eq!(o.layers, 15);
    assert_eq!(o.pauses.iter().map(|p| p.0).collect::<Vec<_>>(), vec![4, 9]);
    let lines = parse(&o.gcode());
    let mut layer: Option<usize> = None;
    let mut stated = vec![f64::NAN; o.layers];
    let mut lowest = vec![f64::INFINITY; o.layers];
    let mut z = 0.0;
    let mut e = 0.0;
    for l in &lines {
        if let Some(n) = l.comment.strip_prefix("LAYER:") {
            layer = Some(n.parse().unwrap());
        }
        if let (Some(i), Some(v)) = (layer, l.comment.strip_prefix("Z:")) {
            stated[i] = v.parse().unwrap();
        }
        if l.is_move() {
            z = l.get('Z').unwrap_or(z);
            if let Some(ne) = l.get('E') {
                if ne > e && l.get('X').is_some() {
                    let i = layer.unwrap();
                    lowest[i] = lowest[i].min(z);
                }
                e = ne;
            }
        }
    }
    for i in 0..o.layers {
        let pauses_before = o.pauses.iter().filter(|p| p.0 < i).count() as f64;
        let want = 0.2 + 0.2 * i as f64 + 0.5 * pauses_before;
        assert!(
            (stated[i] - want).abs() < 1e-6,
            "layer {i}: ;Z:{} want {want}",
            stated[i]
        );
        assert!(
            (lowest[i] - want).abs() < 1e-6,
            "layer {i}: extrudes at {} want {want}",
            lowest[i]
        );
    }
}

#[test]
fn travels_retract_only_out_of_a_part_and_never_hop_over_bare_fabric() {
    // Two 5 mm cubes 6 mm apart: x 0–5 and 11–16. On the bed (220 mm, the
    // parts' box 16 × 5 centred) they sit at x 102–107 and 113–118.
    let mesh = boxes(&[
        (DVec3::ZERO, DVec3::new(5.0, 5.0, 2.0)),
        (DVec3::new(11.0, 0.0, 0.0), DVec3::new(16.0, 5.0, 2.0)),
    ]);
    let mat = material("pla");
    let prn = printer("generic-marlin");
    let s = pause_settings();
    let o = slice(&mesh, &s, &mat, &prn);
    let lines = parse(&o.gcode());
    let part = |x: f64| {
        let x = x - o.offset.x;
        if (-0.01..=5.01).contains(&x) {
            Some(0)
        } else if (10.99..=16.01).contains(&x) {
            Some(1)
        } else {
            None
        }
    };
    // from the first layer to the last extrusion (the end G-code is the
    // printer's own)
    let first = lines.iter().position(|l| l.comment == "LAYER:0").unwrap();
    let last = lines
        .iter()
        .rposition(|l| l.is_move() && l.get('E').is_some() && l.get('X').is_some())
        .unwrap();
    let (mut pos, mut z) = (DVec2::ZERO, 0.0);
    let mut layer_z = 0.0;
    let mut retracted = false;
    let mut after_resume = false;
    let (mut hops, mut short) = (0, 0);
    for (k, l) in lines.iter().enumerate() {
        if let Some(v) = l.comment.strip_prefix("Z:") {
            layer_z = v.parse().unwrap();
        }
        if l.comment == "RESUME" {
            after_resume = true;
        }
        if l.comment == "retract" {
            retracted = true;
        }
        if l.comment == "unretract" {
            retracted = false;
        }
        if !l.is_move() {
            continue;
        }
        let next = DVec2::new(l.get('X').unwrap_or(pos.x), l.get('Y').unwrap_or(pos.y));
        let travel = l.get('E').is_none() && next != pos;
        if travel && k > first && k < last {
            let d = next.distance(pos);
            let leaves = part(pos.x) != part(next.x) || part(pos.x).is_none();
            let parked = l.comment.is_empty() && (next.x, next.y) == (prn.park[0], prn.park[1]);
            if parked || after_resume {
                // the pause's own moves are held by the pause test; the
                // travel after it stays at the safe height
                assert!(retracted && z > layer_z + mat.z_hop, "line {}", l.no + 1);
                after_resume = false;
            } else if leaves {
                // from one cube to the other: over bare fabric, retracted
                // (no string on the fabric) but not hopped (no beads in
                // the way)
                hops += 1;
                assert!(
                    retracted,
                    "line {}: a travel of {d:.2} mm out of a part unretracted",
                    l.no + 1
                );
                assert!(
                    (z - layer_z).abs() < 1e-6,
                    "line {}: a travel over bare fabric hopped to z {z}",
                    l.no + 1
                );
                // then unretract, then print
                let rest = lines[k + 1..].iter().find(|l| l.is_move()).unwrap();
                assert_eq!(rest.comment, "unretract", "line {}", rest.no + 1);
            } else {
                short += 1;
                assert!(
                    !retracted,
                    "line {}: a travel of {d:.2} mm inside a part retracted",
                    l.no + 1
                );
                assert!(
                    (z - layer_z).abs() < 1e-6,
                    "line {}: a travel inside a part hopped",
                    l.no + 1
                );
            }
        }
        z = l.get('Z').unwrap_or(z);
        pos = next;
    }
    // every layer goes from one part to the other at least once, and short
    // travels between the walls happen inside each part
    assert!(
        hops >= o.layers,
        "{hops} travels between parts in {} layers",
        o.layers
    );
    assert!(short >= o.layers, "{short} short travels");
}

/// The estimate of a whole print is the firmware's plan of its moves
/// (the planner's own cases are hand-worked in `slice::estimate`): a
/// 20 mm square prism of 2 layers with one pause, against the same moves
/// read back from the G-code and timed by hand here from the bead
/// lengths, as bounds: no faster than every extrusion at its feed, no
/// slower than every move from rest to rest.
#[test]
fn the_time_estimate_lies_between_hand_worked_bounds() {
    let s = Settings {
        adhesion_height: 0.2,
        ..pause_settings()
    };
    let prn = printer("generic-marlin");
    let o = slice(&cube(20.0, 0.4), &s, &material("pla"), &prn);
    let a = prn.max_acceleration;
    let (mut lo, mut hi) = (0.0, 0.0);
    let (mut x, mut y, mut z, mut f) = (0.0f64, 0.0f64, 0.0f64, f64::NAN);
    // the moves tessera plans: from the first layer to the last
    // retraction, not the printer's start and end templates (homing, the
    // lift and the park at the end), which the estimate leaves out
    let g = o.gcode();
    let text: Vec<&str> = g.lines().collect();
    let lines = parse(&g);
    let first = lines.iter().position(|l| text[l.no] == ";LAYER:0").unwrap();
    let last = lines
        .iter()
        .rposition(|l| text[l.no].ends_with("; retract"))
        .unwrap();
    for l in &lines[..=last] {
        if !l.is_move() {
            continue;
        }
        f = l.get('F').map_or(f, |v| v / 60.0);
        if l.no < lines[first].no {
            // (where the head is, and its feed, when the print starts)
            x = l.get('X').unwrap_or(x);
            y = l.get('Y').unwrap_or(y);
            z = l.get('Z').unwrap_or(z);
            continue;
        }
        let (nx, ny, nz) = (
            l.get('X').unwrap_or(x),
            l.get('Y').unwrap_or(y),
            l.get('Z').unwrap_or(z),
        );
        let d = ((nx - x).powi(2) + (ny - y).powi(2) + (nz - z).powi(2)).sqrt();
        if d > 0.0 {
            // Z moves are held to 10 mm/s and 100 mm/s²
            let (v, acc) = if nz != z {
                (f.min(10.0), 100.0)
            } else {
                (f, a)
            };
            lo += d / v;
            // from rest to rest: d/v + v/a, or 2√(d/a) when v is not reached
            hi += if d >= v * v / acc {
                d / v + v / acc
            } else {
                2.0 * (d / acc).sqrt()
            };
        }
        (x, y, z) = (nx, ny, nz);
    }
    assert!(
        o.time > lo && o.time < hi,
        "{} s, not within {lo} to {hi} s",
        o.time
    );
}

/// Every Z the G-code moves to, and the last XY.
fn zs_and_last_xy(src: &str) -> (Vec<(usize, f64)>, DVec2) {
    let mut zs = Vec::new();
    let mut xy = DVec2::ZERO;
    for l in parse(src) {
        assert!(
            !l.is('G', 91.0),
            "line {}: relative moves cannot be kept in range",
            l.no + 1
        );
        if l.is_move() {
            if let Some(z) = l.get('Z') {
                zs.push((l.no, z));
            }
            xy = DVec2::new(l.get('X').unwrap_or(xy.x), l.get('Y').unwrap_or(xy.y));
        }
    }
    (zs, xy)
}

#[test]
fn lifts_stay_below_the_build_height_and_the_print_ends_parked() {
    // a 240 mm tower on a 250 mm printer, paused at 225 mm on 0.5 mm of
    // fabric: the pause lift (30 mm) and the end lift (10 mm) would reach
    // 255.5 and 250.5 mm; both stop at 250
    let s = Settings {
        adhesion_height: 1.0,
        pause_at: vec![225.0],
        fabric_thickness: 0.5,
        ..Settings::default()
    };
    for name in ["generic-marlin", "klipper"] {
        let prn = printer(name);
        assert_eq!(prn.max_height, 250.0);
        let o = slice(&cube(10.0, 240.0), &s, &material("pla"), &prn);
        let (zs, last) = zs_and_last_xy(&o.gcode());
        let top = zs.iter().map(|z| z.1).fold(0.0, f64::max);
        assert!(top <= prn.max_height, "{name}: Z {top}");
        // the pause at 225 mm lifts to the build height, not 255
        assert!(
            zs.iter().any(|z| z.1 == 250.0),
            "{name}: lifted to the limit"
        );
        assert_eq!(
            last,
            DVec2::new(prn.park[0], prn.park[1]),
            "{name}: parked at the end"
        );
    }
    // a 245 mm tower with two pauses of 0.5 mm fabric is 246 mm on the
    // fabric: still fits; at 249.5 mm it does not
    let tall = Settings {
        pause_at: vec![100.0],
        ..s.clone()
    };
    let prn = printer("generic-marlin");
    assert!(
        gcode::slice(
            &cube(10.0, 245.0),
            &tall,
            &material("pla"),
            &prn,
            "t",
            &|_, _| {}
        )
        .is_ok()
    );
    let e = gcode::slice(
        &cube(10.0, 249.5),
        &tall,
        &material("pla"),
        &prn,
        "t",
        &|_, _| {},
    )
    .unwrap_err();
    assert!(
        e.message.contains("250.5 mm on the fabric"),
        "{}",
        e.message
    );
}

#[test]
fn a_number_that_is_not_finite_never_reaches_the_gcode() {
    let mut m = material("pla");
    m.flow = f64::NAN;
    let e = gcode::slice(
        &cube(10.0, 2.0),
        &pause_settings(),
        &m,
        &printer("generic-marlin"),
        "t",
        &|_, _| {},
    )
    .unwrap_err();
    assert!(e.message.contains("not a finite number"), "{}", e.message);
}

#[test]
fn a_material_hotter_than_the_firmware_is_a_located_error() {
    // ABS at 255 °C on the klipper profile (max 250 °C, as Klipper's
    // bundled Ender-3 configs)
    let out = common::tessera()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("TESSERA_PROFILES", "/nonexistent")
        .args([
            "slice",
            "fixtures/rule-r1-replace.toml",
            "--material",
            "abs",
            "--printer",
            "klipper",
            "-o",
        ])
        .arg(std::env::temp_dir().join("tessera-abs-klipper.gcode"))
        .assert()
        .code(2)
        .get_output()
        .clone();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("abs.toml:4:1:"), "{err}");
    assert!(
        err.contains("nozzle_temperature = 255") && err.contains("= 250 °C"),
        "{err}"
    );
    assert!(err.contains("help: nozzle_temperature = 0 to 250"), "{err}");
    assert!(
        !std::env::temp_dir()
            .join("tessera-abs-klipper.gcode")
            .exists()
    );
}

/// A profile with an impossible number is a located error in its file
/// (line, column, field and range), exit 2, and no G-code: each row of
/// the table of values that reached the G-code before.
#[test]
fn profile_numbers_out_of_range_are_located_errors() {
    let pla = include_str!("../profiles/materials/pla.toml");
    let marlin = include_str!("../profiles/printers/generic-marlin.toml");
    let set = |text: &str, field: &str, value: &str| -> String {
        let mut found = false;
        let out: Vec<String> = text
            .lines()
            .map(|l| {
                if l.trim_start().starts_with(&format!("{field} "))
                    || l.trim_start().starts_with(&format!("{field}="))
                {
                    found = true;
                    format!("{field} = {value}")
                } else {
                    l.to_string()
                }
            })
            .collect();
        assert!(found, "no {field} in the profile");
        out.join("\n") + "\n"
    };
    let cases = [
        (
            "materials",
            "nozzle_temperature",
            set(pla, "nozzle_temperature", "-10"),
            "nozzle_temperature = -10 is out of range",
        ),
        (
            "materials",
            "flow",
            set(pla, "flow", "nan"),
            "flow = NaN is out of range",
        ),
        (
            "materials",
            "max_volumetric_speed",
            set(pla, "max_volumetric_speed", "0"),
            "max_volumetric_speed = 0 is out of range",
        ),
        (
            "printers",
            "nozzle_diameter",
            set(marlin, "nozzle_diameter", "0"),
            "nozzle_diameter = 0 is out of range",
        ),
        (
            "printers",
            "filament_diameter",
            set(marlin, "filament_diameter", "0"),
            "filament_diameter = 0 is out of range",
        ),
        (
            "printers",
            "max_acceleration",
            set(marlin, "max_acceleration", "0"),
            "max_acceleration = 0 is out of range",
        ),
        (
            "printers",
            "park",
            set(marlin, "park", "[inf, 0.0]"),
            "park = inf is out of range",
        ),
        (
            "printers",
            "bed",
            set(marlin, "bed", "[-220.0, 0.0]"),
            "bed = -220 is out of range",
        ),
        (
            "printers",
            "park",
            set(marlin, "park", "[300.0, 0.0]"),
            "is off the 220 × 220 mm bed",
        ),
        (
            "printers",
            "thumbnails",
            format!("{marlin}thumbnails = [[32, 32], [4000, 300]]\n"),
            "thumbnails = 4000 is out of range",
        ),
    ];
    for (kind, field, text, want) in cases {
        let d = tempfile::tempdir().unwrap();
        let dir = d.path().join("profiles").join(kind);
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join(if kind == "materials" {
            "pla.toml"
        } else {
            "generic-marlin.toml"
        });
        std::fs::write(&file, &text).unwrap();
        let out = d.path().join("out.gcode");
        let o = common::tessera()
            .current_dir(d.path())
            .args(["slice", "-o"])
            .arg(&out)
            .env("TESSERA_PROFILES", d.path().join("profiles"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{want}: {err}");
        assert!(err.contains(want), "expected {want:?} in:\n{err}");
        let line = text.lines().position(|l| l.starts_with(field)).unwrap() + 1;
        let name = file.file_name().unwrap().to_string_lossy();
        assert!(
            err.contains(&format!("{name}:{line}:1: ")),
            "{want}: not at line {line}:\n{err}"
        );
        assert!(err.contains("help:"), "{err}");
        assert!(!out.exists(), "{want}: G-code written");
    }
}

/// The layers of a prism share one section, but not across a step or up
/// a leaning side: the sections, worked out by hand, at every layer.
#[test]
fn a_prism_keeps_its_section_and_a_step_or_a_lean_does_not() {
    use tessera::geom::poly::polygons_bbox;
    let s = Settings::default();
    let area = |l: &tessera::slice::Layer| l.region.iter().map(|p| p.area_mm2()).sum::<f64>();
    // a 10 × 10 × 2 box: 10 layers of 100 mm²
    let layers = tessera::slice::layers(&cube(10.0, 2.0), &s);
    assert_eq!(layers.len(), 10);
    assert!(layers.iter().all(|l| (area(l) - 100.0).abs() < 1e-6));
    // a 10 × 10 × 1 box under a 5 × 5 × 1 one: the cuts at 0.1 … 0.9 mm
    // give 100 mm², those at 1.1 … 1.9 mm 25 mm² (no face spans the step)
    let step = boxes(&[
        (DVec3::ZERO, DVec3::new(10.0, 10.0, 1.0)),
        (DVec3::new(0.0, 0.0, 1.0), DVec3::new(5.0, 5.0, 2.0)),
    ]);
    let layers = tessera::slice::layers(&step, &s);
    let want: Vec<f64> = (0..10).map(|i| if i < 5 { 100.0 } else { 25.0 }).collect();
    let got: Vec<f64> = layers.iter().map(area).collect();
    assert!(
        got.iter().zip(&want).all(|(g, w)| (g - w).abs() < 1e-6),
        "{got:?}"
    );
    // a box leaning 4 mm in x over its 2 mm: every face spans every cut,
    // but two sides lean, so each section moves on: 2 mm per mm of
    // height, the bounds' centre at x = 5 + 2·z for the cut at z
    let mut lean = cube(10.0, 2.0);
    for v in &mut lean.vertices {
        v.x += 2.0 * v.z;
    }
    for (i, l) in tessera::slice::layers(&lean, &s).iter().enumerate() {
        let z = 0.1 + 0.2 * i as f64;
        let c = polygons_bbox(&l.region).center();
        assert!((c.x - (5.0 + 2.0 * z)).abs() < 2e-3, "layer {i}: {c}");
        assert!((area(l) - 100.0).abs() < 0.05, "layer {i}: {}", area(l));
    }
}

/// The plan of `m` in PLA on the generic printer.
fn pla_plan(m: &Mesh, s: &Settings) -> tessera::slice::plan::Plan {
    tessera::slice::plan::plan(
        m,
        s,
        &material("pla"),
        &printer("generic-marlin"),
        &|_, _| {},
    )
    .unwrap()
}

/// Every sparse and skin line ends inside the walls' footprint by the
/// inset worked out from the settings, for each infill pattern at 20, 30
/// and 100 %: two walls of footprint s = w − h(1 − π/4) = 0.45 − 0.2 ×
/// 0.2146 = 0.40708 mm each, so a sparse line's centre ends 2s = 0.81416
/// mm inside the outline (its round end on the inner wall's footprint),
/// and a skin's lines end π/8 of a footprint further in (where a round
/// end fills what it leaves), at (2 + π/8)s = 0.97402 mm. The nearest end
/// lies there (within the micrometre the sections round to): the lines
/// reach the walls.
#[test]
fn infill_and_skins_end_the_worked_out_inset_inside_the_walls() {
    use tessera::slice::{Infill, toolpath::Role};
    let m = cube(20.0, 4.0);
    let base = Settings::default();
    assert_eq!(
        (base.width, base.layer_height, base.perimeters),
        (0.45, 0.2, 2)
    );
    let sp = 0.45 - 0.2 * (1.0 - std::f64::consts::FRAC_PI_4);
    assert!((sp - 0.407_08).abs() < 1e-5);
    let want = [2.0 * sp, (2.0 + std::f64::consts::FRAC_PI_8) * sp];
    // every fill there is, so that a new one is held to it too
    for &infill in <Infill as clap::ValueEnum>::value_variants() {
        for density in [0.2, 0.3, 1.0] {
            let s = Settings {
                infill,
                density,
                ..base.clone()
            };
            let p = pla_plan(&m, &s);
            // the nearest end of each kind to the outline, and how many
            let mut near = [f64::MAX; 2];
            let mut count = [0usize; 2];
            for st in p.layers.iter().flat_map(|l| &l.steps) {
                let k = match st.path.role {
                    Role::Sparse => 0,
                    Role::Solid => 1,
                    _ => continue,
                };
                for q in [st.path.pts[0], st.path.pts[st.path.pts.len() - 1]] {
                    let d = q.x.min(20.0 - q.x).min(q.y).min(20.0 - q.y);
                    near[k] = near[k].min(d);
                    count[k] += 1;
                }
            }
            for k in 0..2 {
                assert!(
                    count[k] > 0,
                    "{infill:?} {density}: no {}",
                    ["sparse", "skin"][k]
                );
                assert!(
                    (near[k] - want[k]).abs() < 2e-3,
                    "{infill:?} at {density}: a {} end {:.4} mm inside, not {:.4}",
                    ["sparse", "skin"][k],
                    near[k],
                    want[k]
                );
            }
        }
    }
}

/// `rear` starts every outer loop at its highest point; `aligned` starts
/// each layer's outer loop where the layer below's started (within 0.01
/// mm), on a 24-sided prism turned 5° so that one vertex is highest.
#[test]
fn rear_and_aligned_seams_start_where_they_say() {
    use tessera::slice::{Seam, toolpath::Role};
    let ring: Vec<DVec2> = (0..24)
        .map(|k| {
            let a = (k as f64 * 15.0 + 5.0).to_radians();
            DVec2::new(10.0 + 8.0 * a.cos(), 10.0 + 8.0 * a.sin())
        })
        .collect();
    let poly = tessera::geom::Polygon {
        outer: tessera::geom::poly::ring_from_mm(&ring),
        holes: Vec::new(),
    };
    let m = tessera::mesh::prism(&[poly], 3.0);
    let starts = |seam: Seam| {
        let s = Settings {
            seam,
            ..Settings::default()
        };
        let p = pla_plan(&m, &s);
        p.layers
            .iter()
            .map(|l| {
                l.steps
                    .iter()
                    .filter(|st| st.path.role == Role::OuterWall)
                    .map(|st| st.path.pts.clone())
                    .collect::<Vec<_>>()
            })
            .collect::<Vec<_>>()
    };
    let rear = starts(Seam::Rear);
    assert_eq!(rear.len(), 15);
    for (i, loops) in rear.iter().enumerate() {
        assert!(!loops.is_empty(), "layer {i}");
        for pts in loops {
            let top = pts.iter().map(|q| q.y).fold(f64::MIN, f64::max);
            assert!(
                (pts[0].y - top).abs() < 1e-9,
                "layer {i}: {} < {top}",
                pts[0].y
            );
            // the loop closes where it starts
            assert!(pts[0].distance(pts[pts.len() - 1]) < 1e-9);
        }
    }
    let aligned = starts(Seam::Aligned);
    for w in aligned.windows(2) {
        let (a, b) = (w[0][0][0], w[1][0][0]);
        assert!(a.distance(b) <= 0.01, "{a} then {b}");
    }
}

/// A material whose first layer runs hotter than the rest (225 °C and a
/// 65 °C bed against 215 and 60): the start heats to the first layer's
/// and waits (M190 S65, M109 S225) before the first move; at layer 1 the
/// nozzle and bed go to 215 and 60 (M104, M140), once, and the first
/// layer's values are never set after layer 0 begins.
#[test]
fn the_first_layer_has_its_own_temperatures() {
    let mut mat = material("pla");
    mat.first_layer_nozzle_temperature = 225.0;
    mat.first_layer_bed_temperature = 65.0;
    let o = slice(
        &cube(10.0, 2.0),
        &Settings::default(),
        &mat,
        &printer("generic-marlin"),
    );
    let text = o.gcode();
    let lines = parse(&text);
    let sets = |m: f64, t: f64| -> Vec<usize> {
        lines
            .iter()
            .filter(|l| l.words.first() == Some(&('M', m)) && l.get('S') == Some(t))
            .map(|l| l.no)
            .collect()
    };
    let layer = |i: usize| {
        lines
            .iter()
            .find(|l| l.comment == format!("LAYER:{i}"))
            .map(|l| l.no)
            .unwrap()
    };
    let first_move = lines
        .iter()
        .find(|l| {
            l.words.first().is_some_and(|w| w.0 == 'G' && w.1 <= 1.0)
                && (l.get('X').is_some() || l.get('E').is_some())
        })
        .map(|l| l.no)
        .unwrap();
    let (l0, l1) = (layer(0), layer(1));
    // the waits for the first layer's, before anything moves or extrudes
    let (bed, nozzle) = (sets(190.0, 65.0), sets(109.0, 225.0));
    assert_eq!(bed.len(), 1, "{bed:?}");
    assert_eq!(nozzle.len(), 1, "{nozzle:?}");
    assert!(bed[0] < first_move && nozzle[0] < first_move && nozzle[0] < l0);
    // then the rest's, once, at the start of layer 1
    let (n104, b140) = (sets(104.0, 215.0), sets(140.0, 60.0));
    assert_eq!(n104.len(), 1, "{n104:?}");
    assert_eq!(b140.len(), 1, "{b140:?}");
    assert!(
        n104[0] > l1 && b140[0] > l1,
        "{n104:?} {b140:?} after layer 1 at {l1}"
    );
    assert!(n104[0] < layer(2) && b140[0] < layer(2));
    // the start's own settings of the first layer's (M140, M104 before
    // the waits) come before layer 0, and none after it
    let early = |v: Vec<usize>| !v.is_empty() && v.iter().all(|&k| k < l0);
    assert!(early(sets(104.0, 225.0)) && early(sets(140.0, 65.0)));
}

/// A leaning side made of small faces is not upright: a disc 10 mm across
/// lofted 2 mm to 0.8 of its size has side faces a few tenths of a mm
/// long, each leaning out by 1 mm over the height, and every layer is cut
/// afresh. Layer k, cut at mid-height z = 0.2k + 0.1 (the first at 0.1),
/// is the disc scaled by 1 − 0.2 × z / 2: its area falls layer by layer as
/// (1 − 0.1 z)² of the disc's (a sample of cargo-mutants found that a
/// looser upright test, one that took these faces for walls, passed the
/// prism test above).
#[test]
fn a_loft_of_small_faces_is_cut_at_every_layer() {
    let text = "[primitive]\nshape = \"circle\"\nsize = 10.0\npaint = \"fill\"\n\n[tiling]\ncount = [1, 1]\n\n[relief]\nkind = \"loft\"\nheight = 2.0\ntop_scale = 0.8\n";
    let l = tessera::pattern::load::parse("loft.toml", text).unwrap();
    let mut session = tessera::pipeline::Session::loaded(l);
    let b = session.built().unwrap();
    let m = session.mesh().unwrap();
    let s = Settings::default();
    let layers = tessera::slice::layers(&m, &s);
    assert_eq!(layers.len(), 10);
    let area = |l: &tessera::slice::Layer| l.region.iter().map(|p| p.area_mm2()).sum::<f64>();
    let a0 = b.layout.polygons().map(|p| p.area_mm2()).sum::<f64>();
    for (k, layer) in layers.iter().enumerate() {
        let z = 0.2 * k as f64 + 0.1;
        let want = a0 * (1.0 - 0.1 * z).powi(2);
        let got = area(layer);
        assert!(
            (got - want).abs() <= 0.002 * want,
            "layer {k}: {got} vs {want} mm²"
        );
    }
}

/// With arcs on, a round wall is a few arcs: a ring of 256-gon circles
/// (radii 8.5 and 11.5 mm, 2.8 mm high), each wall loop at most 4 G2/G3
/// moves, their length along the circle and their E worked out here.
#[test]
fn a_round_wall_with_arcs_on_is_a_few_arcs_of_its_length_and_e() {
    use tessera::mesh::{prism, shapes};
    let mesh = prism(&shapes::ring(10.0, 3.0), 2.8);
    let mat = material("pla");
    let prn = printer("klipper");
    // relative E: each arc's E is its own
    let s = Settings {
        arcs: true,
        relative_e: true,
        ..pause_settings()
    };
    let o = slice(&mesh, &s, &mat, &prn);
    let lines = parse(&o.gcode());
    // E per mm of a 0.45 mm bead 0.2 mm high: h·(w − h·(1 − π/4)) over
    // the filament's cross-section, at PLA's flow 1
    let (w, h) = (s.width, 0.2);
    let fil = std::f64::consts::PI * 0.875 * 0.875;
    let e_per_mm = h * (w - h * (1.0 - std::f64::consts::FRAC_PI_4)) / fil * mat.flow;
    // the loops of outer wall above the fabric's first layer: runs of
    // arcs between travels
    let first_above = lines
        .iter()
        .position(|l| l.comment == "RESUME")
        .expect("a pause");
    let mut layer_after = 0;
    let (mut pos, mut role) = (DVec2::ZERO, String::new());
    let mut loops: Vec<(usize, f64, f64, f64)> = Vec::new(); // (arcs, length, e, radius)
    let mut open = false;
    for (k, l) in lines.iter().enumerate() {
        if let Some(t) = l.comment.strip_prefix("TYPE:") {
            role = t.to_string();
            open = false;
        }
        if l.comment.starts_with("LAYER:") && k > first_above {
            layer_after += 1;
        }
        let arc = l.is('G', 2.0) || l.is('G', 3.0);
        if !l.is_move() && !arc {
            continue;
        }
        let to = DVec2::new(l.get('X').unwrap_or(pos.x), l.get('Y').unwrap_or(pos.y));
        // the layers from the second above the fabric (the first is fed
        // by the fabric flow)
        if arc && role == "WALL-OUTER" && layer_after >= 2 {
            let c = pos + DVec2::new(l.get('I').unwrap(), l.get('J').unwrap());
            let r = pos.distance(c);
            let mut turn = (pos - c).angle_to(to - c);
            if l.is('G', 3.0) && turn <= 0.0 {
                turn += std::f64::consts::TAU;
            }
            if l.is('G', 2.0) && turn >= 0.0 {
                turn -= std::f64::consts::TAU;
            }
            if !open {
                loops.push((0, 0.0, 0.0, r));
                open = true;
            }
            let lp = loops.last_mut().unwrap();
            lp.0 += 1;
            lp.1 += turn.abs() * r;
            lp.2 += l.get('E').unwrap();
        } else if l.get('E').is_none() && to != pos {
            open = false;
        }
        pos = to;
    }
    // the ring's two outlines in every layer from the second above the
    // fabric to the top (the relief's 14 layers: 5 under the fabric)
    assert!(loops.len() >= 2 * 4, "{loops:?}");
    // the wall loops' centre lines lie half a bead's spacing inside the
    // ring's outlines
    let sp = w - h * (1.0 - std::f64::consts::FRAC_PI_4);
    for &(arcs, length, e, _) in &loops {
        assert!(arcs <= 4, "{arcs} arcs in a loop of {length} mm");
        // a whole turn of one of the two circles
        let turn = |r: f64| std::f64::consts::TAU * r;
        let near = [11.5 - sp / 2.0, 8.5 + sp / 2.0]
            .map(|r| (length - turn(r)).abs() / turn(r))
            .into_iter()
            .fold(f64::MAX, f64::min);
        assert!(near < 2e-3, "a loop of {length} mm");
        // its E: its length along the circle at E per mm
        assert!(
            (e - length * e_per_mm).abs() < 1e-3 * e,
            "{e} vs {}",
            length * e_per_mm
        );
    }
}

/// A path of short moves prints no faster than the planner takes them:
/// the small ring's one bead (0.22 mm chords of a 0.5 mm circle) at most
/// `max_moves_per_second` moves a second, below the perimeter speed.
#[test]
fn a_path_of_short_moves_asks_no_more_moves_a_second_than_the_printer_takes() {
    use tessera::mesh::{prism, shapes};
    let mesh = prism(&shapes::ring(0.5, 0.6), 2.0);
    let mat = material("pla");
    let prn = printer("generic-marlin");
    let s = pause_settings();
    let p = tessera::slice::plan::plan(&mesh, &s, &mat, &prn, &|_, _| {}).unwrap();
    let mut slowed = 0;
    for (i, l) in p.layers.iter().enumerate() {
        for step in &l.steps {
            let pts = &step.path.pts;
            let moves = (pts.len() - 1) as f64;
            let length: f64 = pts.windows(2).map(|w| w[0].distance(w[1])).sum();
            let per_second = step.speed / (length / moves);
            assert!(
                per_second <= s.max_moves_per_second + 1e-9 || step.speed <= 5.0 + 1e-9,
                "{per_second} moves a second"
            );
            // (the first layer and the one on the fabric have speeds of
            // their own)
            if i > 0 && !l.on_fabric && step.speed < mat.perimeter_speed - 1e-9 {
                slowed += 1;
            }
        }
    }
    // the rule binds here: without it the ring's bead prints at 45 mm/s
    assert!(slowed > 0);
}
