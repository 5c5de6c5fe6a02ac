//! Printability (stage 4, section 2.5 of the paper): the laid-out geometry
//! checked against the three FDM limits and a few more.
//!
//! - **thickness** t: the parts of the printed area that a disc of
//!   diameter t cannot reach, found by a morphological opening (erode by
//!   t/2, grow back, take what is missing) with clipper2 offsets. Missing
//!   bits shorter than t are the tips of ordinary corners, which the radius
//!   check covers, and are not reported. The measured value is twice the
//!   largest distance from the thin part to the outline (the width there).
//! - **gap** g: islands closer than g (exact closest points between their
//!   outlines, inside a tile and across tile seams), and holes whose empty
//!   space is narrower than g (the opening of the hole).
//! - **radius** r: along every outline, the radius of the arc that turns as
//!   much as the outline does over a window of r/2 around each vertex.
//!   Arcs, fillets and flattened Béziers read as their radius; a sharp
//!   corner of turn θ reads as r / 2θ. Each run below r is one violation
//!   (within 3 % of r counts as meeting it: see [`RADIUS_SLACK`]).
//! - **bed**: the relief's footprint against the printer's bed.
//! - **island**: pieces smaller than the minimum island area do not anchor
//!   in the fabric.
//! - **height**: a relief lower than two layers.
//! - **overhang**: a loft that widens upwards (top_scale > 1) leans out by
//!   more than the material allows.
//! - **flex** (with `[print] max_stiffness`): the print stiffens the fabric
//!   more than that, times bare fabric, in its stiffest direction.
//!
//! The report is a plain value: the CLI prints it, `preview --violations`
//! marks it, and the editor can draw it the same way.

//!
//! One file per check: [`thickness`], [`gap`], [`radius`], [`island`],
//! [`height`], [`overhang`], [`flex`] and [`bed`]; [`tiles`] runs the checks that
//! look at one tile's geometry once per distinct tile.

use glam::DVec2;
use serde::Serialize;

use crate::design::Built;
use crate::error::{Key, Problem};
use crate::geom::poly::Polygon;
use crate::mesh::Mesh;
use crate::pattern::{PaintMode, Pattern};

pub mod bed;
pub mod fix;
pub mod flex;
pub mod gap;
pub mod height;
pub mod island;
pub mod overhang;
pub mod radius;
mod report;
pub mod thickness;
pub mod tiles;

pub use radius::{RADIUS_SLACK, tight_bends};
pub use report::Report;
pub use thickness::narrow_parts;

/// Layer height used when the pattern does not say, mm.
pub const DEFAULT_LAYER: f64 = 0.2;
pub use crate::pattern::sections::DEFAULT_ISLAND;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    Thickness,
    Gap,
    Radius,
    Bed,
    Island,
    Height,
    Overhang,
    /// The print stiffens the fabric past `max_stiffness`.
    Flex,
}

impl Kind {
    pub const ALL: [Kind; 8] = [
        Kind::Thickness,
        Kind::Gap,
        Kind::Radius,
        Kind::Bed,
        Kind::Island,
        Kind::Height,
        Kind::Overhang,
        Kind::Flex,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Kind::Thickness => "thickness",
            Kind::Gap => "gap",
            Kind::Radius => "radius",
            Kind::Bed => "bed",
            Kind::Island => "island",
            Kind::Height => "height",
            Kind::Overhang => "overhang",
            Kind::Flex => "flex",
        }
    }
}

/// One place where the design breaks a limit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Violation {
    pub kind: Kind,
    pub measured: f64,
    pub limit: f64,
    /// "mm", "mm²" or "°".
    pub unit: &'static str,
    /// Where, in mm on the fabric.
    pub at: [f64; 2],
    /// The tile it lies in (index into the layout's tiles), if any.
    pub tile: Option<usize>,
    pub message: String,
    pub fix: String,
}

