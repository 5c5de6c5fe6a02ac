//! Reading a garment file once and taking its pieces from it: by name,
//! by layer or element, along the grain, with the seam allowance or the
//! sew line; and the list `tessera info` prints.

use std::path::Path;

use glam::DVec2;

use super::{
    AAMA_CUT, AAMA_GRAIN, AAMA_NOTCH, Bad, Format, Found, Outline, Part, classify, dxf, svg,
};
use crate::geom::outline::point_in_ring;

/// A file the fabric's pieces are read from, parsed once however many
/// pieces, layers and lines are read from it.
pub struct Source {
    /// As messages name it.
    name: String,
    scale: Option<f64>,
    /// The tolerance curves are flattened to, mm.
    tol: f64,
    drawing: Drawing,
}

enum Drawing {
    Dxf(Box<dxf::Opened>),
    Svg(Box<usvg::Tree>),
}

impl Source {
    /// The file at `path`, read as `format`, at `scale` mm per unit (or
    /// its own units), its curves within `tol` mm.
    pub fn open(path: &Path, format: Format, scale: Option<f64>, tol: f64) -> Result<Source, Bad> {
        let name = path.display().to_string();
        let tol = if tol.is_finite() && tol > 0.0 {
            tol
        } else {
            0.02
        };
        let drawing = match format {
            Format::Dxf => Drawing::Dxf(Box::new(dxf::open(path, &name, scale)?)),
            Format::Svg => Drawing::Svg(Box::new(svg::open(path, &name)?)),
        };
        Ok(Source {
            name,
            scale,
            tol,
            drawing,
        })
    }

    fn format(&self) -> Format {
        match self.drawing {
            Drawing::Dxf(_) => Format::Dxf,
            Drawing::Svg(_) => Format::Svg,
        }
    }

    /// The loops of its layer (DXF) or element (SVG) `select`, or of its
    /// piece `piece`.
    fn found(&self, select: Option<&str>, piece: Option<&str>) -> Result<Found, Bad> {
        match &self.drawing {
            Drawing::Dxf(d) => dxf::read(d, select, piece, self.tol),
            Drawing::Svg(t) => svg::read(t, &self.name, piece.or(select), self.scale, self.tol),
        }
    }

    /// The open lines of a DXF piece on `layer`, mm (none for SVG).
    fn lines(&self, piece: &str, layer: &str) -> Vec<Vec<DVec2>> {
        match &self.drawing {
            Drawing::Dxf(d) => dxf::lines(d, piece, layer).unwrap_or_default(),
            Drawing::Svg(_) => Vec::new(),
        }
    }
}

/// How a fabric takes its piece: the layer (DXF) or element (SVG) that
/// holds it, or the layer of its cut line within a named piece; its sew
/// line in place of its cut line; turned along its grain line; the seam
/// allowance kept bare inside it.
#[derive(Clone, Copy, Debug, Default)]
pub struct Choice<'a> {
    pub select: Option<&'a str>,
    pub sew: bool,
    pub grain: bool,
    pub allowance: Option<f64>,
    /// The furthest a piece may reach from the origin, mm.
    pub max: f64,
}

/// The piece `piece` of `src` (its one outline when None), as `c` takes
/// it. A piece chosen by name is moved to the origin by its cut line's
/// bounds: garment CAD lays pieces metres apart, and where one lies does
/// not matter. A piece that reaches further than `c.max` mm from the
/// origin is refused.
pub fn part(src: &Source, piece: Option<&str>, c: &Choice) -> Result<Part, Bad> {
    let name = src.name.as_str();
    let format = src.format();
    let found = src.found(c.select, piece)?;
    let (what, key) = match (format, piece, c.select) {
        (_, Some(n), _) => (format!("{name}, piece {n:?},"), "piece"),
        (Format::Dxf, None, Some(l)) => (format!("{name}, layer {l:?},"), "layer"),
        (Format::Svg, None, Some(i)) => (format!("{name}, element {i:?},"), "id"),
        _ => (name.to_string(), "file"),
    };
    let cut = classify(found, &what, key).map_err(|mut b| {
        // a garment file's pieces are its blocks: offer them by name
        if piece.is_none()
            && b.message.contains("more than one piece")
            && let Drawing::Dxf(d) = &src.drawing
            && let Some(names) = dxf::names(d)
        {
            b.help = format!(
                "{}; or a garment piece by name: piece = one of {names} (its cut line, layer {AAMA_CUT:?}, unless `layer` says otherwise)",
                b.help
            );
        }
        b
    })?;
    let region = match piece {
        Some(n) if c.sew && format == Format::Dxf => sew_line(src, n, &cut)?,
        _ => cut.clone(),
    };
    let (grain, notches) = match piece {
        Some(n) if format == Format::Dxf => (
            src.lines(n, AAMA_GRAIN)
                .into_iter()
                .filter_map(|l| Some([*l.first()?, *l.last()?]))
                .max_by(|a, b| (a[1] - a[0]).length().total_cmp(&(b[1] - b[0]).length())),
            src.lines(n, AAMA_NOTCH),
        ),
        _ => (None, Vec::new()),
    };
    let mut p = Part {
        name: piece.map(str::to_string),
        region,
        cut,
        grain,
        notches,
    };
    if piece.is_some() {
        let lo = p.cut.lower_left();
        p = p.moved_by(-lo);
    }
    if c.grain && format == Format::Dxf {
        let Some(a) = p.grain_angle() else {
            return Err(Bad {
                key: "align",
                message: format!(
                    "{name}, piece {:?}, has no grain line: no line on its layer {AAMA_GRAIN:?}",
                    piece.unwrap_or("")
                ),
                help: "draw the grain line on layer 7 (DXF-AAMA's), or leave align out".into(),
            });
        };
        p = p.turned(-a);
        let lo = p.cut.lower_left();
        p = p.moved_by(-lo);
    }
    // a piece as large as the largest fabric the other shapes allow, and
    // no further from the origin: a wrong unit shows here, not later as
    // a tile count or an overflow
    let far = p
        .cut
        .outer
        .iter()
        .map(|q| q.abs().max_element())
        .fold(0.0, f64::max);
    if far.is_nan() || far > c.max {
        return Err(Bad {
            key: if src.scale.is_some() { "scale" } else { key },
            message: format!(
                "{what} reaches {far:.0} mm from the origin, beyond the {:.0} mm a fabric may span",
                c.max
            ),
            help: "check the drawing's units ($INSUNITS for DXF, width and height in mm for SVG), or give `scale = <mm per unit>`".into(),
        });
    }
    // (a seam allowance the validator refuses is not applied)
    if let Some(sa) = c.allowance.filter(|sa| sa.is_finite() && *sa > 0.0) {
        p.region = p.region.inset(sa).ok_or_else(|| Bad {
            key: "seam_allowance",
            message: format!(
                "a seam allowance of {sa} mm leaves nothing of the piece{}: it is nowhere {} mm wide",
                piece.map_or(String::new(), |n| format!(" {n:?}")),
                2.0 * sa
            ),
            help: "a smaller seam_allowance (garment CAD's are 6 to 15 mm)".into(),
        })?;
    }
    Ok(p)
}

