//! The first stages of a plan ([`start`]: the limits, the layers' sections,
//! the pauses) and its layers laid a batch at a time ([`Planning`]).

use std::sync::Arc;

use glam::DVec2;

use super::end_of;
use super::lay::{Lay, Regioned, lay, ready};
use super::limits::{within_printer, within_work};
use super::order::{self, group, order_grouped};
use super::pauses::place_pauses;
use super::{Frame, Labelled, Object, Pause, Plan, PlannedLayer, objects};
use crate::error::Problem;
use crate::mesh::Mesh;
use crate::profile::{Material, Printer};
use crate::slice::paths;
use crate::slice::toolpath::{Path, Shell};
use crate::slice::{Layer, Settings, layers};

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
    pub resolution: crate::slice::simplify::Resolution,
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
/// [fits](crate::slice::Cut::fits) `s` (it must have been cut from `mesh`); else
/// they are cut here. [`Planning::cut`] gives them back, to keep.
pub fn start_cut<'a>(
    mesh: &Mesh,
    cut: Option<&crate::slice::Cut>,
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
    let first_of = paths::runs(&sliced);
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
    /// Each layer's run's first layer ([`paths::runs`]).
    first_of: Vec<usize>,
    /// The shell of a run, by its first layer, kept while it goes on.
    shell: Option<(usize, Shell)>,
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
    pub fn cut(&self) -> crate::slice::Cut {
        crate::slice::Cut {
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
        let step = || {
            let k = self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            tick(k, self.total);
        };
        let kept = self.shell.take();
        let shells = self.shells(from..to, kept, &step);
        let (paths, unprinted) = self.paths(from..to, &shells, &step);
        let points = paths
            .iter()
            .flat_map(|v| v.iter())
            .map(|q| q.pts.len())
            .sum::<usize>();
        let regioned = ready(&self.sliced[from..to], self.regioned.take(), &self.objects);
        let mut cur = std::mem::take(&mut self.cur);
        let done = self.order(from, (paths, &shells), unprinted, &regioned, &mut cur);
        self.cur = cur;
        self.points += points;
        self.regioned = regioned.last().cloned();
        // keep the shell of a run that goes on past the batch
        if to < n {
            let f = self.first_of[to];
            self.shell = shells.into_iter().find(|(g, _)| *g == f);
        }
        self.next = to;
        Some(done)
    }

    /// The shells of the runs layers `range` are in: `kept` (the last
    /// batch's last) where it serves, the others made in parallel.
    fn shells(
        &self,
        range: std::ops::Range<usize>,
        kept: Option<(usize, Shell)>,
        step: &(dyn Fn() + Sync),
    ) -> Vec<(usize, Shell)> {
        use rayon::prelude::*;
        let (sliced, s) = (&self.sliced, self.s);
        let mut firsts: Vec<usize> = self.first_of[range].to_vec();
        firsts.dedup();
        let made: Vec<(usize, Shell)> = firsts
            .par_iter()
            .filter(|&&f| kept.as_ref().is_none_or(|k| k.0 != f))
            .map(|&f| {
                let sh = paths::shell(&sliced[f].region, sliced[f].height, s);
                step();
                (f, sh)
            })
            .collect();
        let mut shells: Vec<(usize, Shell)> = kept.into_iter().collect();
        shells.extend(made);
        shells
    }

    /// The paths of layers `range`, in parallel, each inside its run's
    /// shell of `shells`, and what each leaves unprinted.
    fn paths(
        &self,
        range: std::ops::Range<usize>,
        shells: &[(usize, Shell)],
        step: &(dyn Fn() + Sync),
    ) -> (Vec<Vec<Path>>, Vec<paths::Unprinted>) {
        use rayon::prelude::*;
        let first_of = &self.first_of;
        let shell_of = |i: usize| {
            &shells
                .iter()
                .find(|(f, _)| *f == first_of[i])
                .expect("every run of the batch has its shell")
                .1
        };
        range
            .into_par_iter()
            .map(|i| {
                let done = paths::with_shell(&self.sliced, i, shell_of(i), self.s);
                step();
                done
            })
            .unzip()
    }

    /// The batch's layers from `from`, their `paths` (each layer's
    /// starting with its run's shell's, of `shells`) ordered one layer
    /// after another from `cur`, each laid (its travels and speeds,
    /// [`lay`]) while the layers after it are ordered.
    fn order(
        &self,
        from: usize,
        (paths, shells): (Vec<Vec<Path>>, &[(usize, Shell)]),
        unprinted: Vec<paths::Unprinted>,
        regioned: &[Arc<Regioned>],
        cur: &mut Cursor,
    ) -> Vec<PlannedLayer> {
        use rayon::prelude::*;
        let (sliced, s, p) = (&self.sliced, self.s, self.p);
        let (objects, pauses) = (&self.objects, &self.pauses);
        let ctx = Lay {
            sliced,
            offset: self.offset,
            s,
            m: self.m,
            from,
            regioned,
        };
        let done: Vec<std::sync::OnceLock<PlannedLayer>> =
            paths.iter().map(|_| std::sync::OnceLock::new()).collect();
        // the paths put in their islands, every layer at once; only the
        // order, which starts where the layer before ended, goes a layer
        // at a time
        let grouped: Vec<order::Grouped> = paths
            .into_par_iter()
            .enumerate()
            .map(|(k, lp)| {
                let run = self.first_of[from + k];
                let known = shells
                    .iter()
                    .find(|(f, _)| *f == run)
                    .map(|(_, sh)| regioned[k].shell_islands(run, &sh.paths));
                let known = known.as_ref().and_then(|o| o.get());
                group(lp, &regioned[k], known.map_or(&[][..], Vec::as_slice))
            })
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
        // (every slot is filled once the scope is over: a job that fails
        // takes the scope down with it)
        done.into_iter().filter_map(|c| c.into_inner()).collect()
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
