//! A picture of the print from above, for the G-code's header: printer
//! hosts (Mainsail, Fluidd, OctoPrint) and many printer screens show it in
//! their file lists.
//!
//! The mesh is drawn top-down with a depth buffer: only faces turned up
//! are seen, lit from the upper left, lighter the higher they stand, and
//! darker where the height steps (the texture's edges). Around the print
//! the picture is transparent. The block in the G-code is the one
//! PrusaSlicer writes: `; thumbnail begin WxH LEN`, the PNG in base64 on
//! lines of at most 78 characters, `; thumbnail end`, where LEN counts the
//! base64 characters.

use base64::Engine;
use glam::{DVec2, DVec3};

use crate::mesh::Mesh;

/// The texture's colour, RGB.
const COLOUR: [f64; 3] = [232.0, 128.0, 48.0];

/// A picture `w` × `h` pixels of `mesh` from above, RGBA, rows from the
/// far side of the bed (+y) to the near, the print centred and scaled to
/// fit with a pixel to spare on each side.
pub fn render(mesh: &Mesh, w: u32, h: u32) -> image::RgbaImage {
    let (w, h) = (w.max(1), h.max(1));
    let mut img = image::RgbaImage::new(w, h);
    let (lo, hi) = mesh.bbox();
    let span = (hi - lo)
        .truncate()
        .max(DVec2::splat(crate::geom::tol::NO_LENGTH_MM));
    let room = DVec2::new((w as f64 - 2.0).max(1.0), (h as f64 - 2.0).max(1.0));
    let scale = (room.x / span.x).min(room.y / span.y);
    let centre = (lo + hi).truncate() * 0.5;
    let mid = DVec2::new(w as f64, h as f64) * 0.5;
    let to_px = |p: DVec3| {
        let q = (p.truncate() - centre) * scale;
        DVec2::new(mid.x + q.x, mid.y - q.y)
    };
    let (n, wi) = ((w * h) as usize, w as usize);
    let mut depth = vec![f64::NEG_INFINITY; n];
    let mut light = vec![0.0f64; n];
    let sun = DVec3::new(-0.4, 0.5, 1.0).normalize();
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        let normal = (b - a).cross(c - a);
        if normal.z <= 0.0 {
            continue;
        }
        let lit = normal.normalize().dot(sun).max(0.0);
        let (pa, pb, pc) = (to_px(a), to_px(b), to_px(c));
        let area = (pb - pa).perp_dot(pc - pa);
        if area.abs() < crate::geom::tol::DEGENERATE {
            continue;
        }
        let x0 = pa.x.min(pb.x).min(pc.x).floor().max(0.0) as usize;
        let x1 = (pa.x.max(pb.x).max(pc.x).ceil() as usize).min(wi);
        let y0 = pa.y.min(pb.y).min(pc.y).floor().max(0.0) as usize;
        let y1 = (pa.y.max(pb.y).max(pc.y).ceil() as usize).min(h as usize);
        for y in y0..y1 {
            for x in x0..x1 {
                let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                // barycentric weights, all of one sign inside
                let (u, v) = ((pc - pb).perp_dot(p - pb), (pa - pc).perp_dot(p - pc));
                let s = area - u - v;
                let inside = if area > 0.0 {
                    u >= 0.0 && v >= 0.0 && s >= 0.0
                } else {
                    u <= 0.0 && v <= 0.0 && s <= 0.0
                };
                if !inside {
                    continue;
                }
                let z = (u * a.z + v * b.z + s * c.z) / area;
                let k = y * wi + x;
                if z > depth[k] {
                    depth[k] = z;
                    light[k] = lit;
                }
            }
        }
    }
    let dz = (hi.z - lo.z).max(crate::geom::tol::NO_LENGTH_MM);
    for y in 0..h as usize {
        for x in 0..wi {
            let k = y * wi + x;
            if depth[k] == f64::NEG_INFINITY {
                continue;
            }
            // an edge: a neighbour lower by a tenth of the height, or empty
            let step = [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|&(dx, dy)| {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    if nx < 0 || ny < 0 || nx >= wi as i64 || ny >= h as i64 {
                        return true;
                    }
                    depth[ny as usize * wi + nx as usize] < depth[k] - 0.1 * dz
                });
            let up = (depth[k] - lo.z) / dz;
            let shade = (0.35 + 0.35 * up + 0.3 * light[k]) * if step { 0.6 } else { 1.0 };
            let c = COLOUR.map(|v| (v * shade).round().clamp(0.0, 255.0) as u8);
            img.put_pixel(x as u32, y as u32, image::Rgba([c[0], c[1], c[2], 255]));
        }
    }
    img
}

