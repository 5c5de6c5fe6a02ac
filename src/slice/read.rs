//! Reading G-code back: [`follow`] reads any slicer's program move by
//! move, arcs as chords; [`read`] keeps the extrusion paths of each
//! `;LAYER:` and where the print pauses (for the `layers` view and
//! tests), and the fill measure ([`super::report::read_gcode_beads`])
//! each move's bead.
//!
//! Each line is read on its own, as letter-and-number words with f64
//! values (an absolute E of metres of filament keeps its last digit);
//! firmware text commands (`M117 message`, Klipper's `PAUSE` and
//! `EXCLUDE_OBJECT_START NAME=…`) are kept as text.

use glam::{DVec2, DVec3};

/// One layer's toolpaths.
#[derive(Clone, Debug, Default)]
pub struct LayerPaths {
    /// From the `;LAYER:n` comment.
    pub index: usize,
    /// Height of the layer's extrusions, mm.
    pub z: f64,
    /// Extruding polylines, mm.
    pub paths: Vec<Vec<DVec2>>,
    /// The extrusion width at each point of each path, mm, where known
    /// (from a plan; G-code read back leaves it empty).
    pub widths: Vec<Vec<f64>>,
    /// Length extruded, mm of path.
    pub extruded: f64,
}

/// A whole program's toolpaths.
#[derive(Clone, Debug, Default)]
pub struct Toolpaths {
    pub layers: Vec<LayerPaths>,
    /// Indices (into `layers`) of the layers after which the print pauses.
    pub pauses_after: Vec<usize>,
    /// Lines that are not G-code words (firmware text commands).
    pub text_lines: Vec<String>,
}

impl Toolpaths {
    /// The frame a layer is drawn in: the bounds of every layer's paths
    /// (so the view holds still from layer to layer), padded by 3 % of
    /// the larger side.
    pub fn frame(&self) -> crate::geom::poly::BBox {
        let mut view = crate::geom::poly::BBox::from_points(
            self.layers.iter().flat_map(|l| l.paths.iter().flatten()),
        );
        let pad = view.size().max_element().max(1.0) * 0.03;
        view.min -= DVec2::splat(pad);
        view.max += DVec2::splat(pad);
        view
    }
}

fn is_pause(line: &str) -> bool {
    let w = line.split_whitespace().next().unwrap_or("");
    matches!(w, "M0" | "M1" | "M601" | "M600" | "M226" | "PAUSE")
}

/// What a line of G-code does, as [`follow`] reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Event<'a> {
    /// The line's comment (after `;`), trimmed; given before its code.
    Comment(&'a str),
    /// A pause for the user (`M0`, `M1`, `M226`, `M600`, `M601`, `PAUSE`).
    Pause,
    /// A move of the nozzle, `G0`/`G1`, or one chord of a `G2`/`G3` arc:
    /// from, to, and the filament pushed on the way, mm (below 0 for a
    /// retraction). A move of E alone goes from a point to itself.
    Move { from: DVec3, to: DVec3, de: f64 },
    /// A line that is not G-code words: a firmware text command.
    Text(&'a str),
}

/// The most an arc's chords stray from it, mm: far below a bead's width,
/// so an arc read back fills what its bead does.
pub const ARC_CHORD_MM: f64 = 0.002;

/// Follow a G-code program line by line, calling `f` with each thing it
/// does: the one reader of G-code, for the layer views and for the fill
/// measure of any slicer's output. It keeps the modal state: absolute
/// or relative XYZ (`G90`/`G91`) and E (`M82`/`M83`), and `G92`.
pub fn follow<'a>(src: &'a str, mut f: impl FnMut(Event<'a>)) {
    let mut at = DVec3::ZERO;
    let mut e = 0.0f64;
    let (mut relative_e, mut relative_xyz) = (false, false);
    let mut w: Vec<(u8, f64)> = Vec::with_capacity(8);
    for raw in src.lines() {
        let (code, comment) = match raw.find(';') {
            Some(k) => (raw[..k].trim(), Some(raw[k + 1..].trim())),
            None => (raw.trim(), None),
        };
        if let Some(c) = comment {
            f(Event::Comment(c));
        }
        if code.is_empty() {
            continue;
        }
        if is_pause(code) {
            f(Event::Pause);
        }
        if !words(code, &mut w) {
            f(Event::Text(code));
            continue;
        }
        let arg = |c: u8| w[1..].iter().find(|x| x.0 == c).map(|x| x.1);
        let number = w[0].1;
        match (w[0].0, number) {
            (b'G', 0.0 | 1.0 | 2.0 | 3.0) => {
                let axis = |c: u8, was: f64| match arg(c) {
                    Some(v) if relative_xyz => was + v,
                    Some(v) => v,
                    None => was,
                };
                let to = DVec3::new(axis(b'X', at.x), axis(b'Y', at.y), axis(b'Z', at.z));
                let de = match arg(b'E') {
                    Some(v) if relative_e => v,
                    Some(v) => {
                        let d = v - e;
                        e = v;
                        d
                    }
                    None => 0.0,
                };
                if number <= 1.0 {
                    f(Event::Move { from: at, to, de });
                } else {
                    let clockwise = number == 2.0;
                    let centre = match (arg(b'I'), arg(b'J'), arg(b'R')) {
                        (None, None, Some(r)) => {
                            arc_centre(at.truncate(), to.truncate(), r, clockwise)
                        }
                        (i, j, _) => at.truncate() + DVec2::new(i.unwrap_or(0.0), j.unwrap_or(0.0)),
                    };
                    for (a, b, share) in arc_chords(at, to, centre, clockwise) {
                        f(Event::Move {
                            from: a,
                            to: b,
                            de: de * share,
                        });
                    }
                }
                at = to;
            }
            (b'G', 90.0) => relative_xyz = false,
            (b'G', 91.0) => relative_xyz = true,
            (b'G', 92.0) => {
                if let Some(v) = arg(b'E') {
                    e = v;
                }
            }
            (b'M', 82.0) => relative_e = false,
            (b'M', 83.0) => relative_e = true,
            _ => {}
        }
    }
}

/// The words of a line of code into `out`, each a letter and its number
/// (`G1 X10.5 E.2`, spaces optional, a line number `N…` and a checksum
/// `*…` left out), the command first. False for a line that is not all
/// such words: a firmware text command (`M117 text`, Klipper's
/// `EXCLUDE_OBJECT_START NAME=…`).
fn words(code: &str, out: &mut Vec<(u8, f64)>) -> bool {
    out.clear();
    let code = code.split('*').next().unwrap_or("");
    let b = code.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let letter = b[i].to_ascii_uppercase();
        if !letter.is_ascii_alphabetic() {
            return false;
        }
        let start = i + 1;
        let mut j = start;
        while j < b.len() && (b[j].is_ascii_digit() || matches!(b[j], b'.' | b'-' | b'+')) {
            j += 1;
        }
        let Ok(v) = code[start..j].parse::<f64>() else {
            return false;
        };
        if letter != b'N' {
            out.push((letter, v));
        }
        i = j;
    }
    out.first()
        .is_some_and(|w| matches!(w.0, b'G' | b'M' | b'T'))
}

