//! Garment pattern pieces: the outline of a piece drawn in a fashion CAD
//! program (DXF, the DXF-AAMA / ASTM exchange of garment systems) or in
//! a drawing program (SVG), read as the fabric region the tiles fill.
//!
//! Every closed loop of the file (or of its chosen layer or element) is
//! read, its curves flattened to the quality tolerance: the largest is
//! the piece's outline, the loops inside it are its holes (darts, button
//! holes). A loop inside a hole, or a second outline beside the first,
//! is a located error: the file holds more than one piece, and `layer`
//! (DXF) or `id` (SVG) names the one to use.
//!
//! Units come from the file: DXF's `$INSUNITS` (unitless drawings are
//! taken as mm), SVG's `width` and `height` with the `viewBox` (CSS
//! pixels are 1/96 in). An explicit `scale` (mm per drawing unit, or per
//! CSS pixel) overrides them. SVG's y axis points down; the piece is
//! turned up the right way, the page's lower left corner at (0, 0).

use std::path::Path;

use glam::DVec2;

use crate::geom::outline::{arc_steps, point_in_ring, signed_area};

/// A piece in mm: its outline counter-clockwise, its holes clockwise.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    pub outer: Vec<DVec2>,
    pub holes: Vec<Vec<DVec2>>,
}

/// Which reader a piece's file goes to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Dxf,
    Svg,
}

/// Why a piece could not be read: the key of the fabric it is told at
/// (`file`, `layer` or `id`), the message and what would be valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Bad {
    pub key: &'static str,
    pub message: String,
    pub help: String,
}

/// The piece a fabric region read, kept with the pattern.
pub type Piece = super::attached::Attached<Outline>;

impl super::attached::Brief for Outline {
    const NAME: &'static str = "Piece";
    fn brief(&self) -> String {
        format!("{} points, {} holes", self.outer.len(), self.holes.len())
    }
}

/// At most this many loops are kept from one file.
const MAX_LOOPS: usize = 10_000;

/// Ends closer than this, mm, meet (a loop is closed, two lines join).
const JOIN_MM: f64 = 1e-3;

/// What a file's chosen part held: its closed loops in mm, and what did
/// not close.
struct Found {
    loops: Vec<Vec<DVec2>>,
    open: usize,
    /// What `layer` or `id` may name: the file's layers, or the ids of
    /// its elements.
    names: Vec<String>,
}

impl Found {
    /// What a reader found: its `loops`, and the `open` polylines joined
    /// into loops where their ends meet ([`chain`]); at most
    /// [`MAX_LOOPS`] loops are kept.
    fn chained(mut loops: Vec<Vec<DVec2>>, open: Vec<Vec<DVec2>>, names: Vec<String>) -> Found {
        let (mut joined, open) = chain(open);
        loops.append(&mut joined);
        loops.truncate(MAX_LOOPS);
        Found { loops, open, names }
    }
}

/// Read the piece of `path`: of its layer (DXF) or element (SVG) `select`
/// when given, at `scale` mm per unit when given, curves within `tol` mm;
/// a piece that reaches further than `max` mm from the origin is refused.
pub fn read(
    path: &Path,
    format: Format,
    select: Option<&str>,
    scale: Option<f64>,
    tol: f64,
    max: f64,
) -> Result<Outline, Bad> {
    let name = path.display().to_string();
    let tol = if tol.is_finite() && tol > 0.0 {
        tol
    } else {
        0.02
    };
    let found = match format {
        Format::Dxf => dxf::read(path, &name, select, scale, tol)?,
        Format::Svg => svg::read(path, &name, select, scale, tol)?,
    };
    let (what, key) = match (format, select) {
        (Format::Dxf, Some(l)) => (format!("{name}, layer {l:?},"), "layer"),
        (Format::Svg, Some(i)) => (format!("{name}, element {i:?},"), "id"),
        _ => (name.clone(), "file"),
    };
    let o = classify(found, &what, key)?;
    // a piece as large as the largest fabric the other shapes allow, and
    // no further from the origin: a wrong unit shows here, not later as
    // a tile count or an overflow
    let far = o
        .outer
        .iter()
        .map(|q| q.abs().max_element())
        .fold(0.0, f64::max);
    if far.is_nan() || far > max {
        return Err(Bad {
            key: if scale.is_some() { "scale" } else { key },
            message: format!(
                "{what} reaches {far:.0} mm from the origin, beyond the {max:.0} mm a fabric may span"
            ),
            help: "check the drawing's units ($INSUNITS for DXF, width and height in mm for SVG), or give `scale = <mm per unit>`".into(),
        });
    }
    Ok(o)
}

