//! Reading G-code back (with the gcode crate): the extrusion paths of each
//! `;LAYER:` and where the print pauses. For the `layers` view and tests.
//!
//! The gcode crate reads G and M words with numeric arguments; firmware
//! text commands (`M117 message`, `M0 message`, Klipper's `PAUSE`) are not
//! in its grammar, so each line is parsed on its own and those that fail
//! are kept as text.

use glam::DVec2;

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
    /// Lines the gcode crate could not read (firmware text commands).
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

/// Read a G-code program.
pub fn read(src: &str) -> Toolpaths {
    use gcode::{Code, Value};
    let mut t = Toolpaths::default();
    let (mut x, mut y, mut z, mut e) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut relative = false;
    let mut cur: Option<Vec<DVec2>> = None;
    let flush = |t: &mut Toolpaths, cur: &mut Option<Vec<DVec2>>| {
        if let Some(p) = cur.take()
            && p.len() >= 2
            && let Some(l) = t.layers.last_mut()
        {
            l.paths.push(p);
        }
    };
    for raw in src.lines() {
        if let Some(n) = raw.strip_prefix(";LAYER:") {
            flush(&mut t, &mut cur);
            t.layers.push(LayerPaths {
                index: n.trim().parse().unwrap_or(t.layers.len()),
                ..LayerPaths::default()
            });
            continue;
        }
        let line = raw.split(';').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        if is_pause(line) {
            flush(&mut t, &mut cur);
            if !t.layers.is_empty() {
                t.pauses_after.push(t.layers.len() - 1);
            }
        }
        let Ok(prog) = gcode::parse(line) else {
            t.text_lines.push(line.to_string());
            continue;
        };
        for block in &prog.blocks {
            for code in &block.codes {
                let arg = |args: &[gcode::Argument], c: char| {
                    args.iter()
                        .find(|a| a.letter == c)
                        .and_then(|a| match a.value {
                            Value::Literal(v) => Some(v as f64),
                            _ => None,
                        })
                };
                match code {
                    Code::General(g) if g.number.major() <= 1 => {
                        let (x0, y0) = (x, y);
                        x = arg(&g.args, 'X').unwrap_or(x);
                        y = arg(&g.args, 'Y').unwrap_or(y);
                        z = arg(&g.args, 'Z').unwrap_or(z);
                        let de = match arg(&g.args, 'E') {
                            Some(v) if relative => v,
                            Some(v) => {
                                let d = v - e;
                                e = v;
                                d
                            }
                            None => 0.0,
                        };
                        let moved = (x, y) != (x0, y0);
                        if de > 0.0 && moved {
                            let p = cur.get_or_insert_with(|| vec![DVec2::new(x0, y0)]);
                            p.push(DVec2::new(x, y));
                            if let Some(l) = t.layers.last_mut() {
                                l.z = z;
                                l.extruded += DVec2::new(x0, y0).distance(DVec2::new(x, y));
                            }
                        } else if moved {
                            flush(&mut t, &mut cur);
                        }
                    }
                    Code::General(g) if g.number.major() == 92 => {
                        if let Some(v) = arg(&g.args, 'E') {
                            e = v;
                        }
                    }
                    Code::Miscellaneous(m) if m.number.major() == 82 => relative = false,
                    Code::Miscellaneous(m) if m.number.major() == 83 => relative = true,
                    _ => {}
                }
            }
        }
    }
    flush(&mut t, &mut cur);
    t
}
