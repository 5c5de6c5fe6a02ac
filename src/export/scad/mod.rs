//! SCAD export: an OpenSCAD program that rebuilds a design from its rule
//! stack, so that OpenSCAD/CGAL can render it on its own and the two
//! meshes can be held against each other ([`crate::measure::compare`]).
//!
//! What OpenSCAD computes itself, from the rules' parameters:
//! - the unit primitives (`square`, `circle` with `$fn`, `polygon` of the
//!   n-gon and star formulas, Bézier points);
//! - every Table 1 matrix, as SCAD functions `R3`..`R7` of the rule's
//!   parameters, applied through `multmatrix` in the order the rules ran;
//! - fillets (`offset` opening and closing), strokes (`offset` bands),
//!   the union of the motif, the tile placements, the `intersection()` with
//!   the fabric, the extrusions (`linear_extrude`, with `scale` for lofts),
//!   the cavities (`difference()`), the base plates (`offset`, `hull`) and
//!   the 3-D `union()` of the tiles, which CGAL evaluates exactly.
//!
//! What tessera hands over as numbers: resolved pivots (the `"center"` of
//! the selected shapes' bounds), R2's anchor placements, the outlines R9
//! bent (as Bézier control points), which lattice sites hold a whole tile,
//! the centroid each loft scales about, and the perforation grid positions.
//!
//! Not expressible in OpenSCAD 2021 and refused with a located error:
//! chamfered and roofed lofts, lofts of tiles made of several pieces or of
//! tiles that touch, and open paths with mitred (butt) ends.

use std::fmt::Write as _;

use glam::{DAffine2, DVec2};

use crate::design::Built;
use crate::error::{Key, Problem};
use crate::geom::Outline;
use crate::geom::outline::{Seg, cubic_steps, signed_area};
use crate::grammar::trace::{Base, Source, Xf};
use crate::grammar::{Shape, build};
use crate::pattern::resolve::{LoftTop, ReliefShape};
use crate::pattern::{PaintMode, Pattern, Primitive, Rule, ShapeKind};
use crate::relief::BASE_MARGIN;
use layout::{fabric, pieces, solid, tiles};

mod layout;

/// Segments per full turn of Clipper2's round offsets (tolerance 1/500 of
/// the offset, see [`crate::geom::clip`]); the export gives OpenSCAD's
/// offsets the same `$fn`.
pub const OFFSET_FN: u32 = 50;

/// Segments of a perforation hole ([`crate::relief::perforations`]).
pub(super) const HOLE_FN: u32 = 24;

/// A number for SCAD source: shortest round-trip form, no `-0`.
pub(super) fn n(x: f64) -> String {
    // a nanometre (or 1e-10 of a unit factor) is far below any tolerance,
    // and keeps rounding noise such as 8.9e-16 out of the file
    let x = (x * 1e10).round() / 1e10;
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x}")
}

pub(super) fn v(p: DVec2) -> String {
    format!("[{}, {}]", n(p.x), n(p.y))
}

pub(super) fn pts(p: &[DVec2]) -> String {
    let items: Vec<String> = p.iter().map(|q| v(*q)).collect();
    format!("[{}]", items.join(", "))
}

/// A 2-D affine map as the `m3` helper (4 × 4 for `multmatrix`).
fn m3(m: &DAffine2) -> String {
    let (x, y, t) = (m.matrix2.x_axis, m.matrix2.y_axis, m.translation);
    format!(
        "m3({}, {}, {}, {}, {}, {})",
        n(x.x),
        n(y.x),
        n(x.y),
        n(y.y),
        n(t.x),
        n(t.y)
    )
}