/// The centre of the arc of radius `r` from `a` to `b` (the G2/G3 `R`
/// form): on the side that makes it the short arc for r > 0, the long
/// one for r < 0.
fn arc_centre(a: DVec2, b: DVec2, r: f64, clockwise: bool) -> DVec2 {
    let mid = (a + b) * 0.5;
    let half = a.distance(b) * 0.5;
    let h = (r * r - half * half).max(0.0).sqrt();
    let along = (b - a).normalize_or_zero();
    // the centre of a short clockwise arc lies to the right of a → b
    let side = if clockwise == (r > 0.0) { -1.0 } else { 1.0 };
    mid + along.perp() * h * side
}

/// An arc from `a` to `b` about `centre` (Z rising evenly along it, a
/// helix) as chords within [`ARC_CHORD_MM`] of it, each with its share
/// of the arc's length. An arc that ends where it starts is a full turn.
fn arc_chords(a: DVec3, b: DVec3, centre: DVec2, clockwise: bool) -> Vec<(DVec3, DVec3, f64)> {
    let (u, v) = (a.truncate() - centre, b.truncate() - centre);
    let r = u.length();
    if r < crate::geom::tol::SAME_MM {
        return vec![(a, b, 1.0)];
    }
    let mut sweep = u.angle_to(v);
    if clockwise && sweep >= 0.0 {
        sweep -= std::f64::consts::TAU;
    } else if !clockwise && sweep <= 0.0 {
        sweep += std::f64::consts::TAU;
    }
    // a chord of angle θ strays r·(1 − cos θ/2) from its arc
    let step = 2.0 * (1.0 - (ARC_CHORD_MM / r).min(1.0)).acos();
    let n = ((sweep.abs() / step.max(crate::geom::tol::STRAIGHT_RAD)).ceil() as usize)
        .clamp(1, 100_000);
    let point = |k: usize| {
        let t = k as f64 / n as f64;
        let p = centre + DVec2::from_angle(sweep * t).rotate(u);
        p.extend(a.z + (b.z - a.z) * t)
    };
    (0..n)
        .map(|k| {
            let to = if k + 1 == n { b } else { point(k + 1) };
            (point(k), to, 1.0 / n as f64)
        })
        .collect()
}

