//! A garment piece from DXF: the DXF-AAMA / ASTM exchange of garment
//! systems, or any drawing of closed loops.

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

/// The layer of a piece's cut line in DXF-AAMA (ASTM D6673), the
/// `layer` a piece chosen by name is read from unless it says otherwise.
pub const AAMA_CUT: &str = "1";

/// A drawing read once, with its mm per unit and the name its messages
/// give it.
pub(super) struct Opened {
    drawing: dxf::Drawing,
    mm: f64,
    name: String,
}

/// The drawing of `path` (`name` in messages), at `scale` mm per unit
/// when given, else its own units.
pub(super) fn open(path: &Path, name: &str, scale: Option<f64>) -> Result<Opened, Bad> {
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
    Ok(Opened {
        drawing,
        mm,
        name: name.to_string(),
    })
}

/// A piece of a garment file: a block placed by an INSERT of the
/// drawing's own entities (one per piece, as garment CAD exports them),
/// with the name its "Piece Name:" text gives, if any.
#[derive(Clone, Debug)]
pub(super) struct Named {
    /// The INSERT's index among the drawing's entities.
    at: usize,
    pub block: String,
    pub label: Option<String>,
}

/// The pieces of a drawing, in its order.
fn pieces(drawing: &dxf::Drawing) -> Vec<Named> {
    let text_of = |e: &Entity| match &e.specific {
        EntityType::Text(t) => Some(t.value.clone()),
        EntityType::MText(t) => Some(t.text.clone()),
        _ => None,
    };
    drawing
        .entities()
        .enumerate()
        .filter_map(|(at, e)| match &e.specific {
            EntityType::Insert(ins) => {
                let block = drawing.blocks().find(|b| b.name == ins.name)?;
                let label = block.entities.iter().filter_map(text_of).find_map(|t| {
                    let (k, v) = t.split_once(':')?;
                    (k.trim().eq_ignore_ascii_case("piece name") && !v.trim().is_empty())
                        .then(|| v.trim().to_string())
                });
                Some(Named {
                    at,
                    block: ins.name.clone(),
                    label,
                })
            }
            _ => None,
        })
        .collect()
}

/// The piece called `want`: by its block's name, else by its "Piece
/// Name:" text.
fn find<'a>(all: &'a [Named], want: &str) -> Option<&'a Named> {
    all.iter()
        .find(|n| n.block == want)
        .or_else(|| all.iter().find(|n| n.label.as_deref() == Some(want)))
}

