//! The typed plan between the toolpaths and the G-code: per layer, the
//! paths in print order, each with how the nozzle travels to it (a plain
//! move, or retracted and hopped) and its speed; the pauses for the
//! fabric and how far each raises the layers after it.
//!
//! [`plan`] makes it from a mesh; [`super::gcode::write`] only turns it
//! into text. The layer views, the estimates and the fidelity report read
//! the plan, never the G-code. By concept:
//!
//! - this file: the plan's types and the driver that lays each layer;
//! - `objects`: the tiles as objects a host may skip, and which object
//!   each path belongs to;
//! - `order`: the order paths print in, object by object and island by
//!   island, nearest first;
//! - `seam`: where each loop starts;
//! - `travel`: how the nozzle gets from one path to the next (straight,
//!   around inside an island, retracted, hopped);
//! - `pauses`: after which layers the print pauses for the fabric.
//!
//! The spatial grids the ordering and the travels look up are
//! [`crate::geom::grid`]'s.

mod objects;
mod order;
mod pauses;
mod seam;
mod travel;

use std::sync::Arc;

use glam::DVec2;

pub use objects::{Labelled, Object, objects};
use order::{Ordered, group, order_grouped};
use pauses::place_pauses;
pub use travel::Travel;

use super::flow::Flow;
use super::toolpath::{Path, Role};
use super::{Layer, Settings, layers};
use crate::error::{Key, Problem};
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

/// What is known of a plan before its layers are laid: all the G-code
/// writer needs besides them ([`Head::frame`]).
#[derive(Clone, Debug)]
pub struct Head {
    pub layers: usize,
    /// The nozzle height of the last layer as printed, mm.
    pub top: f64,
    pub pauses: Vec<Pause>,
    pub offset: DVec2,
    pub thumbnails: Vec<(u32, u32, Vec<u8>)>,
    pub objects: Vec<Object>,
    pub resolution: super::simplify::Resolution,
}

impl Head {
    /// The plan of these layers (all of them, in order).
    pub fn into_plan(self, layers: Vec<PlannedLayer>) -> Plan {
        Plan {
            layers,
            pauses: self.pauses,
            offset: self.offset,
            thumbnails: self.thumbnails,
            objects: self.objects,
            resolution: self.resolution,
        }
    }

    pub fn frame(&self) -> Frame<'_> {
        Frame {
            layers: self.layers,
            top: self.top,
            pauses: &self.pauses,
            offset: self.offset,
            thumbnails: &self.thumbnails,
            objects: &self.objects,
        }
    }
}

/// The first stages of a plan: the printer's limits, the work limit, the
/// layers' sections (beside the thumbnails) and the pauses. The layers'
/// paths come from the [`Planning`], a batch at a time.
pub fn start<'a>(
    mesh: &Mesh,
    tiles: &[Labelled],
    s: &'a Settings,
    m: &'a Material,
    p: &'a Printer,
) -> Result<(Head, Planning<'a>), Problem> {
    start_cut(mesh, None, tiles, s, m, p)
}

/// [`start`] with the mesh's layers cut already, when `cut` is given and
/// [fits](super::Cut::fits) `s` (it must have been cut from `mesh`); else
/// they are cut here. [`Planning::cut`] gives them back, to keep.
pub fn start_cut<'a>(
    mesh: &Mesh,
    cut: Option<&super::Cut>,
    tiles: &[Labelled],
    s: &'a Settings,
    m: &'a Material,
    p: &'a Printer,
) -> Result<(Head, Planning<'a>), Problem> {
    let objects = if p.labels_objects() {
        objects(tiles)
    } else {
        Vec::new()
    };
    within_printer(mesh, s, p)?;
    within_work(mesh, s)?;
    let (lo, hi) = mesh.bbox();
    let offset = DVec2::new(p.bed[0], p.bed[1]) * 0.5 - (lo.truncate() + hi.truncate()) * 0.5;
    let (sliced, thumbnails) = match cut.filter(|c| c.fits(s)) {
        Some(c) => (c.layers.clone(), thumbnails(mesh, p)),
        None => rayon::join(|| layers(mesh, s), || thumbnails(mesh, p)),
    };
    if sliced.is_empty() {
        return Err(Problem::field(
            "print",
            "printer",
            "the model has no layers",
            "slice a closed mesh with volume",
        ));
    }
    let pauses = place_pauses(&sliced, s)?;
    let n = sliced.len();
    let raised: f64 = pauses
        .iter()
        .filter(|x| x.after_layer + 1 < n)
        .map(|x| x.fabric_offset)
        .sum();
    let head = Head {
        layers: n,
        top: sliced[n - 1].z + raised,
        pauses: pauses.clone(),
        offset,
        thumbnails,
        objects: objects.clone(),
        resolution: s.resolution,
    };
    let first_of = super::paths::runs(&sliced);
    let firsts = (0..n).filter(|&i| first_of[i] == i).count();
    let planning = Planning {
        sliced,
        first_of,
        shell: None,
        regioned: None,
        pauses,
        objects,
        offset,
        cur: Cursor::default(),
        next: 0,
        points: 0,
        done: std::sync::atomic::AtomicUsize::new(0),
        total: firsts + n,
        s,
        m,
        p,
    };
    Ok((head, planning))
}

