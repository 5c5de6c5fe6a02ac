//! The stages after the design, run in order on a loaded pattern with
//! every problem located in the pattern's source: the relief mesh and the
//! SCAD program that rebuilds it.

use crate::design::Built;
use crate::error::Result;
use crate::pattern::load::Loaded;

/// The relief mesh of a built layout.
pub fn mesh(l: &Loaded, b: &Built) -> Result<crate::mesh::Mesh> {
    use crate::error::{Key, Problem};
    let located = |e: Problem| l.source.error(&[e], Some(&l.pattern));
    let m = crate::relief::build(&b.layout, &l.pattern.relief).map_err(located)?;
    if m.triangles.is_empty() {
        // the layout has tiles (see build_pattern): the relief made nothing
        let e = Problem::new(
            vec![Key::Field("relief".into())],
            "the relief makes no solid from the layout",
        )
        .help("a relief height above 0, and walls or a roof thick enough to print");
        return Err(located(e));
    }
    Ok(m)
}

/// Whether a layout's garment pieces, laid side by side, fit the bed of
/// `printer`: when they do not, by how much and which piece, at
/// `tiling.fabric.pieces`.
pub fn pieces_fit(l: &Loaded, b: &Built, printer: &crate::profile::Printer) -> Result<()> {
    use crate::error::{Key, Problem};
    match printer.pieces_misfit(&b.layout.piece_bounds()) {
        None => Ok(()),
        Some(why) => {
            let e = Problem::new(
                vec![
                    Key::Field("tiling".into()),
                    Key::Field("fabric".into()),
                    Key::Field("pieces".into()),
                ],
                why,
            )
            .help("print fewer pieces at a time, lay them closer (`spacing`), or a printer with a larger bed (print.printer)");
            Err(l.source.error(&[e], Some(&l.pattern)))
        }
    }
}

/// The limits a loaded pattern is checked against ([`crate::check::Limits::at`]),
/// a bad printer or material located in its file.
pub fn limits(l: &Loaded, layer: Option<f64>) -> Result<crate::check::Limits> {
    crate::check::Limits::at(&l.pattern, layer).map_err(|e| l.source.error(&[e], Some(&l.pattern)))
}

/// The relief mesh of a built design and its printability report, with
/// `layer` mm for the height check in place of the default.
pub fn checked(
    l: &Loaded,
    b: &Built,
    layer: Option<f64>,
) -> Result<(crate::mesh::Mesh, crate::check::Report)> {
    // the limits first: a bad printer or material is named before any work
    let limits = limits(l, layer)?;
    let m = mesh(l, b)?;
    let r = crate::check::check(&l.pattern, b, Some(&m), &limits);
    Ok((m, r))
}

/// The OpenSCAD program that rebuilds a built design from its rules (see
/// [`crate::export::scad`]), for a design whose relief has been built already (so
/// its relief settings are known to be valid).
pub fn scad(l: &Loaded, b: &Built) -> Result<String> {
    let name = l.pattern.name.as_deref().unwrap_or(&l.source.file);
    crate::export::scad::export(&l.pattern, b, name)
        .map_err(|e| l.source.error(&[e], Some(&l.pattern)))
}

/// The relief of a built design as a 3MF package (see
/// [`crate::export::threemf`]), with a pause at the adhesion height and at
/// every `pause_at`, each of which must lie within the model's height.
pub fn threemf(l: &Loaded, b: &Built, m: &crate::mesh::Mesh) -> Result<Vec<u8>> {
    use crate::error::{Error, Key, Problem};
    use crate::export::threemf::{About, Pause, package};
    use crate::pattern::validate::num;
    let pr = &l.pattern.print;
    let top = m.bbox().1.z;
    let heights = crate::slice::ordered_pauses(pr.adhesion_height, &pr.pause_at);
    let n = heights.len();
    let mut pauses = Vec::with_capacity(n);
    for (i, &(h, key)) in heights.iter().enumerate() {
        if !(h > 0.0 && h < top) {
            let e = Problem::new(
                vec![Key::Field("print".into()), Key::Field(key.into())],
                format!(
                    "a pause at {} mm is not within the model's height (0 to {} mm): nothing would print onto the fabric",
                    num(h),
                    num((top * 1e3).round() / 1e3)
                ),
            )
            .help(format!("a height above 0 and below {:.2} mm", top));
            return Err(l.source.error(&[e], Some(&l.pattern)));
        }
        let fabric = if n == 1 {
            "the fabric".to_string()
        } else {
            format!("fabric {} of {n}", i + 1)
        };
        pauses.push(Pause {
            height: h,
            message: format!(
                "Lay {fabric} ({} mm), then resume",
                num(crate::slice::fabric_thickness(pr))
            ),
        });
    }
    let title = l
        .pattern
        .name
        .clone()
        .unwrap_or_else(|| l.source.file.clone());
    let about = About {
        title,
        metadata: vec![
            ("tessera:tiles".into(), b.layout.tiles.len().to_string()),
            ("tessera:adhesion_height_mm".into(), num(pr.adhesion_height)),
            (
                "tessera:fabric_thickness_mm".into(),
                num(crate::slice::fabric_thickness(pr)),
            ),
            (
                "tessera:pause_heights_mm".into(),
                heights
                    .iter()
                    .map(|h| num(h.0))
                    .collect::<Vec<_>>()
                    .join(" "),
            ),
        ],
        pauses,
    };
    package(m, &about).map_err(|e| Error::Internal(format!("cannot write the 3MF package: {e}")))
}
