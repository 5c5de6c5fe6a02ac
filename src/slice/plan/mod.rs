//! The typed plan between the toolpaths and the G-code: per layer, the
//! paths in print order, each with how the nozzle travels to it (a plain
//! move, or retracted and hopped) and its speed; the pauses for the
//! fabric and how far each raises the layers after it.
//!
//! [`plan`] makes it from a mesh; [`super::gcode::write`] only turns it
//! into text. The layer views, the estimates and the fidelity report read
//! the plan, never the G-code. By concept:
//!
//! - this file: the plan's types, and [`plan`] over the whole mesh;
//! - `planning`: the first stages ([`start`]) and the layers laid a batch
//!   at a time ([`Planning`]);
//! - `lay`: a layer's ordered paths as steps, with travels and speeds;
//! - `limits`: the model fits the printer, and the work one slice may do;
//! - `objects`: the tiles as objects a host may skip, and which object
//!   each path belongs to;
//! - `order`: the order paths print in, object by object and island by
//!   island, nearest first;
//! - `copies`: an island's walk kept and repeated on its moved copies
//!   entered from the same place;
//! - `seam`: where each loop starts;
//! - `travel`: how the nozzle gets from one path to the next (straight,
//!   around inside an island, retracted, hopped);
//! - `pauses`: after which layers the print pauses for the fabric.
//!
//! The spatial grids the ordering and the travels look up are
//! [`crate::geom::grid`]'s.

mod copies;
mod lay;
mod limits;
mod objects;
mod order;
mod pauses;
mod planning;
mod seam;
mod travel;

use glam::DVec2;

use lay::Regioned;
pub use limits::MAX_BEAD_MM;
pub use objects::{Labelled, Object, objects};
pub use planning::{Head, Planning, start, start_cut};
pub use travel::Travel;

use super::Settings;
use super::toolpath::Path;
use crate::error::Problem;
use crate::geom::poly::Polygon;
use crate::mesh::Mesh;
use crate::profile::{Material, Printer};

/// One path of a layer, in print order.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// In model coordinates (add [`Plan::offset`] for the bed's).
    pub path: Path,
    /// How the nozzle travels to its start (see the `travel` module).
    pub travel: Travel,
    /// Print speed, mm/s, after the volumetric cap.
    pub speed: f64,
    /// The labelled object ([`Plan::objects`]) the path belongs to, if any.
    pub object: Option<u32>,
}

/// A layer as it prints.
#[derive(Clone, Debug)]
pub struct PlannedLayer {
    /// Nozzle height of the layer as printed, mm: its top in the model,
    /// raised by the fabric of every pause before it.
    pub z: f64,
    pub height: f64,
    /// The layer's region in model coordinates, µm.
    pub region: std::sync::Arc<Vec<Polygon>>,
    pub steps: Vec<Step>,
    /// The flow multiplier of its beads: the material's, times its fabric
    /// flow on the first layer onto the fabric.
    pub flow: f64,
    /// The first layer printed onto the fabric.
    pub on_fabric: bool,
    /// Area too thin for the narrowest bead, left out, mm².
    pub left_out: f64,
    /// Gap-fill strands dropped as too small to print.
    pub specks: super::toolpath::Specks,
}

/// How a plan's travels go, counted ([`Plan::travels`]): one per path.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Travels {
    pub count: usize,
    pub detours: usize,
    pub retracted: usize,
    pub hopped: usize,
}

impl Travels {
    /// Count one more travel.
    pub fn add(&mut self, tr: &Travel) {
        self.count += 1;
        self.detours += usize::from(!tr.via.is_empty());
        self.retracted += usize::from(tr.retract);
        self.hopped += usize::from(tr.hop);
    }

    /// Count another set of travels.
    pub fn merge(&mut self, o: &Travels) {
        self.count += o.count;
        self.detours += o.detours;
        self.retracted += o.retracted;
        self.hopped += o.hopped;
    }
}

