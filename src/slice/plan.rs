//! The typed plan between the toolpaths and the G-code: per layer, the
//! paths in print order, each with how the nozzle travels to it (a plain
//! move, or retracted and hopped) and its speed; the pauses for the
//! fabric and how far each raises the layers after it.
//!
//! [`plan`] makes it from a mesh; [`super::gcode::write`] only turns it
//! into text. The layer views, the estimates and the fidelity report read
//! the plan, never the G-code.

use glam::DVec2;

use super::flow::Flow;
use super::paths::paths_and_left_out;
use super::toolpath::{Path, Role};
use super::{Layer, Seam, Settings, layers};
use crate::error::{Key, Problem};
use crate::geom::poly::Polygon;
use crate::mesh::Mesh;
use crate::profile::{Material, Printer};

/// One path of a layer, in print order.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// In model coordinates (add [`Plan::offset`] for the bed's).
    pub path: Path,
    /// The travel to its start retracts and hops (it is long, or it
    /// crosses an outline of the layer).
    pub retract: bool,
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
    pub region: Vec<Polygon>,
    pub steps: Vec<Step>,
    /// The flow multiplier of its beads: the material's, times its fabric
    /// flow on the first layer onto the fabric.
    pub flow: f64,
    /// The first layer printed onto the fabric.
    pub on_fabric: bool,
    /// Area too thin for the narrowest bead, left out, mm².
    pub left_out: f64,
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
}

/// A labelled object: a tile, its paths marked in every layer.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// `tile_1`, `tile_2` … in the layout's order.
    pub name: String,
    /// The centre of its outline, in model coordinates, mm.
    pub centre: DVec2,
    /// A convex polygon of at most 16 sides that covers the tile (see
    /// `covering`), counter-clockwise, in model coordinates, mm.
    pub outline: Vec<DVec2>,
}

/// How far, mm, a path may stray outside a tile's hull and still be the
/// tile's: a bead's half-width and the walls' rounding.
const LABEL_SLACK: f64 = 0.5;

/// The objects of `tiles` (each a tile's polygons, model coordinates).
pub fn objects(tiles: &[&[Polygon]]) -> Vec<Object> {
    tiles
        .iter()
        .filter_map(|t| {
            let pts: Vec<DVec2> = t
                .iter()
                .flat_map(|p| p.outer.iter().map(|q| q.to_mm()))
                .collect();
            let hull = crate::geom::outline::convex_hull(pts);
            (hull.len() >= 3).then(|| covering(&hull))
        })
        .enumerate()
        .map(|(i, outline)| {
            let b = crate::geom::poly::BBox::from_points(outline.iter());
            Object {
                name: format!("tile_{}", i + 1),
                centre: b.center(),
                outline,
            }
        })
        .collect()
}

/// Sides of an object's outline.
const OUTLINE_SIDES: usize = 16;

