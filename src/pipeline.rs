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
