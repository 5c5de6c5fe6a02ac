//! SVG export: one path per tile (even-odd, holes included), the fabric
//! outline, coordinates in mm with the y axis pointing up as in the file.

use std::fmt::Write;

use crate::geom::poly::{Polygon, Ring};
use crate::tiling::Layout;

fn ring_d(out: &mut String, r: &Ring, ymax: f64) {
    for (i, p) in r.iter().enumerate() {
        let q = p.to_mm();
        let _ = write!(
            out,
            "{}{:.3} {:.3}",
            if i == 0 { "M" } else { "L" },
            q.x,
            ymax - q.y
        );
        out.push(' ');
    }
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
    let fb = layout.fabric.bbox();
    let view = fb.union(
        &layout
            .polygons()
            .fold(crate::geom::poly::BBox::EMPTY, |b, p| b.union(&p.bbox())),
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
    let fabric = path(&[&layout.fabric_polygon], ymax);
    let _ = writeln!(
        s,
        r##"  <path id="fabric" d="{fabric}" fill="none" stroke="#999" stroke-width="0.2"/>"##
    );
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
            let _ = writeln!(
                s,
                r#"    <path id="tile-{}-{}" d="{}"/>"#,
                t.col,
                t.row,
                path(&ps, ymax)
            );
        }
    }
    let _ = writeln!(s, "  </g>");
    let _ = writeln!(s, "</svg>");
    s
}

fn xml_escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