impl Violation {
    /// A violation at `at` (mm), its tile not yet known.
    pub fn new(
        kind: Kind,
        (measured, limit, unit): (f64, f64, &'static str),
        at: DVec2,
        message: String,
        fix: String,
    ) -> Violation {
        Violation {
            kind,
            measured,
            limit,
            unit,
            at: [at.x, at.y],
            tile: None,
            message,
            fix,
        }
    }
}

/// The limits a design is checked against.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Limits {
    pub min_thickness: f64,
    pub min_gap: f64,
    pub min_radius: f64,
    pub min_island_area: f64,
    pub printer: String,
    pub bed: [f64; 2],
    pub material: String,
    pub max_overhang: f64,
    pub layer_height: f64,
    /// The most the print may stiffen the fabric, times bare fabric
    /// (`[print] max_stiffness`); none checks nothing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_stiffness: Option<f64>,
}

impl Limits {
    /// [`Limits::of`], with `layer` mm for the height check in place of
    /// the default.
    pub fn at(p: &Pattern, layer: Option<f64>) -> Result<Limits, Problem> {
        let mut limits = Limits::of(p)?;
        if let Some(h) = layer {
            limits.layer_height = h;
        }
        Ok(limits)
    }

    /// The pattern's `print` section, with the paper's values as defaults
    /// and the material's and printer's where they matter.
    pub fn of(p: &Pattern) -> Result<Limits, Problem> {
        let pr = &p.print;
        let key = |k: &str| vec![Key::Field("print".into()), Key::Field(k.into())];
        let printer = pr
            .printer
            .as_deref()
            .unwrap_or(crate::profile::DEFAULT_PRINTER);
        // the profiles (embedded, and the user's) give the bed and the
        // overhang limit: any printer or material slice takes
        let profiles = crate::profile::Profiles::cached();
        let bed = profiles
            .printer(printer, "")
            .map(|x| x.bed)
            .map_err(|e| unknown(key("printer"), e))?;
        let material = pr
            .material
            .as_deref()
            .unwrap_or(crate::profile::DEFAULT_MATERIAL);
        let m = profiles
            .material(material, "")
            .map_err(|e| unknown(key("material"), e))?;
        let max_overhang = m.max_overhang;
        // the stiffening is estimated against a fabric, with a modulus
        if pr.max_stiffness.is_some() {
            if let Some(f) = pr.fabric.as_deref() {
                profiles
                    .fabric(f, "")
                    .map_err(|e| unknown(key("fabric"), e))?;
            }
            if m.modulus.is_none() {
                return Err(Problem::new(
                    key("max_stiffness"),
                    format!("the material {material} has no modulus, so the stiffening cannot be estimated"),
                )
                .help("give its profile `modulus = <MPa>` (PLA about 3500), or leave max_stiffness out"));
            }
        }
        Ok(Limits {
            min_thickness: pr.min_thickness,
            min_gap: pr.min_gap,
            min_radius: pr.min_radius,
            min_island_area: pr.min_island_area.unwrap_or(DEFAULT_ISLAND),
            printer: printer.into(),
            bed,
            material: material.into(),
            max_overhang,
            layer_height: DEFAULT_LAYER,
            max_stiffness: pr.max_stiffness,
        })
    }
}

/// A profile lookup's refusal as a problem at `key` (its message and
/// help, which name the profiles there are).
fn unknown(key: Vec<Key>, e: crate::error::Error) -> Problem {
    match e {
        crate::error::Error::Input(d) if !d.is_empty() => {
            let d = &d[0];
            let p = Problem::new(key, d.message.clone());
            match &d.help {
                Some(h) => p.help(h.clone()),
                None => p,
            }
        }
        other => Problem::new(key, other.to_string()),
    }
}

/// Check a built design against its pattern's limits ([`Limits::of`]),
/// with `layer` mm for the height check in place of the default.
pub fn against_pattern(
    p: &Pattern,
    b: &Built,
    mesh: Option<&Mesh>,
    layer: Option<f64>,
) -> Result<Report, Problem> {
    Ok(check(p, b, mesh, &Limits::at(p, layer)?))
}