/// The SCAD matrix expression of one Table 1 step.
fn xf(x: &Xf) -> String {
    match *x {
        Xf::Scale { l, pivot } => format!("about({}, R3({}, {}))", v(pivot), n(l.x), n(l.y)),
        Xf::Mirror { k, pivot } => format!("about({}, R4({}, {}))", v(pivot), n(k.x), n(k.y)),
        Xf::MirrorLine { a, b } => format!("R4line({}, {})", v(a), v(b)),
        Xf::Repeat {
            k,
            offset,
            deg,
            s,
            pivot,
        } => format!("R5({k}, {}, {}, {}, {})", v(offset), n(deg), n(s), v(pivot)),
        Xf::Rotate { deg, pivot } => format!("about({}, R6({}))", v(pivot), n(deg)),
        Xf::Skew { h, pivot } => format!("about({}, R7({}, {}))", v(pivot), n(h.x), n(h.y)),
        Xf::Place(m) => m3(&m),
    }
}

const PRELUDE: &str = r#"// --- Table 1 of the paper as OpenSCAD functions (column vectors) ---
function m3(a, b, c, d, tx, ty) = [[a, b, 0, tx], [c, d, 0, ty], [0, 0, 1, 0], [0, 0, 0, 1]];
function T(p) = m3(1, 0, 0, 1, p[0], p[1]);
function about(p, m) = T(p) * m * T(-p);
// R3 scaling, R4 mirroring (Kx, Ky = ±1, or about the line through a and b)
function R3(lx, ly) = m3(lx, 0, 0, ly, 0, 0);
function R4(kx, ky) = m3(kx, 0, 0, ky, 0, 0);
function R4line(a, b) = let (d = (b - a) / norm(b - a))
  about(a, m3(2 * d[0] * d[0] - 1, 2 * d[0] * d[1], 2 * d[0] * d[1], 2 * d[1] * d[1] - 1, 0, 0));
// R6 rotation (degrees), R7 the standard shear x' = x + Hx y, y' = Hy x + y
function R6(th) = m3(cos(th), -sin(th), sin(th), cos(th), 0, 0);
function R7(hx, hy) = m3(1, hx, hy, 1, 0, 0);
// R5 copy k: turned k·th and scaled s^k about the pivot p, then moved k·M
function R5(k, M, th, s, p) = T(k * M) * about(p, R6(k * th) * R3(pow(s, k), pow(s, k)));

// --- unit primitives: edge 1 (n-gons), diameter 1 (circles, stars) ---
function ngon(n) = let (r = 0.5 / sin(180 / n), a0 = -90 - 180 / n)
  [for (k = [0 : n - 1]) r * [cos(a0 + 360 * k / n), sin(a0 + 360 * k / n)]];
function star(n, q) = [for (k = [0 : 2 * n - 1])
  (k % 2 == 0 ? 0.5 : 0.5 * q) * [cos(90 + 180 * k / n), sin(90 + 180 * k / n)]];
// R9: B(t) = P0(1-t)^3 + 3P1(1-t)^2 t + 3P2(1-t)t^2 + P3 t^3, n steps after P0
function bez(p0, p1, p2, p3, t) =
  pow(1 - t, 3) * p0 + 3 * pow(1 - t, 2) * t * p1 + 3 * (1 - t) * t * t * p2 + pow(t, 3) * p3;
function bez_pts(p0, p1, p2, p3, n, last = true) = [for (k = [1 : n]) if (last || k < n) bez(p0, p1, p2, p3, k / n)];

// --- painting ---
// corners rounded to r: closing (concave corners), then opening (convex)
module fillet(r, fn) offset(r = r, $fn = fn) offset(r = -2 * r, $fn = fn) offset(r = r, $fn = fn) children();
module fillet_convex(r, fn) offset(r = r, $fn = fn) offset(delta = -r) children();
// a closed stroke of width w: the points within w/2 of the outline
module band(w) difference() { offset(r = w / 2, $fn = OFFSET_FN) children(); offset(r = -w / 2, $fn = OFFSET_FN) children(); }
module band_miter(w) difference() { offset(delta = w / 2) children(); offset(delta = -w / 2) children(); }
// an open stroke with round ends: a disc swept along the polyline
module path_stroke(p, w) for (i = [0 : len(p) - 2]) hull() { translate(p[i]) circle(d = w, $fn = OFFSET_FN); translate(p[i + 1]) circle(d = w, $fn = OFFSET_FN); }
"#;