/// The outline and holes of the loops found: the largest loop is the
/// outline, and every other must lie inside it and outside the rest.
fn classify(found: Found, what: &str, key: &'static str) -> Result<Outline, Bad> {
    let Found {
        loops,
        open,
        names: choices,
    } = found;
    let mut loops: Vec<(f64, Vec<DVec2>)> = loops
        .into_iter()
        .map(|mut l| {
            l.dedup_by(|a, b| a.distance(*b) < 1e-9);
            while l.len() > 1 && l[0].distance(l[l.len() - 1]) < 1e-9 {
                l.pop();
            }
            (signed_area(&l).abs(), l)
        })
        .filter(|(a, l)| l.len() >= 3 && *a > 1e-6)
        .collect();
    if loops.is_empty() {
        let open = match open {
            0 => String::new(),
            1 => " (one open line or curve, whose ends do not meet)".into(),
            n => format!(" ({n} open lines or curves, whose ends do not meet)"),
        };
        return Err(Bad {
            key,
            message: format!("{what} holds no closed outline{open}"),
            help: format!(
                "draw the piece's cut line as one closed polyline, spline or path (its ends meeting within 0.001 mm), or name the layer (DXF) or element id (SVG) that holds it{}",
                names(&choices)
            ),
        });
    }
    loops.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut it = loops.into_iter();
    let (_, mut outer) = it.next().expect("one loop at least");
    if signed_area(&outer) < 0.0 {
        outer.reverse();
    }
    let mut holes: Vec<Vec<DVec2>> = Vec::new();
    for (_, mut l) in it {
        let inside = l.iter().all(|q| point_in_ring(*q, &outer));
        if !inside {
            return Err(Bad {
                key,
                message: format!(
                    "{what} holds more than one piece: a closed outline at ({:.1}, {:.1}) mm lies outside the largest",
                    l[0].x, l[0].y
                ),
                help: format!(
                    "name the one piece to tile: `layer = \"…\"` for a DXF layer, `id = \"…\"` for an SVG element or group{}",
                    names(&choices)
                ),
            });
        }
        if holes.iter().any(|h| point_in_ring(l[0], h)) {
            return Err(Bad {
                key,
                message: format!(
                    "{what} has a closed outline at ({:.1}, {:.1}) mm inside a hole",
                    l[0].x, l[0].y
                ),
                help: "a piece's holes hold no fabric: remove the inner outline or name the piece's own layer or element".into(),
            });
        }
        if signed_area(&l) > 0.0 {
            l.reverse();
        }
        holes.push(l);
    }
    Ok(Outline { outer, holes })
}

/// `; its layers or ids: a, b, c` (at most 12), or nothing.
fn names(n: &[String]) -> String {
    if n.is_empty() {
        return String::new();
    }
    let more = if n.len() > 12 {
        format!(" and {} more", n.len() - 12)
    } else {
        String::new()
    };
    let shown: Vec<&str> = n.iter().take(12).map(String::as_str).collect();
    format!("; in the file: {}{more}", shown.join(", "))
}

/// Points along a quadratic or cubic Bézier from `p[0]` (left out) to its
/// last point, within `tol` of the curve: halved until its control points
/// lie within `tol` of the chord.
fn bezier(p: &[DVec2], tol: f64, out: &mut Vec<DVec2>) {
    fn flat(p: &[DVec2], tol: f64) -> bool {
        let (a, b) = (p[0], p[p.len() - 1]);
        let d = b - a;
        let len = d.length();
        p[1..p.len() - 1].iter().all(|q| {
            let off = if len < 1e-12 {
                q.distance(a)
            } else {
                d.perp_dot(*q - a).abs() / len
            };
            off <= tol
        })
    }
    fn split(p: &[DVec2]) -> (Vec<DVec2>, Vec<DVec2>) {
        // de Casteljau at t = 1/2
        let mut rows = vec![p.to_vec()];
        while rows[rows.len() - 1].len() > 1 {
            let r = &rows[rows.len() - 1];
            let next: Vec<DVec2> = r.windows(2).map(|w| (w[0] + w[1]) * 0.5).collect();
            rows.push(next);
        }
        let left = rows.iter().map(|r| r[0]).collect();
        let right = rows.iter().rev().map(|r| r[r.len() - 1]).collect();
        (left, right)
    }
    fn go(p: &[DVec2], tol: f64, depth: u32, out: &mut Vec<DVec2>) {
        if depth >= 16 || flat(p, tol) {
            out.push(p[p.len() - 1]);
        } else {
            let (l, r) = split(p);
            go(&l, tol, depth + 1, out);
            go(&r, tol, depth + 1, out);
        }
    }
    go(p, tol, 0, out);
}

/// Join open polylines whose ends meet into loops: the loops, and how
/// many pieces were left open.
fn chain(mut open: Vec<Vec<DVec2>>) -> (Vec<Vec<DVec2>>, usize) {
    let mut loops = Vec::new();
    let mut left = 0;
    while let Some(mut cur) = open.pop() {
        loop {
            let start = cur[0];
            let end = cur[cur.len() - 1];
            if cur.len() > 2 && start.distance(end) < JOIN_MM {
                loops.push(cur);
                break;
            }
            let next = open.iter().position(|o| {
                o[0].distance(end) < JOIN_MM || o[o.len() - 1].distance(end) < JOIN_MM
            });
            match next {
                Some(k) => {
                    let mut o = open.swap_remove(k);
                    if o[0].distance(end) >= JOIN_MM {
                        o.reverse();
                    }
                    cur.extend(o.into_iter().skip(1));
                }
                None => {
                    left += 1;
                    break;
                }
            }
        }
    }
    (loops, left)
}

mod dxf {
    use std::path::Path;

    use dxf::entities::{Entity, EntityType};
    use dxf::enums::Units;
    use glam::{DAffine2, DVec2};