/// Read a G-code program's layers (at each `;LAYER:` comment), its
/// extruding polylines and its pauses.
pub fn read(src: &str) -> Toolpaths {
    let mut t = Toolpaths::default();
    let mut cur: Option<Vec<DVec2>> = None;
    let flush = |t: &mut Toolpaths, cur: &mut Option<Vec<DVec2>>| {
        if let Some(p) = cur.take()
            && p.len() >= 2
            && let Some(l) = t.layers.last_mut()
        {
            l.paths.push(p);
        }
    };
    follow(src, |ev| match ev {
        Event::Comment(c) => {
            if let Some(n) = c.strip_prefix("LAYER:") {
                flush(&mut t, &mut cur);
                t.layers.push(LayerPaths {
                    index: n.trim().parse().unwrap_or(t.layers.len()),
                    ..LayerPaths::default()
                });
            }
        }
        Event::Pause => {
            flush(&mut t, &mut cur);
            if !t.layers.is_empty() {
                t.pauses_after.push(t.layers.len() - 1);
            }
        }
        Event::Text(line) => t.text_lines.push(line.to_string()),
        Event::Move { from, to, de } => {
            let moved = to.truncate() != from.truncate();
            if de > 0.0 && moved {
                let p = cur.get_or_insert_with(|| vec![from.truncate()]);
                p.push(to.truncate());
                if let Some(l) = t.layers.last_mut() {
                    l.z = to.z;
                    l.extruded += from.truncate().distance(to.truncate());
                }
            } else if moved {
                flush(&mut t, &mut cur);
            }
        }
    });
    flush(&mut t, &mut cur);
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn moves(src: &str) -> Vec<(DVec3, DVec3, f64)> {
        let mut out = Vec::new();
        follow(src, |ev| {
            if let Event::Move { from, to, de } = ev {
                out.push((from, to, de));
            }
        });
        out
    }

    #[test]
    fn words_are_read_with_or_without_spaces_and_text_is_kept() {
        let mut w = Vec::new();
        assert!(words("G1X10.5 Y-2 E.25", &mut w));
        assert_eq!(
            w,
            vec![(b'G', 1.0), (b'X', 10.5), (b'Y', -2.0), (b'E', 0.25)]
        );
        assert!(words("N12 G1 X1*77", &mut w));
        assert_eq!(w, vec![(b'G', 1.0), (b'X', 1.0)]);
        assert!(!words("M117 printing", &mut w));
        assert!(!words("EXCLUDE_OBJECT_START NAME=tile_1", &mut w));
        let mut text = Vec::new();
        follow("M117 hello ; a note\nPAUSE\n", |ev| {
            if let Event::Text(t) = ev {
                text.push(t)
            }
        });
        assert_eq!(text, vec!["M117 hello", "PAUSE"]);
    }

    #[test]
    fn absolute_e_keeps_its_last_digit() {
        // at 12 m of filament an f32 has a step of about 1 µm; the
        // reader's f64 gives the 0.0001 mm pushed exactly enough
        let m = moves("M82\nG92 E12345.6789\nG1 X1 E12345.679\n");
        assert_eq!(m.len(), 1);
        assert!((m[0].2 - 0.0001).abs() < 1e-9, "{}", m[0].2);
    }

    #[test]
    fn relative_xyz_and_e_are_followed() {
        let m = moves("G1 X10 Y10 Z1\nG91\nM83\nG1 X1 Z0.5 E0.2\nG90\nG1 X0\n");
        assert_eq!(m[1].1, DVec3::new(11.0, 10.0, 1.5));
        assert!((m[1].2 - 0.2).abs() < 1e-12);
        assert_eq!(m[2].1, DVec3::new(0.0, 10.0, 1.5));
    }

    #[test]
    fn a_full_circle_is_read_as_chords_of_its_length_and_e() {
        // G2 from (10, 0) about the origin (I−10) back to (10, 0): a whole
        // clockwise turn of radius 10, 62.83 mm, pushing 2 mm of filament
        let m = moves("G1 X10 Y0\nM83\nG2 X10 Y0 I-10 J0 E2\n");
        let chords = &m[1..];
        let length: f64 = chords.iter().map(|c| c.0.distance(c.1)).sum();
        let e: f64 = chords.iter().map(|c| c.2).sum();
        let turn = std::f64::consts::TAU * 10.0;
        assert!((length - turn).abs() < 1e-3 * turn, "{length}");
        assert!((e - 2.0).abs() < 1e-9);
        // every chord's middle within the tolerance of the circle
        for c in chords {
            let mid = (c.0 + c.1).truncate() * 0.5;
            assert!(10.0 - mid.length() <= ARC_CHORD_MM + 1e-9);
        }
        // clockwise: the first chord heads down (−y) from (10, 0)
        assert!(chords[0].1.y < 0.0);
        assert_eq!(chords.last().unwrap().1, DVec3::new(10.0, 0.0, 0.0));
    }

    #[test]
    fn an_arc_by_its_radius_takes_the_short_way_for_a_positive_r() {
        // a quarter turn counter-clockwise from (10, 0) to (0, 10), R10:
        // its centre is the origin, so its middle is at 45°
        let m = moves("G1 X10 Y0\nG3 X0 Y10 R10 E1\n");
        let chords = &m[1..];
        let length: f64 = chords.iter().map(|c| c.0.distance(c.1)).sum();
        assert!(
            (length - std::f64::consts::FRAC_PI_2 * 10.0).abs() < 1e-2,
            "{length}"
        );
        let mid = chords[chords.len() / 2].0.truncate();
        assert!((mid.length() - 10.0).abs() < 1e-6, "{mid}");
    }
}
