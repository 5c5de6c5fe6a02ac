//! A sweep's variants side by side (`sweep --gallery`), as the paper's
//! Figure 5 shows them: one cell per variant with its tiled layout (or its
//! motif), and under it its values, its check verdict and one chosen
//! column of the CSV.
//!
//! With two swept keys the cells form a matrix, the first key down and
//! the second across, each row and column headed by its value; with one,
//! a row; with more, a grid in CSV order. The drawing is laid out once, as
//! filled shapes and text in pixels, and then written either as SVG (real
//! vector paths a designer can open in Inkscape, each cell a group whose
//! labels are text) or rasterised into a PNG (tiny-skia's anti-aliased
//! fills, and an 8 × 8 bitmap font for the labels).

use std::fmt::Write as _;
use std::path::Path;

use glam::DVec2;

use super::{Columns, Row, Setting, cells};
use crate::check::Kind as Violation;
use crate::design::Built;
use crate::error::{Error, Result};
use crate::export::svg::xml_escape as xml;
use crate::geom::poly::{BBox, Polygon};

/// The gallery's file format, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    pub fn of(path: &Path) -> Result<Format> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(Error::usage(
                format!("--gallery {}", path.display()),
                "a gallery is an .svg or a .png file",
                "--gallery variants.svg (vector, opens in Inkscape) or --gallery variants.png",
            )),
        }
    }

    pub fn kind(self) -> crate::output::Kind {
        match self {
            Format::Svg => crate::output::Kind::Svg,
            Format::Png => crate::output::Kind::Png,
        }
    }
}

/// The column `--gallery-metric` names, as its index among
/// [`Columns::names`].
pub fn metric_column(name: &str, c: Columns) -> Result<usize> {
    let names = c.names();
    names
        .iter()
        .position(|n| *n == name && *n != "error")
        .ok_or_else(|| {
            Error::usage(
                format!("--gallery-metric {name}"),
                format!("there is no CSV column {name:?} to show"),
                format!("one of {}", names[..names.len() - 1].join(", ")),
            )
        })
}

/// What the gallery draws.
pub struct Gallery<'a> {
    pub title: &'a str,
    pub settings: &'a [Setting],
    pub rows: &'a [Row],
    /// Each row's design, where it built.
    pub built: &'a [Option<Built>],
    /// The motif, not the tiled layout.
    pub motif: bool,
    /// The CSV column shown under each cell (see [`metric_column`]).
    pub metric: usize,
    pub columns: Columns,
}

/// A cell's drawing box, px.
const BOX: f64 = 200.0;
/// Space around and between cells, px.
const PAD: f64 = 16.0;
/// A label line, px.
const LINE: f64 = 12.0;
/// Most pixels a PNG gallery may have.
const MAX_PIXELS: f64 = 120e6;

#[derive(Clone, Copy)]
enum Ink {
    Fabric,
    Print,
    Text,
    Good,
    Bad,
}

impl Ink {
    fn rgb(self) -> (u8, u8, u8) {
        match self {
            Ink::Fabric => (0xe8, 0xe4, 0xdc),
            Ink::Print => (0x30, 0x30, 0x38),
            Ink::Text => (0x20, 0x20, 0x20),
            Ink::Good => (0x1b, 0x7a, 0x2e),
            Ink::Bad => (0xb0, 0x20, 0x20),
        }
    }

    fn hex(self) -> String {
        let (r, g, b) = self.rgb();
        format!("#{r:02x}{g:02x}{b:02x}")
    }
}

/// Rings in px, filled even-odd.
struct Shape {
    rings: Vec<Vec<DVec2>>,
    ink: Ink,
}

struct Label {
    /// Left end of the baseline's box, px (the text's top-left).
    at: DVec2,
    text: String,
    class: &'static str,
    ink: Ink,
}

/// One variant's cell.
struct Cell {
    index: usize,
    values: String,
    shapes: Vec<Shape>,
    labels: Vec<Label>,
}

/// The laid-out drawing.
struct Scene {
    size: DVec2,
    /// The rows' headings' width, px.
    left: f64,
    cells: Vec<Cell>,
    /// The title and the row and column headings.
    heads: Vec<Label>,
}