/// The picture as PNG bytes.
pub fn png(img: &image::RgbaImage) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    // writing to memory fails only on a bad size, which render never makes
    img.write_to(&mut out, image::ImageFormat::Png)
        .expect("a PNG in memory");
    out.into_inner()
}

/// The G-code comment block of one PNG picture `w` × `h`.
pub fn block(png: &[u8], w: u32, h: u32) -> String {
    let text = base64::engine::general_purpose::STANDARD.encode(png);
    let mut s = String::with_capacity(text.len() + text.len() / 39 + 64);
    s.push_str(";\n");
    s.push_str(&format!("; thumbnail begin {w}x{h} {}\n", text.len()));
    for chunk in text.as_bytes().chunks(78) {
        s.push_str("; ");
        // base64 is ASCII
        s.push_str(std::str::from_utf8(chunk).unwrap_or_default());
        s.push('\n');
    }
    s.push_str("; thumbnail end\n;\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two boxes side by side on the x axis, the right one twice as high.
    fn steps() -> Mesh {
        let mut m = Mesh::default();
        for (x0, top) in [(0.0, 1.0), (12.0, 2.0)] {
            let base = m.vertices.len() as u32;
            for i in 0..8u32 {
                m.vertices.push(DVec3::new(
                    x0 + if i & 1 != 0 { 8.0 } else { 0.0 },
                    if i & 2 != 0 { 8.0 } else { 0.0 },
                    if i & 4 != 0 { top } else { 0.0 },
                ));
            }
            for f in crate::mesh::BOX_FACES {
                m.triangles.push(f.map(|i| base + i));
            }
        }
        m
    }

    #[test]
    fn the_picture_shows_what_stands_up_and_where() {
        let img = render(&steps(), 42, 20);
        // the print spans 20 × 8 mm: 40 pixels across at 2 px/mm, 16 high,
        // centred in 42 × 20
        let alpha = |x: u32, y: u32| img.get_pixel(x, y).0[3];
        assert_eq!(alpha(0, 10), 0, "left margin");
        assert_eq!(alpha(41, 10), 0, "right margin");
        assert_eq!(alpha(21, 10), 0, "the gap between the boxes (x 8 to 12 mm)");
        assert_eq!(alpha(10, 1), 0, "above the boxes");
        assert_eq!(alpha(8, 10), 255, "the low box");
        assert_eq!(alpha(32, 10), 255, "the high box");
        // the higher box is lighter, inside and away from the edges
        let lum = |x: u32, y: u32| {
            img.get_pixel(x, y).0[..3]
                .iter()
                .map(|&v| v as u32)
                .sum::<u32>()
        };
        assert!(
            lum(32, 10) > lum(8, 10),
            "{} vs {}",
            lum(32, 10),
            lum(8, 10)
        );
        // an edge is darker than the face inside it
        assert!(lum(1, 10) < lum(8, 10), "{} vs {}", lum(1, 10), lum(8, 10));
    }

    #[test]
    fn the_block_decodes_to_the_png_at_its_size() {
        let img = render(&steps(), 32, 32);
        let bytes = png(&img);
        let b = block(&bytes, 32, 32);
        let lines: Vec<&str> = b.lines().collect();
        assert_eq!(lines[0], ";");
        let head = lines[1].strip_prefix("; thumbnail begin 32x32 ").unwrap();
        let body: String = lines[2..lines.len() - 2]
            .iter()
            .map(|l| l.strip_prefix("; ").unwrap())
            .collect();
        assert!(lines[2..lines.len() - 2].iter().all(|l| l.len() <= 80));
        assert_eq!(head.parse::<usize>().unwrap(), body.len());
        assert_eq!(lines[lines.len() - 2], "; thumbnail end");
        let back = base64::engine::general_purpose::STANDARD
            .decode(body)
            .unwrap();
        let decoded = image::load_from_memory_with_format(&back, image::ImageFormat::Png).unwrap();
        assert_eq!((decoded.width(), decoded.height()), (32, 32));
        assert_eq!(decoded.to_rgba8(), img);
    }
}