/// Check a built design. `mesh` (its relief) gives the footprint for the
/// bed check; without it the layout's bounds are used.
pub fn check(p: &Pattern, b: &Built, mesh: Option<&Mesh>, limits: &Limits) -> Report {
    let region: Vec<Polygon> = b.layout.polygons().cloned().collect();
    let strokes = b
        .motif
        .shapes
        .iter()
        .filter(|s| s.paint.mode == PaintMode::Stroke)
        .map(|s| s.paint.width);
    // the narrowest stroke, if the motif has any, for the thickness fix
    let stroke = strokes.reduce(f64::min);
    // thickness, narrow holes, radius and islands, once per distinct tile
    let mut v = tiles::each_distinct(b, &region, |polys| {
        let mut found = thickness::check(polys, limits.min_thickness, stroke);
        found.extend(gap::holes(polys, limits.min_gap));
        found.extend(radius::check(polys, limits.min_radius));
        found.extend(island::check(polys, limits.min_island_area));
        found
    });
    // the checks of the whole layout, placed in their tiles
    let mut whole = gap::islands(&region, limits.min_gap, p.tiling.gap, |at| {
        tiles::tile_at(b, at)
    });
    // an aperiodic tiling of a set edge keeps its motifs apart by that
    // edge, not by the gap
    if let Some(e) = seam_edge(p, b, limits.min_gap) {
        for x in whole.iter_mut().filter(|x| x.message.contains("tile seam")) {
            x.fix = format!("lengthen the edge to {e} mm");
        }
    }
    whole.extend(height::check(p, b, limits.layer_height));
    whole.extend(overhang::check(p, b, limits.max_overhang));
    whole.extend(bed::check(p, &region, mesh, limits));
    if let Some(max) = limits.max_stiffness {
        whole.extend(flex::check(p, b, mesh, max));
    }
    for mut x in whole {
        x.tile = tiles::tile_at(b, DVec2::from(x.at));
        v.push(x);
    }
    v.sort_by(|a, b| {
        (a.kind as u8)
            .cmp(&(b.kind as u8))
            .then(a.measured.total_cmp(&b.measured))
    });
    Report {
        limits: limits.clone(),
        violations: v,
    }
}

/// A grown tiling of a set edge: the edge, to a tenth of a mm, that
/// keeps its motifs `min_gap` (or its own gap, if more) apart across the
/// seams, where that is longer than the edge set. None for the `tile`
/// primitive, which grows with its tile.
pub(crate) fn seam_edge(p: &Pattern, b: &Built, min_gap: f64) -> Option<f64> {
    let e = p.tiling.edge.filter(|_| p.tiling.kind.is_grown())?;
    if p.primitive.shape == crate::pattern::ShapeKind::Tile {
        return None;
    }
    let g = p.tiling.gap.max(min_gap);
    let fit = crate::tiling::fitted_edge(&p.tiling, &b.layout.motif, g).ok()?;
    let fit = (fit * 10.0 - crate::geom::tol::ON_STEP).ceil() / 10.0;
    (fit > e).then_some(fit)
}

/// Shapes the checks' tests are worked out on.
#[cfg(test)]
pub(crate) mod shapes {
    use glam::DVec2;

    use crate::geom::poly::{Polygon, ring_from_mm};

    /// A `w` × `h` mm rectangle with its lower left corner at (x, y).
    pub fn rect(x: f64, y: f64, w: f64, h: f64) -> Polygon {
        crate::geom::poly::rect_mm(x, y, w, h)
    }

    /// A circle of radius `r` about (0, 0) as an `n`-gon.
    pub fn circle(r: f64, n: usize) -> Polygon {
        let pts: Vec<DVec2> = (0..n)
            .map(|i| DVec2::from_angle(i as f64 / n as f64 * std::f64::consts::TAU) * r)
            .collect();
        Polygon {
            outer: ring_from_mm(&pts),
            holes: Vec::new(),
        }
    }

    /// The one-tile pattern of a plain `side` mm square (no fillet), filled,
    /// with the given relief lines appended to its TOML.
    pub fn square_design(side: f64, relief: &str) -> (crate::Pattern, crate::design::Built) {
        let text = format!(
            "name = \"square\"\nlabels = [\"unit\"]\n\n[primitive]\nshape = \"square\"\nsize = {side}\n\
             label = \"unit\"\npaint = \"fill\"\n\n[tiling]\ngap = 2.0\n\n[tiling.fabric]\nshape = \"rect\"\n\
             size = [{side}, {side}]\n\n[relief]\n{relief}\n"
        );
        let l = crate::pattern::load::parse("square.toml", &text).unwrap();
        let b = crate::design::build(&l).unwrap();
        (l.pattern, b)
    }
}
