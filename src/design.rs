//! The design: the rule stack evaluated (grammar), painted (paint) and
//! tiled (tiling) into one value, [`Built`], with every problem located in
//! the pattern's source. Each of the three steps is a function of its own,
//! so that `pipeline::Session` redoes only those an edit reaches.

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
    build_pattern(&l.pattern).map_err(|e| l.source.error(&[e], Some(&l.pattern)))
}

/// [`build`] with the problem unlocated.
pub fn build_pattern(
    p: &crate::pattern::Pattern,
) -> std::result::Result<Built, crate::error::Problem> {
    let motif = grammar::evaluate(p)?;
    let region = painted(p, &motif)?;
    let layout = tiled(p, &region)?;
    Ok(Built {
        motif,
        region,
        layout,
    })
}

/// The motif painted into its region, and mended where `[paint] round`
/// asks.
pub fn painted(
    p: &crate::pattern::Pattern,
    motif: &Motif,
) -> std::result::Result<MotifRegion, crate::error::Problem> {
    let mut region =
        paint::motif_region(motif, p.quality.tolerance).map_err(|w| too_much(p, &w))?;
    if let Some(l) = paint::mend::Limits::of(p) {
        (region.polygons, region.mended) = paint::mend::mend(&region.polygons, &l);
        region.bbox = crate::geom::poly::polygons_bbox(&region.polygons);
    }
    Ok(region)
}

/// The motif tiled over the fabric; a layout with nothing in it is never
/// a design to show, check or print.
pub fn tiled(
    p: &crate::pattern::Pattern,
    region: &MotifRegion,
) -> std::result::Result<Layout, crate::error::Problem> {
    use crate::error::{Key, Problem};
    let layout = tiling::tile(p, region)?;
    if layout.polygons().next().is_some() {
        return Ok(layout);
    }
    let (lo, hi) = (region.bbox.min, region.bbox.max);
    Err(Problem::new(
        vec![Key::Field("tiling".into())],
        format!(
            "no tile lies on the fabric: the motif is {:.1} × {:.1} mm and {} tiles were placed",
            hi.x - lo.x,
            hi.y - lo.y,
            layout.tiles.len()
        ),
    )
    .help("a larger fabric, a smaller motif, or trim = \"clip\" to keep the tiles the edge cuts"))
}

/// A motif too costly to union, located at the last rule that ran (the
/// one that made the motif), or the primitive.
fn too_much(p: &crate::pattern::Pattern, w: &paint::TooMuchWork) -> crate::error::Problem {
    use crate::error::{Key, Problem};
    let at = match p.rules.iter().rposition(|r| r.enabled()) {
        Some(i) => vec![Key::Field("rules".into()), Key::Index(i)],
        None => vec![Key::Field("primitive".into())],
    };
    Problem::new(
        at,
        format!(
            "the motif's {} shapes ({} outline vertices) would take an estimated {} million steps to union, more than the limit of {} million",
            w.shapes,
            w.vertices,
            w.work / 1_000_000,
            paint::MAX_UNION_WORK / 1_000_000
        ),
    )
    .help("fewer or simpler shapes: a lower repeat count, fewer sides or segments, or a coarser quality tolerance")
}
