//! The stages run in order on a loaded pattern, with every problem located
//! in the pattern's source.

use crate::error::Result;
use crate::grammar::{self, Motif};
use crate::paint::{self, MotifRegion};
use crate::pattern::load::Loaded;
use crate::tiling::{self, Layout};

/// The outputs of the 2-D stages.
#[derive(Clone, Debug)]
pub struct Built {
    pub motif: Motif,
    pub region: MotifRegion,
    pub layout: Layout,
}

/// Evaluate the rule stack, paint the motif and tile it.
pub fn build(l: &Loaded) -> Result<Built> {
    let p = &l.pattern;
    let motif = grammar::evaluate(p).map_err(|e| l.source.error(&[e], Some(p)))?;
    let region = paint::motif_region(&motif, p.quality.tolerance);
    let layout = tiling::tile(p, &region).map_err(|e| l.source.error(&[e], Some(p)))?;
    Ok(Built {
        motif,
        region,
        layout,
    })
}

/// The relief mesh of a built layout.
pub fn mesh(l: &Loaded, b: &Built) -> Result<crate::mesh::Mesh> {
    crate::relief::build(&b.layout, &l.pattern.relief)
        .map_err(|e| l.source.error(&[e], Some(&l.pattern)))
}

/// The OpenSCAD program that rebuilds a built design from its rules (see
/// [`crate::scad`]), for a design whose relief has been built already (so
/// its relief settings are known to be valid).
pub fn scad(l: &Loaded, b: &Built) -> Result<String> {
    let name = l.pattern.name.as_deref().unwrap_or(&l.source.file);
    crate::scad::export(&l.pattern, b, name).map_err(|e| l.source.error(&[e], Some(&l.pattern)))
}