/// The SCAD polygon points of a Bézier outline, the curve sampled with the
/// step counts of `like` (the shape's final outline, which tessera
/// flattened).
fn outline_points(o: &Outline, like: &Outline, tol: f64) -> String {
    let mut parts = vec![format!("[{}]", v(o.start))];
    let (mut cur, mut lcur) = (o.start, like.start);
    let last = o.segs.len().saturating_sub(1);
    for (i, (s, ls)) in o.segs.iter().zip(&like.segs).enumerate() {
        match (*s, *ls) {
            (Seg::Line(p), _) => {
                if !(o.closed && i == last) {
                    parts.push(format!("[{}]", v(p)));
                }
            }
            (Seg::Cubic(a, b, c), Seg::Cubic(la, lb, lc)) => {
                let steps = cubic_steps(lcur, la, lb, lc, tol);
                let last = !(o.closed && i == last);
                parts.push(format!(
                    "bez_pts({}, {}, {}, {}, {steps}, {last})",
                    v(cur),
                    v(a),
                    v(b),
                    v(c)
                ));
            }
            (Seg::Cubic(..), Seg::Line(_)) => {}
        }
        cur = s.end();
        lcur = ls.end();
    }
    format!("concat({})", parts.join(", "))
}

fn is_convex(p: &[DVec2]) -> bool {
    let n = p.len();
    let sign = signed_area(p).signum();
    (0..n).all(|i| {
        let (a, b, c) = (p[i], p[(i + 1) % n], p[(i + 2) % n]);
        (b - a).perp_dot(c - b) * sign >= -crate::geom::tol::DEGENERATE
    })
}

/// The primitive a source names: `main` for the pattern's own (the
/// `tile` primitive already made its polygon).
fn source_primitive<'a>(p: &'a Pattern, main: &'a Primitive, s: Source) -> &'a Primitive {
    match s {
        Source::Main => main,
        Source::Rule(i) => match &p.rules[i] {
            Rule::Replace(r) => &r.with,
            Rule::Add(r) => &r.shape,
            _ => main,
        },
    }
}

/// The unit primitive in SCAD.
fn unit(prim: &Primitive, shape: &Shape) -> String {
    match prim.shape {
        ShapeKind::Square => "square(1, center = true)".into(),
        ShapeKind::Circle => format!("circle(d = 1, $fn = {})", shape.outline.anchors().len()),
        ShapeKind::Star => format!(
            "polygon(star({}, {}))",
            prim.points.unwrap_or(5),
            n(prim.inner_ratio.unwrap_or(0.5))
        ),
        ShapeKind::Polygon => {
            let vs: Vec<DVec2> = crate::geom::points(prim.vertices.as_deref());
            format!("polygon({})", pts(&vs))
        }
        _ => format!("polygon(ngon({}))", build::sides(prim).unwrap_or(4)),
    }
}