/// A pause for the fabric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pause {
    /// The layer after which the print pauses.
    pub after_layer: usize,
    /// The pause height asked for (adhesion height or a `pause_at`), mm.
    pub height: f64,
    /// How much the layers after it are raised, mm (the fabric thickness).
    pub fabric_offset: f64,
}

/// Everything the G-code writer needs besides the profiles.
#[derive(Clone, Debug)]
pub struct Plan {
    pub layers: Vec<PlannedLayer>,
    pub pauses: Vec<Pause>,
    /// Where the model is moved to sit centred on the bed, mm.
    pub offset: DVec2,
    /// Pictures of the print from above, at the printer's thumbnail
    /// sizes: width, height and PNG bytes.
    pub thumbnails: Vec<(u32, u32, Vec<u8>)>,
    /// The objects a host may skip one by one (Klipper's exclude_object):
    /// one per tile, when the printer labels objects.
    pub objects: Vec<Object>,
    /// How far the paths were simplified, and which gap fill was dropped.
    pub resolution: super::simplify::Resolution,
}

/// What the G-code writer needs of a print besides its layers, all known
/// before the first layer is laid: so the G-code can be written a layer
/// at a time, as the layers are planned.
#[derive(Clone, Copy, Debug)]
pub struct Frame<'a> {
    /// How many layers the print has.
    pub layers: usize,
    /// The nozzle height of the last layer as printed, mm.
    pub top: f64,
    pub pauses: &'a [Pause],
    /// Where the model is moved to sit centred on the bed, mm.
    pub offset: DVec2,
    pub thumbnails: &'a [(u32, u32, Vec<u8>)],
    pub objects: &'a [Object],
}

impl Plan {
    /// The print-wide parts of the plan, for the writer.
    pub fn frame(&self) -> Frame<'_> {
        Frame {
            layers: self.layers.len(),
            top: self.layers.last().map_or(0.0, |l| l.z),
            pauses: &self.pauses,
            offset: self.offset,
            thumbnails: &self.thumbnails,
            objects: &self.objects,
        }
    }

    /// The layers' paths on the bed, as the layer views draw them.
    pub fn toolpaths(&self) -> super::read::Toolpaths {
        let layers = self
            .layers
            .iter()
            .enumerate()
            .map(|(i, l)| super::read::LayerPaths {
                index: i,
                z: l.z,
                paths: l
                    .steps
                    .iter()
                    .map(|s| s.path.pts.iter().map(|p| *p + self.offset).collect())
                    .collect(),
                widths: l.steps.iter().map(|s| s.path.widths.clone()).collect(),
                extruded: l.steps.iter().map(|s| polyline_length(&s.path.pts)).sum(),
            })
            .collect();
        super::read::Toolpaths {
            layers,
            pauses_after: self.pauses.iter().map(|p| p.after_layer).collect(),
            text_lines: Vec::new(),
        }
    }

    /// Area left out as too thin for any bead, mm², over all layers.
    pub fn left_out(&self) -> f64 {
        self.layers.iter().map(|l| l.left_out).sum()
    }

    /// The travels of every layer: how many, how many go around inside
    /// an island, retract and hop.
    pub fn travels(&self) -> Travels {
        let mut t = Travels::default();
        for step in self.layers.iter().flat_map(|l| &l.steps) {
            t.add(&step.travel);
        }
        t
    }

    /// Gap-fill specks dropped, over all layers.
    pub fn specks(&self) -> super::toolpath::Specks {
        let mut s = super::toolpath::Specks::default();
        for l in &self.layers {
            s.add(l.specks);
        }
        s
    }
}