impl Gallery<'_> {
    /// The gallery as the bytes of its file.
    pub fn render(&self, f: Format) -> Result<Vec<u8>> {
        let s = self.scene();
        match f {
            Format::Svg => Ok(svg(&s, self.title).into_bytes()),
            Format::Png => png(&s),
        }
    }

    /// Where each row's cell goes, (row, column), and the grid's size.
    fn places(&self) -> (Vec<(usize, usize)>, usize, usize) {
        match self.settings {
            [_, b] => {
                let across = b.values.len().max(1);
                let p: Vec<(usize, usize)> = self
                    .rows
                    .iter()
                    .map(|r| (r.index / across, r.index % across))
                    .collect();
                let down = p.iter().map(|x| x.0 + 1).max().unwrap_or(1);
                (p, down, across)
            }
            [_] => {
                let p: Vec<(usize, usize)> = self.rows.iter().map(|r| (0, r.index)).collect();
                let across = p.iter().map(|x| x.1 + 1).max().unwrap_or(1);
                (p, 1, across)
            }
            _ => {
                let n = self.rows.len().max(1);
                let across = (n as f64).sqrt().ceil() as usize;
                let p = (0..self.rows.len())
                    .map(|k| (k / across, k % across))
                    .collect();
                (p, n.div_ceil(across), across)
            }
        }
    }

    fn scene(&self) -> Scene {
        let (places, down, across) = self.places();
        let lines = self.settings.len() + 2;
        let cell_h = BOX + lines as f64 * LINE + 6.0;
        // the rows' headings: the key, and each value under it
        let left = match self.settings {
            [a, _] => {
                let widest = a
                    .values
                    .iter()
                    .map(|v| super::value_text(v).chars().count() + 2)
                    .chain([a.key.chars().count()])
                    .max()
                    .unwrap_or(0);
                (widest as f64 * 8.0 + 12.0).clamp(60.0, 240.0)
            }
            _ => 0.0,
        };
        let matrix = self.settings.len() == 2;
        let top = 28.0
            + if matrix || self.settings.len() == 1 {
                16.0
            } else {
                0.0
            };
        let origin = DVec2::new(PAD + left, PAD + top);
        let step = DVec2::new(BOX + PAD, cell_h + PAD);
        let size = origin + DVec2::new(across as f64 * step.x, down as f64 * step.y);
        let mut heads = vec![Label {
            at: DVec2::new(PAD, PAD),
            text: match self.settings {
                [a, b] => format!("{}: {} down, {} across", self.title, a.key, b.key),
                [a] => format!("{}: {} across", self.title, a.key),
                _ => format!("{}: variants in CSV order", self.title),
            },
            class: "title",
            ink: Ink::Text,
        }];
        if let [a, b] = self.settings {
            for (j, v) in b.values.iter().enumerate() {
                heads.push(Label {
                    at: origin + DVec2::new(j as f64 * step.x, -16.0),
                    text: format!("{} = {}", b.key, super::value_text(v)),
                    class: "column",
                    ink: Ink::Text,
                });
            }
            for (i, v) in a.values.iter().enumerate().take(down) {
                let y = origin.y + i as f64 * step.y + BOX / 2.0 - LINE;
                heads.push(Label {
                    at: DVec2::new(PAD, y),
                    text: a.key.clone(),
                    class: "row-key",
                    ink: Ink::Text,
                });
                heads.push(Label {
                    at: DVec2::new(PAD, y + LINE),
                    text: format!("= {}", super::value_text(v)),
                    class: "row",
                    ink: Ink::Text,
                });
            }
        }
        let names = self.columns.names();
        let cells = self
            .rows
            .iter()
            .zip(self.built)
            .zip(places)
            .map(|((r, b), (i, j))| {
                let at = origin + DVec2::new(j as f64 * step.x, i as f64 * step.y);
                self.cell(r, b.as_ref(), at, &names)
            })
            .collect();
        Scene {
            size,
            left,
            cells,
            heads,
        }
    }

    fn cell(&self, r: &Row, b: Option<&Built>, at: DVec2, names: &[&str]) -> Cell {
        let mut shapes = Vec::new();
        if let Some(b) = b {
            let (fabric, print): (Vec<&Polygon>, Vec<&Polygon>) = if self.motif {
                (Vec::new(), b.region.polygons.iter().collect())
            } else {
                (
                    b.layout.fabric_polygons.iter().collect(),
                    b.layout.polygons().collect(),
                )
            };
            let view = fabric
                .iter()
                .chain(&print)
                .fold(BBox::EMPTY, |v, p| v.union(&p.bbox()));
            let span = view.size().max_element();
            if span > 0.0 && span.is_finite() {
                let k = (BOX - 4.0) / span;
                let mid = (view.min + view.max) / 2.0;
                let centre = at + DVec2::splat(BOX / 2.0);
                // the y axis up, as in the file
                let px = |q: DVec2| centre + DVec2::new(q.x - mid.x, mid.y - q.y) * k;
                let ring = |p: &Polygon| -> Vec<Vec<DVec2>> {
                    p.rings()
                        .map(|r| r.iter().map(|q| px(q.to_mm())).collect())
                        .collect()
                };
                for (set, ink) in [(fabric, Ink::Fabric), (print, Ink::Print)] {
                    let rings: Vec<Vec<DVec2>> = set.iter().flat_map(|p| ring(p)).collect();
                    if !rings.is_empty() {
                        shapes.push(Shape { rings, ink });
                    }
                }
            }
        }
        let mut labels = Vec::new();
        let mut y = at.y + BOX + 4.0;
        let mut line = |text: String, class: &'static str, ink: Ink| {
            labels.push(Label {
                at: DVec2::new(at.x, y),
                text,
                class,
                ink,
            });
            y += LINE;
        };
        for (s, v) in self.settings.iter().zip(&r.values) {
            line(format!("{} = {v}", s.key), "value", Ink::Text);
        }
        let (verdict, ink) = verdict(r);
        line(verdict, "verdict", ink);
        let cells = cells(r, self.columns);
        let name = names[self.metric];
        let shown = cells.get(self.metric).cloned().unwrap_or_default();
        line(
            format!(
                "{name} = {}",
                if shown.is_empty() {
                    "-"
                } else {
                    shown.as_str()
                }
            ),
            "metric",
            Ink::Text,
        );
        let values = self
            .settings
            .iter()
            .zip(&r.values)
            .map(|(s, v)| format!("{}={v}", s.key))
            .collect::<Vec<_>>()
            .join(" ");
        Cell {
            index: r.index,
            values,
            shapes,
            labels,
        }
    }
}