/// The names a piece may be chosen by, for a message: each block, with
/// its "Piece Name:" where it differs.
fn piece_names(all: &[Named]) -> String {
    all.iter()
        .map(|n| match &n.label {
            Some(l) if *l != n.block => format!("{} (\"{l}\")", n.block),
            _ => n.block.clone(),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The names of the drawing's pieces, for a message (None when it has
/// none).
pub(super) fn names(d: &Opened) -> Option<String> {
    let all = pieces(&d.drawing);
    (!all.is_empty()).then(|| piece_names(&all))
}

/// The loops of the drawing (of its `layer` when given), or of its
/// piece `piece` (by block name or "Piece Name:" text) on `layer`, by
/// default [`AAMA_CUT`].
pub(super) fn read(
    d: &Opened,
    layer: Option<&str>,
    piece: Option<&str>,
    tol: f64,
) -> Result<Found, Bad> {
    let (drawing, mm, name) = (&d.drawing, d.mm, d.name.as_str());
    let only = match piece {
        None => None,
        Some(want) => {
            let all = pieces(drawing);
            match find(&all, want) {
                Some(n) => Some(n.clone()),
                None => {
                    return Err(Bad {
                        key: "piece",
                        message: format!("{name} has no piece called {want:?}"),
                        help: if all.is_empty() {
                            "the drawing places no blocks, so it has no named pieces: choose its outline by `layer` alone".into()
                        } else {
                            format!(
                                "piece = one of {} (`tessera info {name}` lists them)",
                                piece_names(&all)
                            )
                        },
                    });
                }
            }
        }
    };
    let layer = layer.or(only.as_ref().map(|_| AAMA_CUT));
    let mut r = Reader::new(drawing, layer, tol / mm);
    match &only {
        Some(n) => {
            if let Some(e) = drawing.entities().nth(n.at) {
                r.entity(e, DAffine2::IDENTITY, None);
            }
        }
        None => {
            for e in drawing.entities() {
                r.entity(e, DAffine2::IDENTITY, None);
            }
        }
    }
    r.layers.sort();
    if let Some(l) = layer
        && !r.layers.iter().any(|x| x == l)
    {
        let whose = only.as_ref().map_or(name.to_string(), |n| {
            format!("the piece {} of {name}", n.block)
        });
        return Err(Bad {
            key: "layer",
            message: format!("{whose} has no entities on the layer {l:?}"),
            help: if r.layers.is_empty() {
                "the drawing holds no lines or curves".into()
            } else {
                format!("its layers: {}", r.layers.join(", "))
            },
        });
    }
    Ok(r.found(mm))
}

/// The layer of a piece's grain line in DXF-AAMA.
pub const AAMA_GRAIN: &str = "7";

/// The open lines of the piece `piece` on `layer`, mm: its grain line
/// on [`AAMA_GRAIN`], its notches on [`AAMA_NOTCH`]. None when the
/// drawing has no such piece.
pub(super) fn lines(d: &Opened, piece: &str, layer: &str) -> Option<Vec<Vec<DVec2>>> {
    let all = pieces(&d.drawing);
    let n = find(&all, piece)?;
    let mut r = Reader::new(&d.drawing, Some(layer), 1e-3 / d.mm);
    r.entity(d.drawing.entities().nth(n.at)?, DAffine2::IDENTITY, None);
    Some(
        r.open
            .into_iter()
            .map(|l| l.into_iter().map(|q| q * d.mm).collect())
            .collect(),
    )
}

/// The layer of a piece's notches in DXF-AAMA.
pub const AAMA_NOTCH: &str = "4";

/// Each piece of the drawing with its layers and the loops of its cut
/// line ([`AAMA_CUT`], or where it has none every loop it has), for
/// `tessera info`.
pub(super) fn list(d: &Opened, tol: f64) -> Result<Vec<(Named, Vec<String>, Found)>, Bad> {
    let (drawing, mm) = (&d.drawing, d.mm);
    let mut out = Vec::new();
    for n in pieces(drawing) {
        let Some(e) = drawing.entities().nth(n.at) else {
            continue;
        };
        let mut r = Reader::new(drawing, Some(AAMA_CUT), tol / mm);
        r.entity(e, DAffine2::IDENTITY, None);
        r.layers.sort();
        let layers = r.layers.clone();
        let found = if layers.iter().any(|l| l == AAMA_CUT) {
            r.found(mm)
        } else {
            let mut all = Reader::new(drawing, None, tol / mm);
            all.entity(e, DAffine2::IDENTITY, None);
            all.found(mm)
        };
        out.push((n, layers, found));
    }
    Ok(out)
}

impl<'a> Reader<'a> {
    fn new(drawing: &'a dxf::Drawing, layer: Option<&'a str>, tol: f64) -> Reader<'a> {
        Reader {
            drawing,
            layer,
            tol,
            loops: Vec::new(),
            open: Vec::new(),
            layers: Vec::new(),
            depth: 0,
        }
    }

    /// What was read, in mm.
    fn found(self, mm: f64) -> Found {
        let mut found = Found::chained(self.loops, self.open, self.layers);
        for l in &mut found.loops {
            for q in l.iter_mut() {
                *q *= mm;
            }
        }
        found
    }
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
            EntityType::Ellipse(el) => ellipse(el, tol),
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
    let full = (a1 - a0 - 360.0).abs() < crate::geom::tol::SAME;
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
        if bulge.abs() > crate::geom::tol::DEGENERATE
            && a.distance(b) > crate::geom::tol::DEGENERATE
        {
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

/// An ellipse's points (and whether it is whole), in its own
/// coordinates, its parameter's steps within `tol` of the curve.
fn ellipse(el: &dxf::entities::Ellipse, tol: f64) -> (Vec<DVec2>, bool) {
    let p2 = |p: &dxf::Point| DVec2::new(p.x, p.y);
    let major = DVec2::new(el.major_axis.x, el.major_axis.y);
    let minor = major.perp() * el.minor_axis_ratio;
    let (t0, mut t1) = (el.start_parameter, el.end_parameter);
    while t1 <= t0 {
        t1 += std::f64::consts::TAU;
    }
    let full = (t1 - t0 - std::f64::consts::TAU).abs() < crate::geom::tol::SAME;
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
    ts.dedup_by(|a, b| (*a - *b).abs() < crate::geom::tol::DEGENERATE);
    let mut out = vec![at(lo)];
    for w in ts.windows(2) {
        refine(&at, w[0], w[1], tol, 0, &mut out);
    }
    (out, closed)
}

/// Points from `at(t0)` (left out) to `at(t1)`, halving the span
/// while its middle (or quarters) lie more than `tol` off the chord.
fn refine(at: &dyn Fn(f64) -> DVec2, t0: f64, t1: f64, tol: f64, depth: u32, out: &mut Vec<DVec2>) {
    let (a, b) = (at(t0), at(t1));
    let off = |t: f64| {
        let q = at(t);
        let d = b - a;
        let len = d.length();
        if len < crate::geom::tol::DEGENERATE {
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
