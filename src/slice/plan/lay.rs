//! A layer's ordered paths as steps: each path's speed and the travel to
//! it, and the regions' parts and outlines made ready once for the layers
//! that share them.

use std::sync::Arc;

use glam::DVec2;

use super::order::Ordered;
use super::{Object, PlannedLayer, Step, Travel, end_of, objects, polyline_length, travel};
use crate::geom::poly::Polygon;
use crate::profile::Material;
use crate::slice::flow::Flow;
use crate::slice::toolpath::{Path, Role};
use crate::slice::{Layer, Settings};

/// The slowest a path's moves per second may make it, mm/s: a path of a
/// few micrometres' moves still prints.
const MIN_STREAMED_SPEED: f64 = 5.0;

/// What every layer's travels and speeds are worked out from.
pub(super) struct Lay<'a> {
    pub(super) sliced: &'a [Layer],
    pub(super) offset: DVec2,
    pub(super) s: &'a Settings,
    pub(super) m: &'a Material,
    /// The batch's first layer, and each of its layers' region made
    /// ready.
    pub(super) from: usize,
    pub(super) regioned: &'a [Arc<Regioned>],
}

/// What planning a layer needs of its region besides the region itself,
/// made once for the layers that share it: the object each part belongs
/// to, the parts ready to place paths in, and the outlines its travels
/// keep inside.
pub(super) struct Regioned {
    /// The region these were made of.
    pub region: Arc<Vec<Polygon>>,
    /// Each part's object ([`objects::part_objects`]), of `objects`.
    pub owner: Vec<Option<u32>>,
    pub objects: usize,
    pub parts: objects::Parts,
    outlines: travel::Outlines,
    /// The islands of each run's shell paths in this region, by the
    /// run's first layer ([`Regioned::shell_islands`]).
    shell_islands: std::sync::Mutex<Vec<(usize, ShellIslands)>>,
}

/// The islands of a shell's paths, worked out once.
pub(super) type ShellIslands = Arc<std::sync::OnceLock<Vec<Option<usize>>>>;

impl Regioned {
    pub(super) fn new(region: &Arc<Vec<Polygon>>, objects: &[Object]) -> Regioned {
        Regioned {
            owner: objects::part_objects(objects, region),
            objects: objects.len(),
            parts: objects::Parts::new(region),
            outlines: travel::Outlines::new(region, TRAVEL_CELL),
            region: region.clone(),
            shell_islands: std::sync::Mutex::new(Vec::new()),
        }
    }

    /// The island of each of `shell`'s paths, the shell of the run that
    /// starts at layer `run`: every layer of the run starts its paths
    /// with the shell's, and a run of layers that share their region
    /// ([`ready`]) looks them up once, not once a layer (a layer of a
    /// garment panel has 10⁵ of them).
    pub(super) fn shell_islands(&self, run: usize, shell: &[Path]) -> ShellIslands {
        let once = {
            let mut known = self
                .shell_islands
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            match known.iter().find(|(r, _)| *r == run) {
                Some((_, o)) => o.clone(),
                None => {
                    let o = ShellIslands::default();
                    known.push((run, o.clone()));
                    o
                }
            }
        };
        once.get_or_init(|| self.parts.islands(shell, &self.region));
        once
    }
}

/// Each of `layers`' regions made ready, once for the layers that share
/// one (every layer of a prism), in parallel; `kept`, the last batch's,
/// serves the layers whose region it was made of.
pub(super) fn ready(
    layers: &[Layer],
    kept: Option<Arc<Regioned>>,
    objects: &[Object],
) -> Vec<Arc<Regioned>> {
    use rayon::prelude::*;
    let mut made: Vec<Arc<Regioned>> = kept.into_iter().collect();
    let mut fresh: Vec<&Arc<Vec<Polygon>>> = Vec::new();
    for l in layers {
        if !made.iter().any(|k| Arc::ptr_eq(&k.region, &l.region))
            && !fresh.iter().any(|r| Arc::ptr_eq(r, &l.region))
        {
            fresh.push(&l.region);
        }
    }
    made.par_extend(
        fresh
            .par_iter()
            .map(|r| Arc::new(Regioned::new(r, objects))),
    );
    layers
        .iter()
        .map(|l| {
            made.iter()
                .find(|k| Arc::ptr_eq(&k.region, &l.region))
                .expect("every region of the layers is made ready")
                .clone()
        })
        .collect()
}