/// About how many path points a batch of layers may hold: some 25 MB of
/// plan, so that a garment panel's layers (a million points each) come
/// one at a time, and a swatch's all at once. Two batches are held, one
/// written while the next is laid; at 2.5 M points the 32 × 32 swirl's
/// peak was 100 MB higher, in no less time.
const BATCH_POINTS: usize = 1_000_000;

/// A plan's layers laid a batch at a time ([`Planning::next_batch`]),
/// each layer ordered from where the one before it ended: the same
/// layers, batch by batch, as all at once. Only a batch's paths are held,
/// and the shell of the run of layers the next batch starts in.
pub struct Planning<'a> {
    sliced: Vec<Layer>,
    /// Each layer's run's first layer ([`super::paths::runs`]).
    first_of: Vec<usize>,
    /// The shell of a run, by its first layer, kept while it goes on.
    shell: Option<(usize, super::toolpath::Shell)>,
    /// The last batch's last region, made ready ([`Regioned`]): the
    /// next batch's layers are likely to share it.
    regioned: Option<Arc<Regioned>>,
    pauses: Vec<Pause>,
    objects: Vec<Object>,
    offset: DVec2,
    cur: Cursor,
    /// The next layer to lay.
    next: usize,
    /// The path points of the layers laid so far.
    points: usize,
    /// Progress: shells and layers done, of `total`.
    done: std::sync::atomic::AtomicUsize,
    total: usize,
    s: &'a Settings,
    m: &'a Material,
    p: &'a Printer,
}