pub(super) fn polyline_length(p: &[DVec2]) -> f64 {
    p.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// Where the nozzle is after printing `paths` from `cur` (bed
/// coordinates): moves shorter than a nanometre-scale threshold do not
/// move it, as in [`lay`]'s steps.
///
/// That is the last point, unless it is that close to where the nozzle
/// was before it; and where the nozzle was is within the threshold of
/// the point before the last, so a last step of three thresholds or more
/// ends at the last point (three, for the rounding of the distances),
/// without a walk over every point before it.
pub(super) fn end_of(paths: &[Path], mut cur: DVec2, offset: DVec2) -> DVec2 {
    use crate::geom::tol::NO_LENGTH_MM;
    let mut back = paths.iter().rev().flat_map(|p| p.pts.iter().rev());
    if let (Some(last), Some(before)) = (back.next(), back.next()) {
        let (last, before) = (*last + offset, *before + offset);
        if last.distance(before) >= 3.0 * NO_LENGTH_MM {
            return last;
        }
    }
    for q in paths.iter().flat_map(|p| p.pts.iter()) {
        let q = *q + offset;
        if q.distance(cur) >= NO_LENGTH_MM {
            cur = q;
        }
    }
    cur
}

/// Plan the print of `mesh`: check it fits the printer, cut the layers,
/// place the pauses, lay and order the paths. `tick(done, total)` counts
/// layers as their paths are made.
pub fn plan(
    mesh: &Mesh,
    s: &Settings,
    m: &Material,
    p: &Printer,
    tick: &(dyn Fn(usize, usize) + Sync),
) -> Result<Plan, Problem> {
    plan_labelled(mesh, &[], s, m, p, tick)
}

/// [`plan`], with each of `tiles` (a tile's polygons, in the mesh's
/// coordinates) an object of its own when the printer labels objects
/// ([`Printer::labels_objects`]): a layer's paths are then printed a tile
/// at a time, each tile's marked. The layers are laid by [`start`]'s
/// [`Planning`], a batch at a time, and kept.
pub fn plan_labelled(
    mesh: &Mesh,
    tiles: &[Labelled],
    s: &Settings,
    m: &Material,
    p: &Printer,
    tick: &(dyn Fn(usize, usize) + Sync),
) -> Result<Plan, Problem> {
    let (head, mut planning) = start(mesh, tiles, s, m, p)?;
    let mut layers = Vec::with_capacity(head.layers);
    while let Some(batch) = planning.next_batch(tick) {
        layers.extend(batch);
    }
    Ok(head.into_plan(layers))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::tol::NO_LENGTH_MM;
    use crate::slice::toolpath::Role;

    /// Where the nozzle ends, point by point: the rule `end_of` keeps.
    fn walked(paths: &[Path], mut cur: DVec2, offset: DVec2) -> DVec2 {
        for q in paths.iter().flat_map(|p| p.pts.iter()) {
            let q = *q + offset;
            if q.distance(cur) >= NO_LENGTH_MM {
                cur = q;
            }
        }
        cur
    }

    #[test]
    fn the_nozzle_ends_where_a_walk_over_every_point_ends() {
        // steps of every size about the threshold, the last ones most of
        // all: a path that ends in steps under a nanometre ends where the
        // last longer step did, which the last point alone cannot tell
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let steps = [0.0, 0.3, 0.9, 1.0, 1.1, 2.0, 2.9, 3.0, 3.1, 5.0, 1e6];
        for case in 0..2000 {
            let n = 1 + (next() * 4.0) as usize;
            let mut q = DVec2::new(100.0 * next(), 100.0 * next());
            let mut pts = Vec::new();
            for _ in 0..n {
                let k = steps[(next() * steps.len() as f64) as usize];
                let a = next() * std::f64::consts::TAU;
                q += DVec2::from_angle(a) * k * NO_LENGTH_MM;
                pts.push(q);
            }
            let cut = (next() * pts.len() as f64) as usize;
            let paths = [
                Path::uniform(Role::GapFill, pts[..cut].to_vec(), 0.3, false),
                Path::uniform(Role::GapFill, pts[cut..].to_vec(), 0.3, false),
            ];
            let cur = pts[0] + DVec2::new(next(), 0.0) * 2.0 * NO_LENGTH_MM;
            let offset = DVec2::new(250.0, 250.0);
            assert_eq!(
                end_of(&paths, cur, offset),
                walked(&paths, cur, offset),
                "case {case}"
            );
        }
        assert_eq!(end_of(&[], DVec2::ONE, DVec2::ZERO), DVec2::ONE);
    }
}