/// A DXF piece's sew line: the largest closed outline on one of its
/// other layers that lies inside its cut line `cut`, with the cut
/// line's holes that lie inside it.
fn sew_line(src: &Source, piece: &str, cut: &Outline) -> Result<Outline, Bad> {
    let name = src.name.as_str();
    let cut_layer = AAMA_CUT;
    let layers = src
        .found(None, Some(piece))
        .map(|f| f.names)
        .unwrap_or_default();
    let inside = |o: &Outline| o.outer.iter().all(|q| point_in_ring(*q, &cut.outer));
    let best = layers
        .iter()
        .filter(|l| l.as_str() != cut_layer)
        .filter_map(|l| {
            let f = src.found(Some(l), Some(piece)).ok()?;
            let o = classify(f, name, "outline").ok()?;
            inside(&o).then_some(o)
        })
        .max_by(|a, b| a.area().total_cmp(&b.area()));
    let Some(mut sew) = best else {
        return Err(Bad {
            key: "outline",
            message: format!(
                "{name}, piece {piece:?}, has no sew line: no closed outline inside its cut line on another of its layers ({})",
                layers.join(", ")
            ),
            help: "give `seam_allowance = <mm>` to keep the allowance bare inside the cut line instead".into(),
        });
    };
    sew.holes = cut
        .holes
        .iter()
        .filter(|h| h.iter().all(|q| point_in_ring(*q, &sew.outer)))
        .cloned()
        .collect();
    Ok(sew)
}

/// One piece of a file, as `tessera info` lists it.
#[derive(Clone, Debug, PartialEq)]
pub struct Listed {
    /// The name it is chosen by (`piece = …`): a DXF block's, an SVG id.
    pub name: String,
    /// Its "Piece Name:" text, where it has one.
    pub label: Option<String>,
    /// The layers its entities are on (DXF).
    pub layers: Vec<String>,
    /// Its outline (the cut line), or why it has none.
    pub outline: Result<Outline, String>,
}

/// The pieces of a file: a DXF's placed blocks, an SVG's elements with
/// ids, each with its outline as `piece = …` would read it.
pub fn list(path: &Path, format: Format, scale: Option<f64>, tol: f64) -> Result<Vec<Listed>, Bad> {
    let src = Source::open(path, format, scale, tol)?;
    let name = src.name.as_str();
    Ok(match &src.drawing {
        Drawing::Dxf(d) => dxf::list(d, src.tol)?
            .into_iter()
            .map(|(n, layers, found)| Listed {
                outline: classify(found, &format!("{name}, piece {:?},", n.block), "piece")
                    .map(Outline::moved_to_origin)
                    .map_err(|b| b.message),
                name: n.block,
                label: n.label,
                layers,
            })
            .collect(),
        Drawing::Svg(_) => {
            let ids = src.found(None, None)?.names;
            ids.into_iter()
                .map(|id| Listed {
                    outline: src
                        .found(Some(&id), None)
                        .and_then(|f| classify(f, &format!("{name}, element {id:?},"), "id"))
                        .map(Outline::moved_to_origin)
                        .map_err(|b| b.message),
                    name: id,
                    label: None,
                    layers: Vec::new(),
                })
                .collect()
        }
    })
}