/// One painted shape of the motif.
fn shape(
    out: &mut String,
    p: &Pattern,
    main: &Primitive,
    i: usize,
    s: &Shape,
) -> Result<(), Problem> {
    let tol = p.quality.tolerance;
    let mut history: Vec<String> = Vec::new();
    let mut geom = String::new();
    match &s.trace.base {
        Base::Primitive { source, place } => {
            let prim = source_primitive(p, main, *source);
            history.push(match source {
                Source::Main => format!("primitive {}", prim.shape.name()),
                Source::Rule(r) => format!("{} {}", p.rule_title(*r), prim.shape.name()),
            });
            geom.push_str(&format!("multmatrix({}) {}", m3(place), unit(prim, s)));
        }
        Base::Outline { rule, outline } => {
            history.push(format!("{} outline", p.rule_title(*rule)));
            if outline.closed {
                geom.push_str(&format!(
                    "polygon({})",
                    outline_points(outline, &s.outline, tol)
                ));
            } else {
                geom = outline_points(outline, &s.outline, tol);
            }
        }
    }
    let mut chain = String::new();
    for st in s.trace.steps.iter().rev() {
        chain.push_str(&format!("multmatrix({}) ", xf(&st.xf)));
    }
    for st in &s.trace.steps {
        let what = match st.xf {
            Xf::Repeat { k, .. } => format!("{} copy {k}", p.rule_title(st.rule)),
            _ => p.rule_title(st.rule),
        };
        history.push(what);
    }
    let _ = writeln!(out, "  // shape {}: {}", i + 1, history.join(" → "));
    let closed = s.outline.closed;
    if !closed {
        if s.paint.join != crate::geom::clip::Join::Round {
            return Err(Problem::new(
                vec![Key::Field("rules".into())],
                format!(
                    "shape {} is an open path with butt ends, which the SCAD export cannot stroke",
                    i + 1
                ),
            )
            .help("use join = \"round\" for open curves"));
        }
        // the path's points, mapped by the steps' matrices
        let m: Vec<String> = s.trace.steps.iter().rev().map(|st| xf(&st.xf)).collect();
        let m = if m.is_empty() {
            "T([0, 0])".to_string()
        } else {
            m.join(" * ")
        };
        let _ = writeln!(
            out,
            "  path_stroke([for (q = {geom}) let (r = {m} * [q[0], q[1], 0, 1]) [r[0], r[1]]], {});",
            n(s.paint.width)
        );
        return Ok(());
    }
    let mut body = format!("{chain}{geom}");
    if s.fillet > 0.0 {
        let fn_ =
            (std::f64::consts::PI / (1.0 - tol / s.fillet).clamp(-1.0, 1.0).acos()).ceil() as u32;
        let convex = is_convex(&s.outline.anchors());
        body = format!(
            "{}({}, {}) {body}",
            if convex { "fillet_convex" } else { "fillet" },
            n(s.fillet),
            fn_.max(8)
        );
    }
    let painted = match (s.paint.mode, s.paint.join) {
        (PaintMode::Fill, _) => body,
        (PaintMode::Stroke, crate::geom::clip::Join::Round) => {
            format!("band({}) {body}", n(s.paint.width))
        }
        (PaintMode::Stroke, crate::geom::clip::Join::Miter) => {
            format!("band_miter({}) {body}", n(s.paint.width))
        }
    };
    let _ = writeln!(out, "  {painted};");
    Ok(())
}

/// Write the OpenSCAD program of a built design. `name` goes in the header.
pub fn export(p: &Pattern, b: &Built, name: &str) -> Result<String, Problem> {
    let plan = p.relief.resolve()?;
    let loft_scale = match plan.shape {
        ReliefShape::Loft(LoftTop::Scale(s)) => Some(s),
        ReliefShape::Loft(top) => {
            let k = if matches!(top, LoftTop::Chamfer(_)) {
                "chamfer"
            } else {
                "roof"
            };
            return Err(Problem::field(
                "relief",
                k,
                format!(
                    "the SCAD export cannot build a loft with `{k}`: OpenSCAD 2021 has no offset extrusion"
                ),
                "export a loft with top_scale, or an extrude or hollow relief",
            ));
        }
        _ => None,
    };
    let layout = &b.layout;
    if loft_scale.is_some()
        && (layout.is_merged() || layout.tiles.iter().any(|t| t.polygons.len() != 1))
    {
        return Err(Problem::field(
            "relief",
            "top_scale",
            "the SCAD export lofts one piece per tile, but these tiles are made of several pieces or touch",
            "OpenSCAD scales a whole extrusion about one point; use a motif that paints one connected piece, or extrude",
        ));
    }

    let mut out = String::new();
    let _ = writeln!(
        out,
        "// {name}: rebuilt from its rule stack by tessera {}.",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        out,
        "// Render with: openscad --export-format binstl -o out.stl this.scad"
    );
    let _ = writeln!(out, "OFFSET_FN = {OFFSET_FN};\n");
    out.push_str(PRELUDE);

    // the motif
    let _ = writeln!(
        out,
        "\n// --- the motif: the primitive and the rule stack, {} shapes painted and unioned ---",
        b.motif.shapes.len()
    );
    let _ = writeln!(
        out,
        "module motif() {}union() {{",
        mend_ops(p, &b.region.mended)?
    );
    // the pattern's own primitive, resolved once for every shape it makes
    let main = build::resolved(p, &p.primitive)?;
    for (i, s) in b.motif.shapes.iter().enumerate() {
        shape(&mut out, p, &main, i, s)?;
    }
    let _ = writeln!(out, "}}\n");

    // tiles
    fabric(&mut out, p);
    tiles(&mut out, p, layout);
    // relief
    let _ = writeln!(out, "// --- relief: {:?} ---", p.relief.kind);
    pieces(&mut out, p, layout, plan.shape);
    solid(&mut out, layout, &plan);
    Ok(out)
}