/// The cell of the travels' grid of outlines, mm.
const TRAVEL_CELL: f64 = 2.0;

/// Layer `i`'s ordered paths as it prints from `start` (bed coordinates),
/// at nozzle height `z`: each path's travel and speed.
pub(super) fn lay(
    ctx: &Lay,
    i: usize,
    ordered: Ordered,
    start: DVec2,
    on_fabric: bool,
    z: f64,
    unprinted: crate::slice::paths::Unprinted,
) -> PlannedLayer {
    let (layer, m) = (&ctx.sliced[i], ctx.m);
    let flow = m.flow * if on_fabric { m.fabric_layer_flow } else { 1.0 };
    let speed_of = |path: &Path| {
        let w = path.widths.iter().copied().fold(0.0, f64::max);
        let bead = Flow {
            width: w,
            height: layer.height,
        };
        let cap = m.max_volumetric_speed / (bead.area() * flow);
        // no faster than the planner takes its moves: a path of short
        // moves (a tight curve) slows to `max_moves_per_second` of them
        let moves = (path.pts.len() - 1).max(1) as f64;
        let streamed = polyline_length(&path.pts) / moves * ctx.s.max_moves_per_second;
        let cap = cap.min(streamed.max(MIN_STREAMED_SPEED));
        if on_fabric {
            m.fabric_layer_speed
        } else if i == 0 {
            m.first_layer_speed
        } else if path.role != Role::Sparse {
            // gap fill is the thin part of the walls, and skins are solid:
            // laid as walls are, slower than sparse infill (PrusaSlicer's
            // solid infill is slower than its infill too)
            m.perimeter_speed
        } else {
            m.infill_speed
        }
        .min(cap)
    };
    PlannedLayer {
        z,
        height: layer.height,
        region: layer.region.clone(),
        steps: steps(
            ordered,
            start,
            ctx.offset,
            &layer.region,
            &ctx.regioned[i - ctx.from].outlines,
            ctx.s,
            speed_of,
        ),
        flow,
        on_fabric,
        left_out: unprinted.left_out,
        specks: unprinted.specks,
    }
}

/// A layer's ordered paths as steps from `cur` (bed coordinates): each
/// with its speed and its travel ([`travel::Outlines::travel`]): inside
/// an island straight or around inside it, out of one retracted, and
/// hopped only over printed beads.
///
/// The first path of each labelled object always retracts and hops: the
/// host may skip the object before it, and the nozzle then comes from
/// further off.
fn steps(
    ordered: Ordered,
    mut cur: DVec2,
    offset: DVec2,
    region: &[Polygon],
    outlines: &travel::Outlines,
    s: &Settings,
    speed_of: impl Fn(&Path) -> f64 + Sync,
) -> Vec<Step> {
    use rayon::prelude::*;
    let Ordered {
        paths,
        objects: labels,
        islands,
    } = ordered;
    // the nozzle starts the layer in the island under it, if any
    let here = crate::units::IPoint::from_mm(cur - offset);
    let under = region
        .iter()
        .position(|p| p.bbox().contains_point(cur - offset) && p.contains(here));
    // where the nozzle comes from to each path, and from which island
    // and object: known once the order is, so the travels are worked out
    // side by side
    let mut before = Vec::with_capacity(paths.len());
    let (mut last, mut from) = (None, under);
    for (path, (&object, &island)) in paths.iter().zip(labels.iter().zip(&islands)) {
        before.push((cur, last, from));
        cur = end_of(std::slice::from_ref(path), cur, offset);
        (last, from) = (object, island);
    }
    paths
        .into_par_iter()
        .zip(labels)
        .zip(islands)
        .zip(before)
        .map(|(((path, object), island), (cur, last, from))| {
            let speed = speed_of(&path);
            let start = path.pts[0] + offset;
            let d = cur.distance(start);
            let entering = object.is_some() && object != last;
            let travel = if d < crate::geom::tol::NO_LENGTH_MM {
                Travel::default()
            } else if entering {
                Travel {
                    via: Vec::new(),
                    retract: true,
                    hop: true,
                }
            } else {
                outlines.travel(
                    cur - offset,
                    start - offset,
                    from,
                    island,
                    s.width,
                    s.max_detour,
                )
            };
            Step {
                path,
                travel,
                speed,
                object,
            }
        })
        .collect()
}