    use super::{Bad, Found, JOIN_MM, MAX_LOOPS, arc_steps};

    /// mm per drawing unit of `$INSUNITS`; unitless drawings are mm.
    fn unit_mm(u: Units) -> Option<f64> {
        Some(match u {
            Units::Unitless | Units::Millimeters => 1.0,
            Units::Inches => 25.4,
            Units::Feet => 304.8,
            Units::Yards => 914.4,
            Units::Centimeters => 10.0,
            Units::Decimeters => 100.0,
            Units::Meters => 1000.0,
            Units::Microns => 1e-3,
            Units::Mils => 0.0254,
            Units::USSurveyInch => 25.400_050_8,
            Units::USSurveyFeet => 304.800_609_6,
            _ => return None,
        })
    }

    pub(super) fn read(
        path: &Path,
        name: &str,
        layer: Option<&str>,
        scale: Option<f64>,
        tol: f64,
    ) -> Result<Found, Bad> {
        let drawing = dxf::Drawing::load_file(path).map_err(|e| Bad {
            key: "file",
            message: format!("cannot read the DXF file {name}: {e}"),
            help: "a DXF drawing (ASCII or binary) holding the piece's outline, its path relative to the pattern's folder".into(),
        })?;
        let units = drawing.header.default_drawing_units;
        let mm = match scale {
            Some(s) => s,
            None => unit_mm(units).ok_or_else(|| Bad {
                key: "file",
                message: format!("{name} is drawn in {units:?}, which is no unit of a garment"),
                help: "give `scale = <mm per drawing unit>` in [tiling.fabric]".into(),
            })?,
        };
        let mut r = Reader {
            drawing: &drawing,
            layer,
            tol: tol / mm,
            loops: Vec::new(),
            open: Vec::new(),
            layers: Vec::new(),
            depth: 0,
        };
        for e in drawing.entities() {
            r.entity(e, DAffine2::IDENTITY, None);
        }
        r.layers.sort();
        if let Some(l) = layer
            && !r.layers.iter().any(|x| x == l)
        {
            return Err(Bad {
                key: "layer",
                message: format!("{name} has no entities on the layer {l:?}"),
                help: if r.layers.is_empty() {
                    "the drawing holds no lines or curves".into()
                } else {
                    format!("its layers: {}", r.layers.join(", "))
                },
            });
        }
        let mut found = Found::chained(r.loops, r.open, r.layers);
        for l in &mut found.loops {
            for q in l.iter_mut() {
                *q *= mm;
            }
        }
        Ok(found)
    }