/// `[paint] round`'s closings and openings as OpenSCAD offsets, outermost
/// last (the union is mended first); islands it dropped or openings it
/// widened have no offset of their own, and are refused.
fn mend_ops(p: &Pattern, steps: &[crate::paint::mend::Step]) -> Result<String, Problem> {
    use crate::paint::mend::Step;
    let mut ops = Vec::new();
    for s in steps {
        match *s {
            Step::Close(r) => ops.push(format!(
                "offset(r = -{}, $fn = OFFSET_FN) offset(r = {}, $fn = OFFSET_FN) ",
                n(r),
                n(r)
            )),
            Step::Open(r) => ops.push(format!(
                "offset(r = {}, $fn = OFFSET_FN) offset(r = -{}, $fn = OFFSET_FN) ",
                n(r),
                n(r)
            )),
            Step::Widen(_) | Step::Drop(..) => {
                return Err(Problem::field(
                    "paint",
                    "round",
                    format!(
                        "the SCAD export cannot repeat how {} mended this motif ({})",
                        p.name.as_deref().unwrap_or("the pattern"),
                        if matches!(s, Step::Widen(_)) {
                            "openings widened"
                        } else {
                            "small islands dropped"
                        }
                    ),
                    "export with openings = \"fill\" and islands above print.min_island_area, or without round",
                ));
            }
        }
    }
    ops.reverse();
    Ok(ops.concat())
}

/// The largest chord error of an arc that either program approximates
/// with straight segments: the flattening tolerance (fillets, Béziers,
/// circles by tolerance, the fabric circle), the sagitta of the 50-segment
/// offsets at the widest stroke, of circles given by `segments`, and of
/// the perforation holes.
pub fn chord_tolerance(p: &Pattern, b: &Built) -> f64 {
    let sag = |r: f64, n: f64| r * (1.0 - (std::f64::consts::PI / n).cos());
    let mut t = p.quality.tolerance;
    for s in &b.motif.shapes {
        if s.paint.mode == PaintMode::Stroke {
            t = t.max(sag(s.paint.width * 0.5, OFFSET_FN as f64));
        }
        if s.kind == ShapeKind::Circle {
            let r = s.frame.matrix2.determinant().abs().sqrt() * 0.5;
            t = t.max(sag(r, s.outline.anchors().len() as f64));
        }
    }
    t = t.max(sag(BASE_MARGIN, OFFSET_FN as f64));
    for step in &b.region.mended {
        if let crate::paint::mend::Step::Close(r) | crate::paint::mend::Step::Open(r) = step {
            t = t.max(sag(*r, OFFSET_FN as f64));
        }
    }
    if let Some(w) = p.relief.wall {
        t = t.max(sag(w, OFFSET_FN as f64));
    }
    if let Some(d) = p.relief.perforation {
        t = t.max(sag(d * 0.5, HOLE_FN as f64));
    }
    t
}