/// "printable", the violation counts by kind, or why it did not build.
fn verdict(r: &Row) -> (String, Ink) {
    match &r.report {
        Some(rep) if rep.is_clean() => ("printable".into(), Ink::Good),
        Some(rep) => {
            let by: Vec<String> = Violation::ALL
                .iter()
                .filter(|k| rep.count(**k) > 0)
                .map(|k| format!("{} {}", rep.count(*k), k.name()))
                .collect();
            (by.join(", "), Ink::Bad)
        }
        None => {
            let why = r.error.as_deref().unwrap_or("");
            (format!("failed: {why}"), Ink::Bad)
        }
    }
}

fn svg(s: &Scene, title: &str) -> String {
    let mut o = String::new();
    let _ = writeln!(o, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif" font-size="10">"#,
        w = s.size.x,
        h = s.size.y
    );
    let _ = writeln!(o, "  <title>{}</title>", xml(title));
    let _ = writeln!(
        o,
        r##"  <rect width="100%" height="100%" fill="#ffffff"/>"##
    );
    let text = |o: &mut String, l: &Label, indent: &str| {
        let _ = writeln!(
            o,
            r#"{indent}<text class="{}" x="{:.1}" y="{:.1}" fill="{}">{}</text>"#,
            l.class,
            l.at.x,
            l.at.y + 9.0,
            l.ink.hex(),
            xml(&l.text)
        );
    };
    for h in &s.heads {
        text(&mut o, h, "  ");
    }
    for c in &s.cells {
        let _ = writeln!(
            o,
            r#"  <g class="variant" id="variant-{}" data-variant="{}" data-values="{}">"#,
            c.index,
            c.index,
            xml(&c.values)
        );
        for sh in &c.shapes {
            let mut d = String::new();
            for r in &sh.rings {
                for (k, q) in r.iter().enumerate() {
                    let _ = write!(
                        d,
                        "{}{:.2} {:.2} ",
                        if k == 0 { "M" } else { "L" },
                        q.x,
                        q.y
                    );
                }
                d.push_str("Z ");
            }
            let _ = writeln!(
                o,
                r#"    <path d="{}" fill="{}" fill-rule="evenodd"/>"#,
                d.trim_end(),
                sh.ink.hex()
            );
        }
        for l in &c.labels {
            text(&mut o, l, "    ");
        }
        let _ = writeln!(o, "  </g>");
    }
    o.push_str("</svg>\n");
    o
}