/// A polygon of at most [`OUTLINE_SIDES`] sides around a convex hull
/// (which may have hundreds where a tile is rounded): the hull's extent
/// along each of the sides' outward normals, every 360/16 degrees, so
/// the polygon covers the hull and stands off it by little. Sides that
/// touch the hull at one point only are kept; the polygon is convex and
/// counter-clockwise.
fn covering(hull: &[DVec2]) -> Vec<DVec2> {
    let normals: Vec<DVec2> = (0..OUTLINE_SIDES)
        .map(|k| DVec2::from_angle(k as f64 * std::f64::consts::TAU / OUTLINE_SIDES as f64))
        .collect();
    let reach: Vec<f64> = normals
        .iter()
        .map(|n| {
            hull.iter()
                .map(|q| q.dot(*n))
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect();
    // each corner where the lines of two neighbouring sides cross
    let mut out: Vec<DVec2> = (0..OUTLINE_SIDES)
        .map(|k| {
            let j = (k + 1) % OUTLINE_SIDES;
            let (a, b) = (normals[k], normals[j]);
            let det = a.perp_dot(b);
            DVec2::new(
                (reach[k] * b.y - reach[j] * a.y) / det,
                (a.x * reach[j] - b.x * reach[k]) / det,
            )
        })
        .collect();
    out.dedup_by(|a, b| a.distance(*b) < 1e-9);
    out
}

/// Distance from `q` to a convex counter-clockwise ring: 0 inside.
fn hull_distance(hull: &[DVec2], q: DVec2) -> f64 {
    let n = hull.len();
    let mut inside = true;
    let mut best = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (hull[i], hull[(i + 1) % n]);
        if (b - a).perp_dot(q - a) < 0.0 {
            inside = false;
        }
        best = best.min(crate::geom::outline::segment_distance(q, a, b));
    }
    if inside { 0.0 } else { best }
}

/// Which object each path of a layer belongs to. A part of the layer's
/// region is an object's when the object's outline, grown by
/// [`LABEL_SLACK`], holds all of its outline; a path is its part's. A
/// part across tiles (a base plate, tiles that touch) is no object's, so
/// none of its paths is skipped with a tile.
fn label(paths: &[Path], objects: &[Object], region: &[Polygon]) -> Vec<Option<u32>> {
    use crate::geom::poly::BBox;
    if objects.is_empty() || region.is_empty() {
        return vec![None; paths.len()];
    }
    let grow = |b: BBox| BBox {
        min: b.min - DVec2::splat(LABEL_SLACK),
        max: b.max + DVec2::splat(LABEL_SLACK),
    };
    let object_boxes: Vec<BBox> = objects
        .iter()
        .map(|o| grow(BBox::from_points(o.outline.iter())))
        .collect();
    let part_boxes: Vec<BBox> = region.iter().map(Polygon::bbox).collect();
    let part_object: Vec<Option<u32>> = region
        .iter()
        .zip(&part_boxes)
        .map(|(part, pb)| {
            let k = object_boxes.iter().enumerate().position(|(k, ob)| {
                ob.contains_box(pb)
                    && part
                        .outer
                        .iter()
                        .all(|q| hull_distance(&objects[k].outline, q.to_mm()) <= LABEL_SLACK)
            })?;
            Some(k as u32)
        })
        .collect();
    // the parts bucketed by the cells their bounds cover
    let cell = part_boxes
        .iter()
        .map(|b| b.size().max_element())
        .fold(1.0, f64::max);
    let key = |v: f64| (v / cell).floor() as i64;
    let mut entries = Vec::new();
    for (j, b) in part_boxes.iter().enumerate() {
        for x in key(b.min.x)..=key(b.max.x) {
            for y in key(b.min.y)..=key(b.max.y) {
                entries.push(((x, y), j));
            }
        }
    }
    let grid = Cells::new(&entries);
    paths
        .iter()
        .map(|p| {
            let first = *p.pts.first()?;
            let q = crate::units::IPoint::from_mm(first);
            let j = grid
                .get(key(first.x), key(first.y))
                .iter()
                .copied()
                .find(|&j| {
                    let b = &part_boxes[j];
                    first.cmpge(b.min).all() && first.cmple(b.max).all() && region[j].contains(q)
                })?;
            part_object[j]
        })
        .collect()
}

impl Plan {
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
}

fn polyline_length(p: &[DVec2]) -> f64 {
    p.windows(2).map(|w| w[0].distance(w[1])).sum()
}

fn problem(key: &str, msg: String, help: &str) -> Problem {
    Problem::new(
        vec![Key::Field("print".into()), Key::Field(key.into())],
        msg,
    )
    .help(help)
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
/// at a time, each tile's marked.
pub fn plan_labelled(
    mesh: &Mesh,
    tiles: &[&[Polygon]],
    s: &Settings,
    m: &Material,
    p: &Printer,
    tick: &(dyn Fn(usize, usize) + Sync),
) -> Result<Plan, Problem> {
    let objects = if p.labels_objects() {
        objects(tiles)
    } else {
        Vec::new()
    };
    let (lo, hi) = mesh.bbox();
    let size = hi - lo;
    if let Some(why) = p.bed_misfit(size.truncate()) {
        return Err(problem(
            "printer",
            why,
            "use a smaller fabric or design, or a printer with a larger bed",
        )
        .from_flag(s.flags.printer.as_deref()));
    }
    // every pause raises what follows by the fabric
    let pause_count = 1 + s.pause_at.len();
    if size.z + s.fabric_thickness * pause_count as f64 > p.max_height {
        return Err(problem(
            "printer",
            format!(
                "the model is {:.1} mm high, {:.1} mm on the fabric, more than the printer's {} mm",
                size.z,
                size.z + s.fabric_thickness * pause_count as f64,
                p.max_height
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
    let offset = DVec2::new(p.bed[0], p.bed[1]) * 0.5 - (lo.truncate() + hi.truncate()) * 0.5;
    let sliced: Vec<Layer> = layers(mesh, s);
    let n = sliced.len();
    if n == 0 {
        return Err(problem(
            "printer",
            "the model has no layers".into(),
            "slice a closed mesh with volume",
        ));
    }
    let pauses = place_pauses(&sliced, s)?;
    // toolpaths, in parallel, and the pictures beside them
    let ((paths, left_out), thumbnails) = rayon::join(
        || paths_and_left_out(&sliced, s, tick),
        || {
            p.thumbnails
                .iter()
                .map(|&[w, h]| {
                    let img = crate::export::thumbnail::render(mesh, w, h);
                    (w, h, crate::export::thumbnail::png(&img))
                })
                .collect()
        },
    );
    // the paths in print order, layer after layer: each layer starts where
    // the one before it ended (the nozzle starts at the origin and waits
    // at the park position during a pause)
    let mut cur = DVec2::ZERO;
    let mut last_seam = None;
    let mut on_fabric = false;
    let mut raise = 0.0;
    // each layer's travels and speeds, worked out beside the ordering of
    // the layers after it
    let lay = |i: usize,
               (paths, labels): (Vec<Path>, Vec<Option<u32>>),
               start: DVec2,
               on_fabric: bool,
               z: f64| {
        let layer = &sliced[i];
        let flow = m.flow * if on_fabric { m.fabric_layer_flow } else { 1.0 };
        let speed_of = |path: &Path| {
            let w = path.widths.iter().copied().fold(0.0, f64::max);
            let bead = Flow {
                width: w,
                height: layer.height,
            };
            let cap = m.max_volumetric_speed / (bead.area() * flow);
            if on_fabric {
                m.fabric_layer_speed
            } else if i == 0 {
                m.first_layer_speed
            } else if path.role.is_wall() {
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
            steps: steps(paths, labels, start, offset, &layer.region, s, speed_of),
            flow,
            on_fabric,
            left_out: left_out[i],
        }
    };
    let done: Vec<std::sync::OnceLock<PlannedLayer>> =
        (0..n).map(|_| std::sync::OnceLock::new()).collect();
    rayon::scope(|sc| {
        for (i, layer_paths) in paths.into_iter().enumerate() {
            let start = cur;
            let o = order_by_object(
                layer_paths,
                &objects,
                &sliced[i].region,
                cur - offset,
                s.seam,
                &mut last_seam,
            );
            cur = end_of(&o.0, cur, offset);
            let (slot, lay, z) = (&done[i], &lay, sliced[i].z + raise);
            sc.spawn(move |_| {
                let _ = slot.set(lay(i, o, start, on_fabric, z));
            });
            on_fabric = false;
            if let Some(x) = pauses.iter().find(|x| x.after_layer == i) {
                raise += x.fabric_offset;
                on_fabric = true;
                cur = DVec2::from(p.park);
            }
        }
    });
    // (every slot is filled once the scope is over: a job that fails
    // takes the scope down with it)
    let out: Vec<PlannedLayer> = done.into_iter().filter_map(|c| c.into_inner()).collect();
    debug_assert_eq!(out.len(), n);
    Ok(Plan {
        layers: out,
        pauses,
        offset,
        thumbnails,
        objects,
    })
}

/// Where the nozzle is after printing `paths` from `cur` (bed
/// coordinates): moves shorter than a nanometre-scale threshold do not
/// move it, as in [`steps`].
fn end_of(paths: &[Path], mut cur: DVec2, offset: DVec2) -> DVec2 {
    for q in paths.iter().flat_map(|p| p.pts.iter()) {
        let q = *q + offset;
        if q.distance(cur) >= 1e-6 {
            cur = q;
        }
    }
    cur
}

/// A layer's ordered paths as steps from `cur` (bed coordinates): each
/// with its speed, and its travel retracted when it is long or crosses an
/// outline of the layer.
///
/// The first path of each labelled object always retracts: the host may
/// skip the object before it, and the nozzle then comes from further off.
fn steps(
    paths: Vec<Path>,
    labels: Vec<Option<u32>>,
    mut cur: DVec2,
    offset: DVec2,
    region: &[Polygon],
    s: &Settings,
    speed_of: impl Fn(&Path) -> f64,
) -> Vec<Step> {
    let edges = EdgeGrid::new(region, 2.0);
    let mut out = Vec::with_capacity(paths.len());
    let mut last = None;
    for (path, object) in paths.into_iter().zip(labels) {
        let speed = speed_of(&path);
        let start = path.pts[0] + offset;
        let d = cur.distance(start);
        let entering = object.is_some() && object != last;
        let retract = d >= 1e-6
            && (entering || d > s.retract_distance || edges.crosses(cur - offset, start - offset));
        cur = end_of(std::slice::from_ref(&path), cur, offset);
        last = object;
        out.push(Step {
            path,
            retract,
            speed,
            object,
        });
    }
    out
}

/// After which layers the print pauses: the last at or below each pause
/// height (the adhesion height and every `pause_at`).
fn place_pauses(sliced: &[Layer], s: &Settings) -> Result<Vec<Pause>, Problem> {
    let top = sliced[sliced.len() - 1].z;
    let mut pauses = Vec::new();
    for (h, key, flag) in s.ordered_pauses() {
        if h >= top - 1e-9 {
            return Err(problem(
                key,
                format!(
                    "a pause at {h} mm is at or above the top of the model ({top:.2} mm): nothing would print onto the fabric"
                ),
                &format!("pause below {top:.2} mm"),
            )
            .from_flag(flag));
        }
        match super::pause_after(sliced, h) {
            Some(i) => pauses.push(Pause {
                after_layer: i,
                height: h,
                fabric_offset: s.fabric_thickness,
            }),
            None => {
                return Err(problem(
                    key,
                    format!(
                        "a pause at {h} mm is below the first layer ({} mm)",
                        s.first_layer_height
                    ),
                    "pause at or above the first layer height",
                )
                .from_flag(flag));
            }
        }
    }
    Ok(pauses)
}

/// Items bucketed in square cells over the cells' bounding range, each
/// cell a slice in the items' order: the ordering's nearest-neighbour
/// searches and the travel checks look up many cells each, where a hash
/// map's lookups cost more than the rest.
struct Cells<T> {
    lo: (i64, i64),
    w: i64,
    h: i64,
    /// Each cell's items, as ranges into `items`.
    start: Vec<u32>,
    /// The end of each cell's items still there ([`Cells::remove`]).
    live: Vec<u32>,
    items: Vec<T>,
}

impl<T: Copy> Cells<T> {
    fn new(entries: &[((i64, i64), T)]) -> Cells<T> {
        let (mut lo, mut hi) = ((i64::MAX, i64::MAX), (i64::MIN, i64::MIN));
        for ((x, y), _) in entries {
            lo = (lo.0.min(*x), lo.1.min(*y));
            hi = (hi.0.max(*x), hi.1.max(*y));
        }
        if entries.is_empty() {
            lo = (0, 0);
            hi = (-1, -1);
        }
        let (w, h) = (hi.0 - lo.0 + 1, hi.1 - lo.1 + 1);
        let n = (w * h).max(0) as usize;
        let index = |(x, y): (i64, i64)| ((y - lo.1) * w + (x - lo.0)) as usize;
        let mut count = vec![0u32; n + 1];
        for (c, _) in entries {
            count[index(*c) + 1] += 1;
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut fill = count.clone();
        let mut items: Vec<Option<T>> = vec![None; entries.len()];
        for (c, t) in entries {
            let k = index(*c);
            items[fill[k] as usize] = Some(*t);
            fill[k] += 1;
        }
        Cells {
            lo,
            w,
            h,
            live: count[1..].to_vec(),
            start: count,
            items: items.into_iter().flatten().collect(),
        }
    }

    fn cell(&self, x: i64, y: i64) -> Option<usize> {
        let (cx, cy) = (x - self.lo.0, y - self.lo.1);
        (cx >= 0 && cy >= 0 && cx < self.w && cy < self.h).then(|| (cy * self.w + cx) as usize)
    }

    /// The items of cell (x, y) still there.
    fn get(&self, x: i64, y: i64) -> &[T] {
        match self.cell(x, y) {
            Some(k) => &self.items[self.start[k] as usize..self.live[k] as usize],
            None => &[],
        }
    }
}

impl<T: Copy + PartialEq> Cells<T> {
    /// Take `t` out of cell (x, y), so that searches no longer pass it.
    fn remove(&mut self, x: i64, y: i64, t: T) {
        let Some(k) = self.cell(x, y) else { return };
        let (a, b) = (self.start[k] as usize, self.live[k] as usize);
        if let Some(j) = self.items[a..b].iter().position(|&u| u == t) {
            self.items.swap(a + j, b - 1);
            self.live[k] -= 1;
        }
    }
}

/// A layer's outline edges bucketed on a grid, for travel checks.
struct EdgeGrid {
    cell: f64,
    cells: Cells<(DVec2, DVec2)>,
}

impl EdgeGrid {
    fn new(region: &[Polygon], cell: f64) -> EdgeGrid {
        let mut entries = Vec::new();
        for r in region.iter().flat_map(|p| p.rings()) {
            for i in 0..r.len() {
                let (a, b) = (r[i].to_mm(), r[(i + 1) % r.len()].to_mm());
                let (lo, hi) = (a.min(b), b.max(a));
                for x in (lo.x / cell).floor() as i64..=(hi.x / cell).floor() as i64 {
                    for y in (lo.y / cell).floor() as i64..=(hi.y / cell).floor() as i64 {
                        entries.push(((x, y), (a, b)));
                    }
                }
            }
        }
        EdgeGrid {
            cell,
            cells: Cells::new(&entries),
        }
    }

    fn crosses(&self, a: DVec2, b: DVec2) -> bool {
        let (lo, hi) = (a.min(b), a.max(b));
        for x in (lo.x / self.cell).floor() as i64..=(hi.x / self.cell).floor() as i64 {
            for y in (lo.y / self.cell).floor() as i64..=(hi.y / self.cell).floor() as i64 {
                if self
                    .cells
                    .get(x, y)
                    .iter()
                    .any(|(c, d)| segment_cross(a, b, *c, *d))
                {
                    return true;
                }
            }
        }
        false
    }
}

fn segment_cross(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let o = |p: DVec2, q: DVec2, r: DVec2| (q - p).perp_dot(r - p);
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    (d1 > 0.0) != (d2 > 0.0) && (d3 > 0.0) != (d4 > 0.0)
}

/// A layer's paths in print order ([`order`]), a labelled object at a
/// time when there are objects: first what belongs to none (a base
/// plate), then the objects nearest first, each ordered on its own.
/// Returns the paths and each one's object.
fn order_by_object(
    paths: Vec<Path>,
    objects: &[Object],
    region: &[Polygon],
    start: DVec2,
    seam: Seam,
    last_seam: &mut Option<DVec2>,
) -> (Vec<Path>, Vec<Option<u32>>) {
    if objects.is_empty() {
        let o = order(paths, start, seam, last_seam);
        let n = o.len();
        return (o, vec![None; n]);
    }
    let labels = label(&paths, objects, region);
    let mut groups: Vec<Vec<Path>> = vec![Vec::new(); objects.len() + 1];
    for (p, l) in paths.into_iter().zip(labels) {
        groups[l.map_or(0, |k| k as usize + 1)].push(p);
    }
    let mut out = Vec::new();
    let mut marks = Vec::new();
    let mut cur = start;
    let mut left: Vec<usize> = (1..groups.len())
        .filter(|&g| !groups[g].is_empty())
        .collect();
    let mut next = (!groups[0].is_empty()).then_some(0);
    loop {
        let g = match next.take() {
            Some(g) => g,
            None => {
                // the nearest object's centre
                let Some((i, _)) = left.iter().enumerate().min_by(|a, b| {
                    let d = |g: usize| objects[g - 1].centre.distance_squared(cur);
                    d(*a.1).total_cmp(&d(*b.1)).then(a.1.cmp(b.1))
                }) else {
                    break;
                };
                left.swap_remove(i)
            }
        };
        let o = order(std::mem::take(&mut groups[g]), cur, seam, last_seam);
        cur = end_of(&o, cur, DVec2::ZERO);
        let label = (g > 0).then(|| (g - 1) as u32);
        marks.extend(std::iter::repeat_n(label, o.len()));
        out.extend(o);
    }
    (out, marks)
}

/// Order paths nearest-neighbour from `start`, choosing each loop's seam
/// and each line's direction.
fn order(
    mut paths: Vec<Path>,
    start: DVec2,
    seam: Seam,
    last_seam: &mut Option<DVec2>,
) -> Vec<Path> {
    let mut out = Vec::with_capacity(paths.len());
    let mut cur = start;
    // walls before infill, and outer walls of a depth first
    let rank = |r: Role| match r {
        Role::InnerWall => 0,
        Role::OuterWall => 1,
        Role::GapFill => 2,
        Role::Solid => 3,
        Role::Sparse => 4,
    };
    // loops and open paths of a role are ordered apart (gap fill has both)
    paths.sort_by_key(|p| (rank(p.role), !p.closed));
    let mut groups: Vec<Vec<Path>> = Vec::new();
    for p in paths {
        match groups.last_mut() {
            Some(g) if rank(g[0].role) == rank(p.role) && g[0].closed == p.closed => g.push(p),
            _ => groups.push(vec![p]),
        }
    }
    for g in groups {
        if g[0].closed {
            order_loops(g, &mut cur, seam, last_seam, &mut out);
        } else {
            order_lines(g, &mut cur, &mut out);
        }
    }
    out
}

/// Loops nearest-neighbour by their bounds, each started at its seam.
fn order_loops(
    mut g: Vec<Path>,
    cur: &mut DVec2,
    seam: Seam,
    last_seam: &mut Option<DVec2>,
    out: &mut Vec<Path>,
) {
    let boxes: Vec<crate::geom::poly::BBox> = g
        .iter()
        .map(|p| crate::geom::poly::BBox::from_points(p.pts.iter()))
        .collect();
    // boxes bucketed on a grid by every cell they cover: the nearest box
    // is found by searching rings of cells outwards, and by a scan of all
    // that are left only when none is within a few rings
    const CELL: f64 = 2.0;
    const RINGS: i64 = 6;
    let cell_of = |v: f64| (v / CELL).floor() as i64;
    let mut entries = Vec::new();
    for (k, b) in boxes.iter().enumerate() {
        for x in cell_of(b.min.x)..=cell_of(b.max.x) {
            for y in cell_of(b.min.y)..=cell_of(b.max.y) {
                entries.push(((x, y), k));
            }
        }
    }
    let mut grid = Cells::new(&entries);
    let mut used = vec![false; g.len()];
    for _ in 0..g.len() {
        let dist = |k: usize| {
            let b = &boxes[k];
            let c = cur.clamp(b.min, b.max);
            c.distance_squared(*cur)
        };
        // the nearest, the lowest index among equals (a point inside
        // nested loops' boxes is at distance 0 from all of them)
        let better = |best: Option<(f64, usize)>, k: usize, d: f64| {
            best.is_none_or(|(bd, bk)| d < bd || (d == bd && k < bk))
        };
        let (cx, cy) = (cell_of(cur.x), cell_of(cur.y));
        let mut best: Option<(f64, usize)> = None;
        let mut found = false;
        for r in 0..=RINGS {
            for x in cx - r..=cx + r {
                for y in cy - r..=cy + r {
                    if (x - cx).abs() != r && (y - cy).abs() != r {
                        continue; // the ring only
                    }
                    for &k in grid.get(x, y) {
                        let d = dist(k);
                        if !used[k] && better(best, k, d) {
                            best = Some((d, k));
                        }
                    }
                }
            }
            // a box in no cell searched yet is at least r cells away
            if best.is_some_and(|(d, _)| d.sqrt() <= r as f64 * CELL) {
                found = true;
                break;
            }
        }
        if !found {
            for k in (0..g.len()).filter(|&k| !used[k]) {
                let d = dist(k);
                if better(best, k, d) {
                    best = Some((d, k));
                }
            }
        }
        let Some((_, k)) = best else { break };
        used[k] = true;
        let b = &boxes[k];
        for x in cell_of(b.min.x)..=cell_of(b.max.x) {
            for y in cell_of(b.min.y)..=cell_of(b.max.y) {
                grid.remove(x, y, k);
            }
        }
        let mut p = std::mem::replace(
            &mut g[k],
            Path::uniform(Role::OuterWall, Vec::new(), 0.0, true),
        );
        let target = match seam {
            Seam::Nearest => *cur,
            Seam::Aligned => last_seam.unwrap_or(*cur),
            Seam::Rear => DVec2::new(boxes[k].center().x, boxes[k].max.y + 1e6),
        };
        let j = p
            .pts
            .iter()
            .enumerate()
            .map(|(j, q)| (j, q.distance_squared(target)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(0, |x| x.0);
        p.pts.rotate_left(j);
        p.widths.rotate_left(j);
        *last_seam = Some(p.pts[0]);
        let first = p.pts[0];
        p.pts.push(first);
        p.widths.push(p.widths[0]);
        *cur = first;
        out.push(p);
    }
}

/// Lines nearest-neighbour by either end, through a grid of their ends.
fn order_lines(g: Vec<Path>, cur: &mut DVec2, out: &mut Vec<Path>) {
    const CELL: f64 = 2.0;
    let key = |q: DVec2| ((q.x / CELL).floor() as i64, (q.y / CELL).floor() as i64);
    let mut entries = Vec::with_capacity(2 * g.len());
    for (i, p) in g.iter().enumerate() {
        entries.push((key(p.pts[0]), (i, false)));
        entries.push((key(p.pts[p.pts.len() - 1]), (i, true)));
    }
    // (a printed line leaves the grid, so every entry found is unprinted)
    let mut grid = Cells::new(&entries);
    let mut g: Vec<Option<Path>> = g.into_iter().map(Some).collect();
    let mut remaining = g.len();
    while remaining > 0 {
        let (cx, cy) = key(*cur);
        let mut best: Option<(f64, usize, bool)> = None;
        let mut r = 0i64;
        loop {
            for x in cx - r..=cx + r {
                for y in cy - r..=cy + r {
                    if (x - cx).abs() != r && (y - cy).abs() != r {
                        continue; // the ring only
                    }
                    for &(i, end) in grid.get(x, y) {
                        let Some(p) = g[i].as_ref() else { continue };
                        let q = if end {
                            p.pts[p.pts.len() - 1]
                        } else {
                            p.pts[0]
                        };
                        let d = q.distance_squared(*cur);
                        if best.is_none_or(|b| d < b.0) {
                            best = Some((d, i, end));
                        }
                    }
                }
            }
            // anything in a farther ring is at least r cells away
            if let Some(b) = best
                && b.0.sqrt() <= r as f64 * CELL
            {
                break;
            }
            r += 1;
            if r > 100_000 {
                break;
            }
        }
        let Some((_, i, end)) = best else { break };
        let Some(mut p) = g[i].take() else { break };
        remaining -= 1;
        let (a, b) = (key(p.pts[0]), key(p.pts[p.pts.len() - 1]));
        grid.remove(a.0, a.1, (i, false));
        grid.remove(b.0, b.1, (i, true));
        if end {
            p.pts.reverse();
            p.widths.reverse();
        }
        *cur = p.pts[p.pts.len() - 1];
        out.push(p);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::poly::ring_from_mm;

    fn square(x: f64, y: f64, s: f64) -> Polygon {
        crate::check::shapes::rect(x, y, s, s)
    }

    /// A part is a tile's only inside the tile's outline, not anywhere in
    /// its bounds: the right triangle (0, 0), (10, 0), (0, 10) holds a
    /// square at (1, 1) but not one at (7, 7), which its bounds do hold.
    /// A path goes with the part it starts in.
    #[test]
    fn a_part_in_a_tile_s_bounds_but_off_its_outline_is_no_tile_s() {
        let tri = objects(&[&[Polygon {
            outer: ring_from_mm(&[
                DVec2::new(0.0, 0.0),
                DVec2::new(10.0, 0.0),
                DVec2::new(0.0, 10.0),
            ]),
            holes: Vec::new(),
        }]]);
        assert_eq!(tri.len(), 1);
        // the 16-sided outline stands off the triangle by little: its
        // hypotenuse side is the triangle's own (a side every 22.5°)
        assert!(hull_distance(&tri[0].outline, DVec2::new(5.2, 5.2)) > 0.2);
        let region = [square(1.0, 1.0, 1.0), square(7.0, 7.0, 1.0)];
        let paths = [
            Path::uniform(
                Role::OuterWall,
                vec![DVec2::new(1.5, 1.5), DVec2::new(1.6, 1.5)],
                0.4,
                false,
            ),
            Path::uniform(
                Role::OuterWall,
                vec![DVec2::new(7.5, 7.5), DVec2::new(7.6, 7.5)],
                0.4,
                false,
            ),
        ];
        assert_eq!(label(&paths, &tri, &region), [Some(0), None]);
    }
}
