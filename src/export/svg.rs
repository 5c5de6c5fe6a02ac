//! SVG export: one path per tile (even-odd, holes included), the fabric
//! outline, coordinates in mm with the y axis pointing up as in the file.

use std::fmt::Write;

use crate::geom::poly::{BBox, Polygon, Ring, ring_from_mm};
use crate::tiling::Layout;

/// A polyline's path data, mm, the y axis turned down from `ymax`.
fn line_d(out: &mut String, pts: impl Iterator<Item = glam::DVec2>, ymax: f64) {
    for (i, q) in pts.enumerate() {
        let _ = write!(
            out,
            "{}{:.3} {:.3}",
            if i == 0 { "M" } else { "L" },
            q.x,
            ymax - q.y
        );
        out.push(' ');
    }
}

fn ring_d(out: &mut String, r: &Ring, ymax: f64) {
    line_d(out, r.iter().map(|p| p.to_mm()), ymax);
    out.push_str("Z ");
}

fn path(polys: &[&Polygon], ymax: f64) -> String {
    let mut d = String::new();
    for p in polys {
        for r in p.rings() {
            ring_d(&mut d, r, ymax);
        }
    }
    d.trim_end().to_string()
}

/// The layout as an SVG document.
pub fn to_svg(layout: &Layout, title: &str) -> String {
    let parts = layout.fabric.parts();
    let cuts = BBox::from_points(parts.iter().flat_map(|p| p.cut.outer.iter()));
    let fb = layout.fabric.bbox().union(&cuts);
    let view = fb.union(
        &layout
            .polygons()
            .fold(BBox::EMPTY, |b, p| b.union(&p.bbox())),
    );
    let (w, h) = (view.size().x, view.size().y);
    let ymax = view.max.y;
    let mut s = String::new();
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.3}mm" height="{h:.3}mm" viewBox="{:.3} {:.3} {w:.3} {h:.3}">"#,
        view.min.x,
        ymax - view.max.y
    );
    let _ = writeln!(s, "  <title>{}</title>", xml_escape(title));
    let fabric = path(&layout.fabric_polygons.iter().collect::<Vec<_>>(), ymax);
    let _ = writeln!(
        s,
        r##"  <path id="fabric" d="{fabric}" fill="none" stroke="#999" stroke-width="0.2"/>"##
    );
    cut_lines(&mut s, parts, ymax);
    cells(&mut s, layout, ymax);
    tiles(&mut s, layout, parts, ymax);
    let _ = writeln!(s, "</svg>");
    s
}

/// Each garment piece's cut line, to cut the printed sheet along, with
/// its grain line and notches (none without pieces).
fn cut_lines(s: &mut String, parts: &[crate::pattern::piece::Part], ymax: f64) {
    if parts.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        r##"  <g id="cut-lines" fill="none" stroke="#000" stroke-width="0.3">"##
    );
    for (k, p) in parts.iter().enumerate() {
        let id = part_id(p, k);
        let cut = Polygon {
            outer: ring_from_mm(&p.cut.outer),
            holes: p.cut.holes.iter().map(|h| ring_from_mm(h)).collect(),
        };
        let _ = writeln!(
            s,
            r#"    <path id="cut-{id}" d="{}"/>"#,
            path(&[&cut], ymax)
        );
        let mut marks = String::new();
        for line in p
            .grain
            .iter()
            .map(|g| g.as_slice())
            .chain(p.notches.iter().map(Vec::as_slice))
        {
            line_d(&mut marks, line.iter().copied(), ymax);
        }
        if !marks.is_empty() {
            let _ = writeln!(
                s,
                r#"    <path id="marks-{id}" d="{}" stroke-width="0.2"/>"#,
                marks.trim_end()
            );
        }
    }
    let _ = writeln!(s, "  </g>");
}

/// The cells of the tiling underneath: the lattice's, the symmetry
/// group's, or a grown tiling's tiles.
fn cells(s: &mut String, layout: &Layout, ymax: f64) {
    let _ = writeln!(
        s,
        r##"  <g id="cells" fill="none" stroke="#bbb" stroke-width="0.1">"##
    );
    for c in layout.cells() {
        let mut d = String::new();
        line_d(&mut d, c.corners.into_iter(), ymax);
        let aspect = c
            .aspect
            .map_or(String::new(), |a| format!(r#" data-aspect="{a}""#));
        let _ = writeln!(s, r#"    <path data-kind="{}"{aspect} d="{d}Z"/>"#, c.kind);
    }
    let _ = writeln!(s, "  </g>");
}

/// The tiles: one path of their union when merged, else one each, named
/// by piece, place and copy (an aperiodic tile by its place and label).
fn tiles(s: &mut String, layout: &Layout, parts: &[crate::pattern::piece::Part], ymax: f64) {
    let _ = writeln!(
        s,
        r##"  <g id="tiles" fill="#222" fill-rule="evenodd" stroke="none">"##
    );
    if layout.is_merged() {
        let all: Vec<&Polygon> = layout.polygons().collect();
        let _ = writeln!(s, r#"    <path id="union" d="{}"/>"#, path(&all, ymax));
    } else {
        for t in &layout.tiles {
            let ps: Vec<&Polygon> = t.polygons.iter().collect();
            // several pieces' tiles are told apart by the piece
            let piece = match parts.get(t.piece) {
                Some(p) if parts.len() > 1 => format!("{}-", part_id(p, t.piece)),
                _ => String::new(),
            };
            // a symmetry group's copies in one cell are told apart too
            let copy = if layout.symmetry.is_some() {
                format!("-{}", t.copy)
            } else {
                String::new()
            };
            // an aperiodic tiling's tiles go by their place in the patch,
            // and carry their label
            let _ = match t.label {
                Some(l) => writeln!(
                    s,
                    r#"    <path id="{piece}tile-{}" data-label="{}" d="{}"/>"#,
                    t.col,
                    l.name(),
                    path(&ps, ymax)
                ),
                None => writeln!(
                    s,
                    r#"    <path id="{piece}tile-{}-{}{copy}" d="{}"/>"#,
                    t.col,
                    t.row,
                    path(&ps, ymax)
                ),
            };
        }
    }
    let _ = writeln!(s, "  </g>");
}

/// A garment piece's id in the SVG: its name as G-code objects carry it
/// ([`crate::pattern::piece::clean_name`]), or `piece-N`.
fn part_id(p: &crate::pattern::piece::Part, k: usize) -> String {
    p.name
        .as_deref()
        .map(crate::pattern::piece::clean_name)
        .filter(|n| !n.is_empty())
        .unwrap_or_else(|| format!("piece-{}", k + 1))
}

pub(crate) fn xml_escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