fn png(s: &Scene) -> Result<Vec<u8>> {
    let left = s.left;
    use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Transform};
    let (w, h) = (s.size.x.ceil(), s.size.y.ceil());
    if w * h > MAX_PIXELS {
        return Err(Error::usage(
            "--gallery",
            format!(
                "{} cells make a picture of {w:.0} × {h:.0} pixels, too large for a PNG",
                s.cells.len()
            ),
            "write an .svg gallery, or sweep fewer values",
        ));
    }
    let mut pm = Pixmap::new(w as u32, h as u32)
        .ok_or_else(|| Error::Internal("the gallery has no size".into()))?;
    pm.fill(Color::WHITE);
    for c in &s.cells {
        for sh in &c.shapes {
            let mut pb = PathBuilder::new();
            for r in &sh.rings {
                for (k, q) in r.iter().enumerate() {
                    if k == 0 {
                        pb.move_to(q.x as f32, q.y as f32);
                    } else {
                        pb.line_to(q.x as f32, q.y as f32);
                    }
                }
                pb.close();
            }
            if let Some(path) = pb.finish() {
                let (r, g, b) = sh.ink.rgb();
                let mut paint = Paint::default();
                paint.set_color_rgba8(r, g, b, 255);
                paint.anti_alias = true;
                pm.fill_path(
                    &path,
                    &paint,
                    FillRule::EvenOdd,
                    Transform::identity(),
                    None,
                );
            }
        }
    }
    let (pw, ph) = (pm.width() as usize, pm.height() as usize);
    let data = pm.data_mut();
    let mut put = |x: usize, y: usize, (r, g, b): (u8, u8, u8)| {
        if x < pw && y < ph {
            let i = (y * pw + x) * 4;
            data[i..i + 4].copy_from_slice(&[r, g, b, 255]);
        }
    };
    let mut text = |l: &Label, limit: f64| {
        let chars = ((limit / 8.0).floor() as usize).max(1);
        let t: Vec<char> = l.text.chars().collect();
        let shown: String = if t.len() > chars {
            t[..chars - 1].iter().collect::<String>() + "~"
        } else {
            l.text.clone()
        };
        for (k, ch) in shown.chars().enumerate() {
            let glyph = font8x8::legacy::BASIC_LEGACY
                .get(ch as usize)
                .copied()
                .unwrap_or(font8x8::legacy::BASIC_LEGACY[b'?' as usize]);
            for (gy, row) in glyph.iter().enumerate() {
                for gx in 0..8 {
                    if row & (1 << gx) != 0 {
                        put(
                            l.at.x as usize + k * 8 + gx,
                            l.at.y as usize + gy,
                            l.ink.rgb(),
                        );
                    }
                }
            }
        }
    };
    for hd in &s.heads {
        let limit = match hd.class {
            "row" | "row-key" => left - 4.0,
            "column" => BOX,
            _ => s.size.x - 2.0 * PAD,
        };
        text(hd, limit);
    }
    for c in &s.cells {
        for l in &c.labels {
            text(l, BOX + PAD - 4.0);
        }
    }
    let img = image::RgbaImage::from_raw(pw as u32, ph as u32, pm.take())
        .ok_or_else(|| Error::Internal("the gallery's pixels".into()))?;
    Ok(crate::render::thumbnail::png(&img))
}