    struct Reader<'a> {
        drawing: &'a dxf::Drawing,
        layer: Option<&'a str>,
        /// The tolerance in drawing units.
        tol: f64,
        loops: Vec<Vec<DVec2>>,
        open: Vec<Vec<DVec2>>,
        /// Every layer an entity was found on.
        layers: Vec<String>,
        depth: u32,
    }

    /// The x axis of an object's own coordinates (OCS) turned round when
    /// its extrusion points down (DXF's arbitrary axis rule for ±z).
    fn ocs(normal_z: f64) -> DAffine2 {
        if normal_z < 0.0 {
            DAffine2::from_scale(DVec2::new(-1.0, 1.0))
        } else {
            DAffine2::IDENTITY
        }
    }

    impl Reader<'_> {
        /// One entity through `to` (the inserts it is in), on `inherited`
        /// (the insert's layer, for a block's entities on layer 0).
        fn entity(&mut self, e: &Entity, to: DAffine2, inherited: Option<&str>) {
            let own = e.common.layer.as_str();
            let layer = match inherited {
                Some(l) if own == "0" => l,
                _ => own,
            }
            .to_string();
            if let EntityType::Insert(ins) = &e.specific {
                self.insert(ins, to, &layer);
                return;
            }
            let wanted = self.layer.is_none_or(|l| l == layer);
            if !self.layers.contains(&layer) {
                self.layers.push(layer);
            }
            if !wanted || self.loops.len() + self.open.len() > MAX_LOOPS {
                return;
            }
            let tol = self.tol;
            let p2 = |p: &dxf::Point| DVec2::new(p.x, p.y);
            let (pts, closed): (Vec<DVec2>, bool) = match &e.specific {
                EntityType::Line(l) => (vec![p2(&l.p1), p2(&l.p2)], false),
                EntityType::LwPolyline(l) => {
                    let v: Vec<(DVec2, f64)> = l
                        .vertices
                        .iter()
                        .map(|v| (DVec2::new(v.x, v.y), v.bulge))
                        .collect();
                    let f = ocs(l.extrusion_direction.z);
                    let pts = bulged(&v, l.is_closed(), tol);
                    (
                        pts.into_iter().map(|q| f.transform_point2(q)).collect(),
                        l.is_closed(),
                    )
                }
                EntityType::Polyline(l) => {
                    let v: Vec<(DVec2, f64)> =
                        l.vertices().map(|v| (p2(&v.location), v.bulge)).collect();
                    let f = ocs(l.normal.z);
                    let pts = bulged(&v, l.is_closed(), tol);
                    (
                        pts.into_iter().map(|q| f.transform_point2(q)).collect(),
                        l.is_closed(),
                    )
                }
                EntityType::Circle(c) => {
                    let f = ocs(c.normal.z);
                    let pts = arc(p2(&c.center), c.radius, 0.0, 360.0, tol);
                    (
                        pts.into_iter().map(|q| f.transform_point2(q)).collect(),
                        true,
                    )
                }
                EntityType::Arc(a) => {
                    let f = ocs(a.normal.z);
                    let mut end = a.end_angle;
                    while end <= a.start_angle {
                        end += 360.0;
                    }
                    let pts = arc(p2(&a.center), a.radius, a.start_angle, end, tol);
                    (
                        pts.into_iter().map(|q| f.transform_point2(q)).collect(),
                        false,
                    )
                }
                EntityType::Ellipse(el) => {
                    let major = DVec2::new(el.major_axis.x, el.major_axis.y);
                    let minor = major.perp() * el.minor_axis_ratio;
                    let (t0, mut t1) = (el.start_parameter, el.end_parameter);
                    while t1 <= t0 {
                        t1 += std::f64::consts::TAU;
                    }
                    let full = (t1 - t0 - std::f64::consts::TAU).abs() < 1e-9;
                    let n = arc_steps(major.length(), t1 - t0, tol).max(8);
                    let c = p2(&el.center);
                    let mut pts: Vec<DVec2> = (0..=n)
                        .map(|k| {
                            let t = t0 + (t1 - t0) * k as f64 / n as f64;
                            c + major * t.cos() + minor * t.sin()
                        })
                        .collect();
                    if el.normal.z < 0.0 {
                        // its parameter runs clockwise seen from above
                        for q in &mut pts {
                            let d = *q - c;
                            let along = d.dot(major) / major.length_squared();
                            *q = c + major * along - (d - major * along);
                        }
                    }
                    if full {
                        pts.pop();
                    }
                    (pts, full)
                }
                EntityType::Spline(s) => spline(s, tol),
                _ => return,
            };
            let pts: Vec<DVec2> = pts.into_iter().map(|q| to.transform_point2(q)).collect();
            if pts.len() < 2 || pts.iter().any(|q| !q.is_finite()) {
                return;
            }
            let ends_meet = pts[0].distance(pts[pts.len() - 1]) < JOIN_MM;
            if closed || (pts.len() > 2 && ends_meet) {
                self.loops.push(pts);
            } else {
                self.open.push(pts);
            }
        }

        /// A block's entities where an insert places them (with its rows
        /// and columns).
        fn insert(&mut self, ins: &dxf::entities::Insert, to: DAffine2, layer: &str) {
            if self.depth > 16 {
                return;
            }
            let Some(block) = self.drawing.blocks().find(|b| b.name == ins.name) else {
                return;
            };
            let base = DVec2::new(block.base_point.x, block.base_point.y);
            let (sx, sy) = (ins.x_scale_factor, ins.y_scale_factor);
            let rot = ins.rotation.to_radians();
            let place = ocs(ins.extrusion_direction.z)
                * DAffine2::from_translation(DVec2::new(ins.location.x, ins.location.y))
                * DAffine2::from_angle(rot);
            self.depth += 1;
            for row in 0..ins.row_count.max(1) {
                for col in 0..ins.column_count.max(1) {
                    let cell = DVec2::new(
                        col as f64 * ins.column_spacing,
                        row as f64 * ins.row_spacing,
                    );
                    let t = to
                        * place
                        * DAffine2::from_translation(cell)
                        * DAffine2::from_scale(DVec2::new(sx, sy))
                        * DAffine2::from_translation(-base);
                    for e in &block.entities {
                        self.entity(e, t, Some(layer));
                    }
                }
            }
            self.depth -= 1;
        }
    }

    /// An arc about `c` of radius `r` from `a0` to `a1` degrees
    /// (counter-clockwise), both ends in; a whole circle leaves its end
    /// (the start) out.
    fn arc(c: DVec2, r: f64, a0: f64, a1: f64, tol: f64) -> Vec<DVec2> {
        let sweep = (a1 - a0).to_radians();
        let full = (a1 - a0 - 360.0).abs() < 1e-9;
        let n = arc_steps(r, sweep, tol).max(if full { 8 } else { 1 });
        let last = if full { n - 1 } else { n };
        (0..=last)
            .map(|k| c + DVec2::from_angle(a0.to_radians() + sweep * k as f64 / n as f64) * r)
            .collect()
    }

    /// A polyline's points with each bulged segment (bulge = tan of a
    /// quarter of the arc's sweep, positive counter-clockwise) as an arc.
    fn bulged(v: &[(DVec2, f64)], closed: bool, tol: f64) -> Vec<DVec2> {
        let n = v.len();
        let mut out = Vec::with_capacity(n);
        let segs = if closed { n } else { n.saturating_sub(1) };
        if n == 0 {
            return out;
        }
        out.push(v[0].0);
        for i in 0..segs {
            let (a, bulge) = v[i];
            let b = v[(i + 1) % n].0;
            if bulge.abs() > 1e-12 && a.distance(b) > 1e-12 {
                let sweep = 4.0 * bulge.atan();
                let chord = b - a;
                let half = chord.length() * 0.5;
                let r = half / (sweep * 0.5).sin().abs();
                // the centre lies off the chord's middle, to the left for a
                // counter-clockwise arc of less than a half turn
                let h = r * (sweep * 0.5).cos();
                let side = if sweep > 0.0 { 1.0 } else { -1.0 };
                let c = (a + b) * 0.5 + chord.normalize().perp() * h * side;
                let a0 = (a - c).to_angle();
                let steps = arc_steps(r, sweep, tol);
                for k in 1..steps {
                    out.push(c + DVec2::from_angle(a0 + sweep * k as f64 / steps as f64) * r);
                }
            }
            out.push(b);
        }
        if closed {
            // the last segment came back to the start
            out.pop();
        }
        out
    }

    /// A spline's points: its (rational) B-spline through its control
    /// points, or through its fit points when it has no control points;
    /// and whether it is closed.
    fn spline(s: &dxf::entities::Spline, tol: f64) -> (Vec<DVec2>, bool) {
        let ctrl: Vec<DVec2> = s
            .control_points
            .iter()
            .map(|p| DVec2::new(p.x, p.y))
            .collect();
        let closed = s.is_closed() || s.is_periodic();
        let p = s.degree_of_curve.max(1) as usize;
        let knots = &s.knot_values;
        if ctrl.len() <= p || knots.len() != ctrl.len() + p + 1 {
            // fit points alone: the polyline through them
            let fit: Vec<DVec2> = s.fit_points.iter().map(|q| DVec2::new(q.x, q.y)).collect();
            return (fit, closed);
        }
        let w: Vec<f64> = if s.weight_values.len() == ctrl.len() {
            s.weight_values.clone()
        } else {
            vec![1.0; ctrl.len()]
        };
        let at = |t: f64| de_boor(t, p, knots, &ctrl, &w);
        let lo = knots[p];
        // every knot span, then halved where the curve strays from the chord
        let mut ts: Vec<f64> = knots[p..=ctrl.len()].to_vec();
        ts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let mut out = vec![at(lo)];
        for w in ts.windows(2) {
            refine(&at, w[0], w[1], tol, 0, &mut out);
        }
        (out, closed)
    }

    /// Points from `at(t0)` (left out) to `at(t1)`, halving the span
    /// while its middle (or quarters) lie more than `tol` off the chord.
    fn refine(
        at: &dyn Fn(f64) -> DVec2,
        t0: f64,
        t1: f64,
        tol: f64,
        depth: u32,
        out: &mut Vec<DVec2>,
    ) {
        let (a, b) = (at(t0), at(t1));
        let off = |t: f64| {
            let q = at(t);
            let d = b - a;
            let len = d.length();
            if len < 1e-12 {
                q.distance(a)
            } else {
                d.perp_dot(q - a).abs() / len
            }
        };
        let tm = 0.5 * (t0 + t1);
        let straight = off(tm) <= tol && off(0.5 * (t0 + tm)) <= tol && off(0.5 * (tm + t1)) <= tol;
        if depth >= 16 || (depth >= 1 && straight) {
            out.push(b);
        } else {
            refine(at, t0, tm, tol, depth + 1, out);
            refine(at, tm, t1, tol, depth + 1, out);
        }
    }

    /// The point at `t` of a rational B-spline of degree `p` (de Boor's
    /// algorithm in homogeneous coordinates).
    fn de_boor(t: f64, p: usize, knots: &[f64], ctrl: &[DVec2], w: &[f64]) -> DVec2 {
        let n = ctrl.len();
        let t = t.clamp(knots[p], knots[n]);
        // the span k with knots[k] <= t < knots[k + 1], the last one at the end
        let mut k = p;
        while k + 1 < n && knots[k + 1] <= t {
            k += 1;
        }
        let mut d: Vec<(DVec2, f64)> = (0..=p)
            .map(|j| {
                let i = j + k - p;
                (ctrl[i] * w[i], w[i])
            })
            .collect();
        for r in 1..=p {
            for j in (r..=p).rev() {
                let i = j + k - p;
                let den = knots[i + p + 1 - r] - knots[i];
                let a = if den.abs() < 1e-300 {
                    0.0
                } else {
                    (t - knots[i]) / den
                };
                d[j] = (
                    d[j - 1].0 * (1.0 - a) + d[j].0 * a,
                    d[j - 1].1 * (1.0 - a) + d[j].1 * a,
                );
            }
        }
        let (q, wt) = d[p];
        if wt.abs() < 1e-300 { q } else { q / wt }
    }

    #[cfg(test)]
    mod tests {
        use super::*;
        use dxf::entities::{Circle, Insert, Spline};

        /// A bulge of 1 is a half turn counter-clockwise, -1 clockwise:
        /// from (1, 0) to (-1, 0) over (0, 1), or under through (0, -1).
        #[test]
        fn a_bulge_turns_the_way_its_sign_says() {
            for (bulge, top) in [(1.0, 1.0), (-1.0, -1.0)] {
                let v = [(DVec2::new(1.0, 0.0), bulge), (DVec2::new(-1.0, 0.0), 0.0)];
                let pts = bulged(&v, false, 0.001);
                assert!(pts.len() > 20);
                assert_eq!(pts[0], DVec2::new(1.0, 0.0));
                assert_eq!(pts[pts.len() - 1], DVec2::new(-1.0, 0.0));
                for q in &pts {
                    assert!((q.length() - 1.0).abs() < 1e-12, "{q} is on the circle");
                    assert!(q.y * top >= -1e-12, "{q} on the {top} side");
                }
                // the chords stand off the arc by at most the tolerance
                for w in pts.windows(2) {
                    assert!(1.0 - ((w[0] + w[1]) * 0.5).length() <= 0.001 + 1e-12);
                }
            }
            // a quarter bulge, tan(22.5°) = 0.4142: a quarter turn about
            // (0, 0) from (1, 0) to (0, 1)
            let v = [
                (DVec2::new(1.0, 0.0), (22.5f64).to_radians().tan()),
                (DVec2::new(0.0, 1.0), 0.0),
            ];
            let pts = bulged(&v, false, 0.001);
            assert!(pts.iter().all(|q| (q.length() - 1.0).abs() < 1e-9));
        }

        /// A clamped quadratic B-spline with one span is its Bézier: at
        /// t = ½ the control points (0, 0) (1, 2) (2, 0) give (1, 1). With
        /// the weights 1, √½, 1 on (1, 0) (1, 1) (0, 1) it is the quarter
        /// circle, every point 1 from the origin.
        #[test]
        fn de_boor_matches_the_bezier_and_the_rational_circle() {
            let k = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
            let c = [
                DVec2::new(0.0, 0.0),
                DVec2::new(1.0, 2.0),
                DVec2::new(2.0, 0.0),
            ];
            let q = de_boor(0.5, 2, &k, &c, &[1.0; 3]);
            assert!(q.distance(DVec2::new(1.0, 1.0)) < 1e-12, "{q}");
            let c = [
                DVec2::new(1.0, 0.0),
                DVec2::new(1.0, 1.0),
                DVec2::new(0.0, 1.0),
            ];
            let w = [1.0, std::f64::consts::FRAC_1_SQRT_2, 1.0];
            for t in [0.0, 0.1, 0.37, 0.5, 0.9, 1.0] {
                let q = de_boor(t, 2, &k, &c, &w);
                assert!((q.length() - 1.0).abs() < 1e-12, "t = {t}: {q}");
            }
            // the spline entity: a closed rational quadratic of four
            // quarter circles, flattened within the tolerance
            let mut s = Spline {
                degree_of_curve: 2,
                knot_values: vec![0.0, 0.0, 0.0, 1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 4.0, 4.0, 4.0],
                ..Default::default()
            };
            let h = std::f64::consts::FRAC_1_SQRT_2;
            for (x, y, wt) in [
                (1.0, 0.0, 1.0),
                (1.0, 1.0, h),
                (0.0, 1.0, 1.0),
                (-1.0, 1.0, h),
                (-1.0, 0.0, 1.0),
                (-1.0, -1.0, h),
                (0.0, -1.0, 1.0),
                (1.0, -1.0, h),
                (1.0, 0.0, 1.0),
            ] {
                s.control_points.push(dxf::Point::new(x, y, 0.0));
                s.weight_values.push(wt);
            }
            let (pts, _) = spline(&s, 0.001);
            assert!(pts[0].distance(pts[pts.len() - 1]) < 1e-12, "it closes");
            for w in pts.windows(2) {
                assert!((w[0].length() - 1.0).abs() < 1e-12);
                assert!(1.0 - ((w[0] + w[1]) * 0.5).length() <= 0.001 + 1e-9);
            }
        }

        /// An insert places its block's entities: moved by the block's
        /// base point, scaled, turned, then moved to its place; the rows
        /// and columns repeat it; entities on layer 0 take the insert's
        /// layer.
        #[test]
        fn an_insert_scales_turns_and_places_its_block() {
            let mut d = dxf::Drawing::new();
            let mut circle = Entity::new(EntityType::Circle(Circle {
                center: dxf::Point::new(3.0, 1.0, 0.0),
                radius: 1.0,
                ..Default::default()
            }));
            circle.common.layer = "0".into();
            d.add_block(dxf::Block {
                name: "B".into(),
                base_point: dxf::Point::new(1.0, 1.0, 0.0),
                entities: vec![circle],
                ..Default::default()
            });
            let mut ins = Entity::new(EntityType::Insert(Insert {
                name: "B".into(),
                location: dxf::Point::new(10.0, 0.0, 0.0),
                x_scale_factor: 2.0,
                y_scale_factor: 2.0,
                rotation: 90.0,
                column_count: 2,
                column_spacing: 5.0,
                ..Default::default()
            }));
            ins.common.layer = "CUT".into();
            let mut r = Reader {
                drawing: &d,
                layer: Some("CUT"),
                tol: 0.001,
                loops: Vec::new(),
                open: Vec::new(),
                layers: Vec::new(),
                depth: 0,
            };
            r.entity(&ins, DAffine2::IDENTITY, None);
            assert_eq!(r.layers, vec!["CUT".to_string()]);
            assert_eq!(r.loops.len(), 2);
            // the centre (3, 1) less the base (1, 1) is (2, 0); doubled
            // (4, 0); a quarter turn (0, 4); at (10, 0): (10, 4), radius
            // 2. The next column is 5 along the turned x axis: (10, 9).
            for (l, want) in r
                .loops
                .iter()
                .zip([DVec2::new(10.0, 4.0), DVec2::new(10.0, 9.0)])
            {
                let c = l.iter().copied().sum::<DVec2>() / l.len() as f64;
                assert!(c.distance(want) < 1e-9, "{c} is not {want}");
                assert!(l.iter().all(|q| (q.distance(want) - 2.0).abs() < 1e-9));
            }
        }

        #[test]
        fn drawing_units_are_taken_to_mm() {
            assert_eq!(unit_mm(Units::Inches), Some(25.4));
            assert_eq!(unit_mm(Units::Centimeters), Some(10.0));
            assert_eq!(unit_mm(Units::Unitless), Some(1.0));
            assert_eq!(unit_mm(Units::LightYears), None);
        }
    }
}