impl Planning<'_> {
    /// The layers as cut from the mesh, before any is planned: to keep,
    /// for a later slice of the same mesh at the same heights.
    pub fn cut(&self) -> super::Cut {
        super::Cut {
            layer_height: self.s.layer_height,
            first_layer_height: self.s.first_layer_height,
            layers: self.sliced.clone(),
        }
    }

    /// The next layers, laid, or `None` once every layer is. `tick(done,
    /// total)` counts the shells and layers as they are made.
    ///
    /// A batch is as many layers as the threads on the first one, then
    /// as many as make about `BATCH_POINTS` at the layers' mean so
    /// far. Its runs' shells are made in parallel, then its layers' paths,
    /// then each layer is ordered in turn and its travels and speeds
    /// worked out (`lay`) while the layers after it are ordered.
    pub fn next_batch(
        &mut self,
        tick: &(dyn Fn(usize, usize) + Sync),
    ) -> Option<Vec<PlannedLayer>> {
        use rayon::prelude::*;
        let n = self.sliced.len();
        if self.next >= n {
            return None;
        }
        let from = self.next;
        let count = match self.points.checked_div(from) {
            Some(mean) => (BATCH_POINTS / mean.max(1)).max(1),
            None => rayon::current_num_threads().max(1),
        };
        let to = (from + count).min(n);
        let (s, m, p) = (self.s, self.m, self.p);
        let sliced = &self.sliced;
        let step = || {
            let k = self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            tick(k, self.total);
        };
        // the runs' shells the batch needs that are not kept
        let mut firsts: Vec<usize> = self.first_of[from..to].to_vec();
        firsts.dedup();
        let kept = self.shell.take();
        let made: Vec<(usize, super::toolpath::Shell)> = firsts
            .par_iter()
            .filter(|&&f| kept.as_ref().is_none_or(|k| k.0 != f))
            .map(|&f| {
                let sh = super::paths::shell(&sliced[f].region, sliced[f].height, s);
                step();
                (f, sh)
            })
            .collect();
        let mut shells: Vec<(usize, super::toolpath::Shell)> = kept.into_iter().collect();
        shells.extend(made);
        let first_of = &self.first_of;
        let shell_of = |i: usize| {
            &shells
                .iter()
                .find(|(f, _)| *f == first_of[i])
                .expect("every run of the batch has its shell")
                .1
        };
        let (paths, unprinted): (Vec<Vec<Path>>, Vec<super::paths::Unprinted>) = (from..to)
            .into_par_iter()
            .map(|i| {
                let done = super::paths::with_shell(sliced, i, shell_of(i), s);
                step();
                done
            })
            .unzip();
        self.points += paths
            .iter()
            .flat_map(|v| v.iter())
            .map(|q| q.pts.len())
            .sum::<usize>();
        let regioned = ready(&sliced[from..to], self.regioned.take(), &self.objects);
        let ctx = Lay {
            sliced,
            offset: self.offset,
            s,
            m,
            from,
            regioned: &regioned,
        };
        let done: Vec<std::sync::OnceLock<PlannedLayer>> =
            (from..to).map(|_| std::sync::OnceLock::new()).collect();
        let (cur, objects, pauses) = (&mut self.cur, &self.objects, &self.pauses);
        // the paths put in their islands, every layer at once; only the
        // order, which starts where the layer before ended, goes a layer
        // at a time
        let grouped: Vec<order::Grouped> = paths
            .into_par_iter()
            .enumerate()
            .map(|(k, lp)| group(lp, &regioned[k]))
            .collect();
        rayon::scope(|sc| {
            for (k, (layer_paths, left)) in grouped.into_iter().zip(unprinted).enumerate() {
                let i = from + k;
                let start = cur.at;
                let o = order_grouped(
                    layer_paths,
                    objects,
                    &sliced[i].region,
                    cur.at - ctx.offset,
                    s.seam,
                    &mut cur.last_seam,
                );
                cur.at = end_of(&o.paths, cur.at, ctx.offset);
                let (slot, ctx) = (&done[k], &ctx);
                let (on_fabric, z) = (cur.on_fabric, sliced[i].z + cur.raise);
                sc.spawn(move |_| {
                    let _ = slot.set(lay(ctx, i, o, start, on_fabric, z, left));
                });
                cur.next_layer(pauses.iter().find(|x| x.after_layer == i), p);
            }
        });
        self.regioned = regioned.last().cloned();
        // keep the shell of a run that goes on past the batch
        if to < n {
            let f = self.first_of[to];
            self.shell = shells.into_iter().find(|(g, _)| *g == f);
        }
        self.next = to;
        // (every slot is filled once the scope is over: a job that fails
        // takes the scope down with it)
        Some(done.into_iter().filter_map(|c| c.into_inner()).collect())
    }
}

/// Where the print stands as its layers are ordered one after another:
/// each layer starts where the one before it ended (the nozzle starts at
/// the origin and waits at the park position during a pause).
#[derive(Default)]
struct Cursor {
    /// The nozzle, bed coordinates.
    at: DVec2,
    /// The last loop's seam, for the aligned seam rule.
    last_seam: Option<DVec2>,
    /// The next layer is the first onto the fabric.
    on_fabric: bool,
    /// How much the fabric of the pauses so far raises the next layer, mm.
    raise: f64,
}

impl Cursor {
    /// Past a layer, and past the pause after it if there is one.
    fn next_layer(&mut self, pause: Option<&Pause>, p: &Printer) {
        self.on_fabric = false;
        if let Some(x) = pause {
            self.raise += x.fabric_offset;
            self.on_fabric = true;
            self.at = DVec2::from(p.park);
        }
    }
}

/// The slowest a path's moves per second may make it, mm/s: a path of a
/// few micrometres' moves still prints.
const MIN_STREAMED_SPEED: f64 = 5.0;

/// What every layer's travels and speeds are worked out from.
struct Lay<'a> {
    sliced: &'a [Layer],
    offset: DVec2,
    s: &'a Settings,
    m: &'a Material,
    /// The batch's first layer, and each of its layers' region made
    /// ready.
    from: usize,
    regioned: &'a [Arc<Regioned>],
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
}

impl Regioned {
    pub(super) fn new(region: &Arc<Vec<Polygon>>, objects: &[Object]) -> Regioned {
        Regioned {
            owner: objects::part_objects(objects, region),
            objects: objects.len(),
            parts: objects::Parts::new(region),
            outlines: travel::Outlines::new(region, TRAVEL_CELL),
            region: region.clone(),
        }
    }
}

