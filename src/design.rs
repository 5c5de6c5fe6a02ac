//! The design: the rule stack evaluated (grammar), painted (paint) and
//! tiled (tiling) into one value, [`Built`], with every problem located in
//! the pattern's source; and the staged rebuild an edit uses, which redoes
//! only the stages the edit reached.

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
    let mut region =
        paint::motif_region(&motif, p.quality.tolerance).map_err(|w| too_much(p, &w))?;
    if let Some(l) = paint::mend::Limits::of(p) {
        (region.polygons, region.mended) = paint::mend::mend(&region.polygons, &l);
        region.bbox = crate::geom::poly::polygons_bbox(&region.polygons);
    }
    let layout = tiled(p, &region)?;
    Ok(Built {
        motif,
        region,
        layout,
    })
}

/// The motif tiled over the fabric; a layout with nothing in it is never
/// a design to show, check or print.
fn tiled(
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

/// The first stage an edit reaches, so the stages before it are reused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Stage {
    /// The rule stack, the primitive, labels or tolerance: everything.
    Grammar,
    /// Only the tiling: the motif is reused.
    Tiling,
    /// Nothing 2-D (relief or print settings): the layout is reused.
    None,
}

/// Which stage an edit from `old` to `new` reaches.
pub fn stage_of(old: &crate::pattern::Pattern, new: &crate::pattern::Pattern) -> Stage {
    if old.primitive != new.primitive
        || old.rules != new.rules
        || old.labels != new.labels
        || old.quality != new.quality
        || old.paint != new.paint
        || (paint::mend::Limits::of(old) != paint::mend::Limits::of(new))
    {
        Stage::Grammar
    } else if old.tiling != new.tiling {
        Stage::Tiling
    } else {
        Stage::None
    }
}

/// Build `new` after an edit from `old`, whose build is `prev`, redoing
/// only the stages the edit reached. Problems are unlocated (the editor
/// has no file text for the edited pattern).
pub fn rebuild(
    old: &crate::pattern::Pattern,
    new: &crate::pattern::Pattern,
    prev: &std::sync::Arc<Built>,
) -> std::result::Result<(std::sync::Arc<Built>, Stage), crate::error::Problem> {
    let stage = stage_of(old, new);
    let built = match stage {
        Stage::None => return Ok((prev.clone(), stage)),
        Stage::Tiling => Built {
            motif: prev.motif.clone(),
            region: prev.region.clone(),
            layout: tiled(new, &prev.region)?,
        },
        Stage::Grammar => build_pattern(new)?,
    };
    Ok((std::sync::Arc::new(built), stage))
}