mod svg {
    use std::path::Path;

    use glam::DVec2;
    use usvg::tiny_skia_path::PathSegment;

    use super::{Bad, Found, JOIN_MM, MAX_LOOPS, bezier};

    /// mm per CSS pixel.
    const PX_MM: f64 = 25.4 / 96.0;

    pub(super) fn read(
        path: &Path,
        name: &str,
        id: Option<&str>,
        scale: Option<f64>,
        tol: f64,
    ) -> Result<Found, Bad> {
        let data = std::fs::read(path).map_err(|e| Bad {
            key: "file",
            message: format!("cannot read the SVG file {name}: {e}"),
            help: "an SVG drawing holding the piece's outline, its path relative to the pattern's folder".into(),
        })?;
        let tree = usvg::Tree::from_data(
            &data,
            &usvg::Options::default(),
            &usvg::Resolvers::default(),
        )
        .map_err(|e| Bad {
            key: "file",
            message: format!("cannot read the SVG file {name}: {e}"),
            help: "an SVG drawing (as Inkscape or Illustrator save it) holding the piece's outline"
                .into(),
        })?;
        let k = scale.unwrap_or(PX_MM);
        let height = tree.size().height() as f64;
        let to_mm = |q: DVec2| DVec2::new(q.x * k, (height - q.y) * k);
        let mut w = Walk {
            to_mm: &to_mm,
            tol_px: tol / k,
            loops: Vec::new(),
            open: Vec::new(),
        };
        let mut ids = Vec::new();
        ids_of(tree.root(), &mut ids);
        match id {
            Some(id) => match tree.node_by_id(id) {
                Some(n) => w.node(n),
                None => {
                    return Err(Bad {
                        key: "id",
                        message: format!("{name} has no element with id {id:?}"),
                        help: if ids.is_empty() {
                            "the drawing's elements have no ids: give one to the piece's path or group".into()
                        } else {
                            format!("an id of a path or group{}", super::names(&ids))
                        },
                    });
                }
            },
            None => {
                for n in tree.root().children() {
                    w.node(n);
                }
            }
        }
        Ok(Found::chained(w.loops, w.open, ids))
    }