/// Each of `layers`' regions made ready, once for the layers that share
/// one (every layer of a prism), in parallel; `kept`, the last batch's,
/// serves the layers whose region it was made of.
fn ready(layers: &[Layer], kept: Option<Arc<Regioned>>, objects: &[Object]) -> Vec<Arc<Regioned>> {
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
fn lay(
    ctx: &Lay,
    i: usize,
    ordered: Ordered,
    start: DVec2,
    on_fabric: bool,
    z: f64,
    unprinted: super::paths::Unprinted,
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

/// The pictures of the print from above at the printer's thumbnail sizes.
fn thumbnails(mesh: &Mesh, p: &Printer) -> Vec<(u32, u32, Vec<u8>)> {
    p.thumbnails
        .iter()
        .map(|&[w, h]| {
            let img = crate::render::thumbnail::render(mesh, w, h);
            (w, h, crate::render::thumbnail::png(&img))
        })
        .collect()
}

/// The model fits the printer: its bed, and its height once every pause
/// has raised what follows by the fabric.
fn within_printer(mesh: &Mesh, s: &Settings, p: &Printer) -> Result<(), Problem> {
    let (lo, hi) = mesh.bbox();
    let size = hi - lo;
    if let Some(why) = p.bed_misfit(size.truncate()) {
        return Err(Problem::field(
            "print",
            "printer",
            why,
            "use a smaller fabric or design, or a printer with a larger bed",
        )
        .from_flag(s.flags.printer.as_deref()));
    }
    let pause_count = 1 + s.pause_at.len();
    let on_fabric = size.z + s.fabric_thickness * pause_count as f64;
    if on_fabric > p.max_height {
        return Err(Problem::field(
            "print",
            "printer",
            format!(
                "the model is {:.1} mm high, {:.1} mm on the fabric, more than the printer's {} mm",
                size.z, on_fabric, p.max_height
            ),
            "a lower relief or a taller printer",
        )
        .from_flag(
            s.flags
                .printer
                .as_deref()
                .or(s.flags.fabric_thickness.as_deref()),
        ));
    }
    Ok(())
}

/// The most bead one slice may lay, mm. The plan and its G-code are held
/// whole until they are written, about 120 bytes of text a millimetre of
/// bead: 30 km is some 3.5 GB of G-code, three times a 1 m panel of the
/// 32 × 32 swirl (9 km).
pub const MAX_BEAD_MM: f64 = 30e6;

/// The bead a print lays, worked out from the mesh's volume before any
/// layer is cut (the volume over the layer height is the layers' area,
/// over the bead spacing their length), within [`MAX_BEAD_MM`]: a tall
/// relief at thin layers (2,500 layers of the default) once grew past
/// 4 GB and aborted after 40 s.
fn within_work(mesh: &Mesh, s: &Settings) -> Result<(), Problem> {
    let h = s.layer_height;
    let spacing = Flow {
        width: s.width,
        height: h,
    }
    .spacing();
    let volume = mesh.volume().abs();
    let bead = volume / (h * spacing);
    if bead <= MAX_BEAD_MM {
        return Ok(());
    }
    let layers = (mesh.bbox().1.z - mesh.bbox().0.z) / h;
    Err(Problem::new(
        vec![Key::Field("relief".into()), Key::Field("height".into())],
        format!(
            "this print would lay about {:.0} km of bead ({:.0} mm³ in {:.0} layers of {} mm), more than the {:.0} km one slice may hold",
            bead / 1e6,
            volume,
            layers.ceil(),
            crate::pattern::validate::num(h),
            MAX_BEAD_MM / 1e6
        ),
    )
    .help("a lower relief, thicker layers (--layer-height), or a smaller fabric")
    .from_flag(s.flags.layer_height.as_deref()))
}

/// Where the nozzle is after printing `paths` from `cur` (bed
/// coordinates): moves shorter than a nanometre-scale threshold do not
/// move it, as in [`steps`].
pub(super) fn end_of(paths: &[Path], mut cur: DVec2, offset: DVec2) -> DVec2 {
    for q in paths.iter().flat_map(|p| p.pts.iter()) {
        let q = *q + offset;
        if q.distance(cur) >= crate::geom::tol::NO_LENGTH_MM {
            cur = q;
        }
    }
    cur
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