    fn ids_of(g: &usvg::Group, out: &mut Vec<String>) {
        for n in g.children() {
            if !n.id().is_empty() {
                out.push(n.id().to_string());
            }
            if let usvg::Node::Group(c) = n {
                ids_of(c, out);
            }
        }
    }

    struct Walk<'a> {
        /// Canvas pixels to mm.
        to_mm: &'a dyn Fn(DVec2) -> DVec2,
        tol_px: f64,
        loops: Vec<Vec<DVec2>>,
        open: Vec<Vec<DVec2>>,
    }

    impl Walk<'_> {
        fn node(&mut self, n: &usvg::Node) {
            match n {
                usvg::Node::Group(g) => {
                    for c in g.children() {
                        self.node(c);
                    }
                }
                usvg::Node::Path(p)
                    if p.is_visible() && self.loops.len() + self.open.len() < MAX_LOOPS =>
                {
                    self.path(p)
                }
                _ => {}
            }
        }

        /// Each subpath of a path: flattened in the path's own units
        /// (the tolerance scaled to them), then placed on the canvas and
        /// taken to mm.
        fn path(&mut self, p: &usvg::Path) {
            let ts = p.abs_transform();
            let s = ((ts.sx * ts.sy - ts.kx * ts.ky).abs() as f64)
                .sqrt()
                .max(1e-9);
            let tol = self.tol_px / s;
            let place = |q: DVec2| {
                let mut t = usvg::tiny_skia_path::Point::from_xy(q.x as f32, q.y as f32);
                ts.map_point(&mut t);
                (self.to_mm)(DVec2::new(t.x as f64, t.y as f64))
            };
            let mut subpaths: Vec<(Vec<DVec2>, bool)> = Vec::new();
            let mut cur: Vec<DVec2> = Vec::new();
            for seg in p.data().segments() {
                match seg {
                    PathSegment::MoveTo(q) => {
                        if cur.len() >= 2 {
                            subpaths.push((std::mem::take(&mut cur), false));
                        }
                        cur = vec![v(q)];
                    }
                    PathSegment::LineTo(q) => cur.push(v(q)),
                    PathSegment::QuadTo(a, b) => {
                        let from = cur.last().copied().unwrap_or(v(a));
                        bezier(&[from, v(a), v(b)], tol, &mut cur);
                    }
                    PathSegment::CubicTo(a, b, c) => {
                        let from = cur.last().copied().unwrap_or(v(a));
                        bezier(&[from, v(a), v(b), v(c)], tol, &mut cur);
                    }
                    PathSegment::Close => {
                        let start = cur.first().copied();
                        if cur.len() >= 2 {
                            subpaths.push((std::mem::take(&mut cur), true));
                        }
                        // a path goes on from the closed subpath's start
                        cur = start.into_iter().collect();
                    }
                }
            }
            if cur.len() >= 2 {
                subpaths.push((cur, false));
            }
            for (pts, closed) in subpaths {
                let mm: Vec<DVec2> = pts.into_iter().map(place).collect();
                let meet = mm[0].distance(mm[mm.len() - 1]) < JOIN_MM;
                if closed || (mm.len() > 2 && meet) {
                    self.loops.push(mm);
                } else {
                    self.open.push(mm);
                }
            }
        }
    }

    fn v(q: usvg::tiny_skia_path::Point) -> DVec2 {
        DVec2::new(q.x as f64, q.y as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x: f64, y: f64, s: f64) -> Vec<DVec2> {
        vec![
            DVec2::new(x, y),
            DVec2::new(x + s, y),
            DVec2::new(x + s, y + s),
            DVec2::new(x, y + s),
        ]
    }

    /// Lines whose ends meet, in any direction, close into one loop; a
    /// line left over is open.
    #[test]
    fn lines_join_into_loops_whatever_their_direction() {
        let (a, b, c) = (
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(1.0, 3.0),
        );
        let lines = vec![
            vec![a, b],
            vec![c, b],
            vec![c, a + DVec2::splat(1e-4)],
            vec![DVec2::new(5.0, 5.0), DVec2::new(6.0, 5.0)],
        ];
        let (loops, open) = chain(lines);
        assert_eq!(open, 1);
        assert_eq!(loops.len(), 1);
        let l = &loops[0];
        assert_eq!(l.len(), 4, "{l:?}");
        assert!((signed_area(&l[..3]).abs() - 3.0).abs() < 1e-3);
    }

    /// A cubic's flattened points lie on it, and each chord's middle
    /// stands off it by no more than the tolerance: the quarter circle
    /// of radius 10 (control points 0.5523 r along the tangents) is
    /// within 0.0027 of the circle itself.
    #[test]
    fn a_bezier_is_flattened_within_the_tolerance() {
        let k = 0.552_284_75 * 10.0;
        let p = [
            DVec2::new(10.0, 0.0),
            DVec2::new(10.0, k),
            DVec2::new(k, 10.0),
            DVec2::new(0.0, 10.0),
        ];
        for tol in [0.1, 0.01] {
            let mut out = vec![p[0]];
            bezier(&p, tol, &mut out);
            assert_eq!(out[out.len() - 1], p[3]);
            for w in out.windows(2) {
                let mid = (w[0] + w[1]) * 0.5;
                assert!(10.0 - mid.length() <= tol + 0.003, "{tol}: {mid}");
            }
            // fewer chords would stand off by more
            let n = out.len() - 1;
            let sag = 10.0 * (1.0 - (std::f64::consts::FRAC_PI_4 / (n as f64 / 2.0)).cos());
            assert!(sag > tol * 0.25, "{tol}: {n} chords are too many");
        }
    }

    /// The largest loop is the outline, counter-clockwise; the loops in
    /// it are holes, clockwise; one beside it or inside a hole is refused.
    #[test]
    fn the_largest_loop_is_the_outline_and_the_loops_in_it_holes() {
        let mut hole = square(2.0, 2.0, 1.0);
        hole.reverse();
        let found = |loops: Vec<Vec<DVec2>>| Found {
            loops,
            open: 0,
            names: vec!["CUT".into()],
        };
        let o = classify(
            found(vec![hole.clone(), square(0.0, 0.0, 10.0)]),
            "f",
            "file",
        )
        .unwrap();
        assert!(signed_area(&o.outer) > 0.0);
        assert_eq!(o.holes.len(), 1);
        assert!(signed_area(&o.holes[0]) < 0.0);
        // beside it
        let e = classify(
            found(vec![square(0.0, 0.0, 10.0), square(20.0, 0.0, 1.0)]),
            "f",
            "file",
        )
        .unwrap_err();
        assert!(e.message.contains("more than one piece"), "{}", e.message);
        assert!(e.help.contains("in the file: CUT"), "{}", e.help);
        // inside a hole
        let e = classify(
            found(vec![
                square(0.0, 0.0, 10.0),
                square(2.0, 2.0, 4.0),
                square(3.0, 3.0, 1.0),
            ]),
            "f",
            "file",
        )
        .unwrap_err();
        assert!(e.message.contains("inside a hole"), "{}", e.message);
        // nothing closed
        let e = classify(
            Found {
                loops: vec![],
                open: 2,
                names: vec![],
            },
            "f",
            "layer",
        )
        .unwrap_err();
        assert_eq!(e.key, "layer");
        assert!(
            e.message.contains("2 open lines or curves"),
            "{}",
            e.message
        );
    }
}
