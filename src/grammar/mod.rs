//! Evaluation of the shape grammar: the primitive S placed by I, then the
//! rule stack R applied top to bottom, gives a [`Motif`].
//!
//! - [`matrix`]: the Table 1 matrices;
//! - [`build`]: primitives as shapes;
//! - [`rules`]: R1..R9, one file each;
//! - [`trace`]: how each shape came to be, rule by rule: the steps the
//!   matrices are computed from, and the SCAD export writes again.

pub mod build;
pub mod matrix;
pub mod rules;
pub mod trace;

use glam::{DAffine2, DVec2};

use crate::error::{Key, Problem};
use crate::geom::clip::Join;
use crate::geom::{BBox, Outline};
use crate::pattern::rule::{Pivot, Select};
use crate::pattern::spec::MAX_MM;
use crate::pattern::{PaintMode, Pattern, Rule, ShapeKind};
use trace::{Step, Trace, Xf};

/// Most shapes a motif may hold.
pub const MAX_SHAPES: usize = 20_000;

/// How a shape is turned into printable area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Paint {
    pub mode: PaintMode,
    /// Stroke width in mm.
    pub width: f64,
    pub join: Join,
}

/// One labelled element of a motif.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub kind: ShapeKind,
    pub labels: Vec<String>,
    pub outline: Outline,
    /// Maps the primitive's unit-size canonical form onto this shape; R1
    /// builds replacements in it.
    pub frame: DAffine2,
    pub paint: Paint,
    /// Corner fillet radius in mm, cut when the outline is flattened.
    pub fillet: f64,
    /// How the shape was made, for rebuilding it (SCAD export).
    pub trace: Trace,
}

impl Shape {
    pub fn is_selected(&self, sel: &Select) -> bool {
        sel.target
            .is_none_or(|t| self.labels.iter().any(|l| l == t))
            && sel.of_kind.is_none_or(|k| k == self.kind)
    }

    /// Apply an affine map to the outline and the frame.
    pub fn transform(&mut self, m: &DAffine2) {
        self.outline.transform(m);
        self.frame = *m * self.frame;
    }

    pub fn transformed(&self, m: &DAffine2) -> Shape {
        let mut s = self.clone();
        s.transform(m);
        s
    }

    /// Apply one rule's transform and record it.
    pub fn step(&mut self, rule: usize, xf: Xf) {
        self.transform(&xf.matrix());
        self.trace.steps.push(Step { rule, xf });
    }

    pub fn stepped(&self, rule: usize, xf: Xf) -> Shape {
        let mut s = self.clone();
        s.step(rule, xf);
        s
    }

    pub fn centroid(&self, tol: f64) -> DVec2 {
        self.outline.centroid(tol)
    }

    /// Bounds of the outline's centre line (strokes not included).
    pub fn bbox(&self, tol: f64) -> BBox {
        BBox::from_points(self.outline.flatten(self.fillet, tol).iter())
    }
}

/// The evaluated motif: a tile's worth of shapes, in mm.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Motif {
    pub shapes: Vec<Shape>,
}

/// What a rule needs besides the motif.
pub struct Ctx<'a> {
    pub pattern: &'a Pattern,
    /// Flattening tolerance in mm.
    pub tol: f64,
    /// Index of the rule being applied, from 0.
    pub rule: usize,
}

/// Resolve a pivot for the selected shapes: `None` means each shape's own
/// centroid.
pub fn pivot_point(p: &Pivot, shapes: &[Shape], sel: &Select, tol: f64) -> Option<DVec2> {
    match p {
        Pivot::Origin => Some(DVec2::ZERO),
        Pivot::Point(q) => Some(DVec2::from(*q)),
        Pivot::Each => None,
        Pivot::Center => {
            let b = shapes
                .iter()
                .filter(|s| s.is_selected(sel))
                .fold(BBox::EMPTY, |b, s| b.union(&s.bbox(tol)));
            Some(if b.is_empty() {
                DVec2::ZERO
            } else {
                b.center()
            })
        }
    }
}

/// Apply the transform `xf(pivot)` to every selected shape, in place.
pub fn transform_selected(
    motif: &mut Motif,
    sel: &Select,
    pivot: &Pivot,
    xf: impl Fn(DVec2) -> Xf,
    ctx: &Ctx,
) {
    let c = pivot_point(pivot, &motif.shapes, sel, ctx.tol);
    for s in motif.shapes.iter_mut().filter(|s| s.is_selected(sel)) {
        let p = c.unwrap_or_else(|| s.centroid(ctx.tol));
        s.step(ctx.rule, xf(p));
    }
}

/// Evaluate the primitive and the first `upto` rules (all when `None`).
pub fn evaluate_upto(p: &Pattern, upto: Option<usize>) -> Result<Motif, Problem> {
    let mut ctx = Ctx {
        pattern: p,
        tol: p.quality.tolerance,
        rule: 0,
    };
    let mut motif = Motif {
        shapes: vec![build::primitive(
            &*build::resolved(p, &p.primitive)?,
            ctx.tol,
            None,
        )],
    };
    let n = upto.unwrap_or(p.rules.len()).min(p.rules.len());
    for (i, rule) in p.rules[..n].iter().enumerate() {
        if !rule.enabled() {
            continue;
        }
        ctx.rule = i;
        // the count a rule makes is known before it runs: refuse before
        // building what would be thrown away
        let after = shapes_after(rule, &motif);
        if after > MAX_SHAPES {
            return Err(Problem::new(
                vec![Key::Field("rules".into()), Key::Index(i)],
                format!(
                    "this rule would make {after} shapes ({} before it), more than the limit of {MAX_SHAPES}",
                    motif.shapes.len()
                ),
            )
            .help("lower the repetition counts, or keep fewer copies with mirror keep = false"));
        }
        // (the count is exact, or for a screen a bound: tests hold it to
        // each rule's result)
        if let Rule::Repeat(r) = rule
            && let Some((k, reach)) = rules::repeat::first_beyond(r, &motif, &ctx, MAX_MM)
        {
            return Err(repeat_too_far(i, r, k, reach));
        }
        apply(rule, &mut motif, &ctx);
    }
    within_reach(&motif, ctx.tol)?;
    Ok(motif)
}

/// A repetition whose copy `k` (from 1) would reach `reach` mm from the
/// origin, past what a pattern may span: located at the count, or at
/// the scale when that is what grows it.
fn repeat_too_far(i: usize, r: &crate::pattern::rule::Repeat, k: u32, reach: f64) -> Problem {
    use crate::pattern::validate::num;
    let s = r.scale.unwrap_or(1.0);
    let key = if s > 1.0 { "scale" } else { "count" };
    let far = reach_text(reach);
    Problem::new(
        vec![
            Key::Field("rules".into()),
            Key::Index(i),
            Key::Field(key.into()),
        ],
        format!(
            "copy {} of {} would reach {far} from the origin, past the {} mm a pattern may span",
            k + 1,
            r.count,
            num(MAX_MM)
        ),
    )
    .help(if s > 1.0 {
        format!(
            "count ≤ {k} keeps every copy within {} mm at scale = {}; or a scale nearer 1",
            num(MAX_MM),
            num(s)
        )
    } else {
        format!(
            "count ≤ {k}, or a smaller offset, keeps every copy within {} mm",
            num(MAX_MM)
        )
    })
}

/// How far a shape reaches, as a message says it.
fn reach_text(mm: f64) -> String {
    if mm.is_finite() {
        format!("{} mm", crate::pattern::validate::num(mm))
    } else {
        "beyond any number".into()
    }
}

/// Every shape of the motif within the span a pattern may take (±10 m on
/// each axis), or the rule that last moved the first shape beyond it:
/// shapes far off would be lost at the tiling's integer grid, and the
/// user would get less than they asked for without a word.
fn within_reach(motif: &Motif, tol: f64) -> Result<(), Problem> {
    use crate::pattern::validate::num;
    for s in &motif.shapes {
        let b = s.bbox(tol);
        if b.is_empty() {
            continue;
        }
        let far = [b.min.x, b.min.y, b.max.x, b.max.y]
            .iter()
            .map(|v| if v.is_nan() { f64::INFINITY } else { v.abs() })
            .fold(0.0, f64::max);
        if far <= MAX_MM {
            continue;
        }
        let path = match s.trace.steps.last() {
            Some(st) => vec![Key::Field("rules".into()), Key::Index(st.rule)],
            None => vec![Key::Field("primitive".into())],
        };
        return Err(Problem::new(
            path,
            format!(
                "this makes a shape reaching {} from the origin, past the {} mm a pattern may span",
                reach_text(far),
                num(MAX_MM)
            ),
        )
        .help("smaller scale factors, offsets or counts keep the motif within ±10 m"));
    }
    Ok(())
}

/// How many shapes the motif holds after `rule`, worked out from the
/// rule and the shapes it selects, without applying it: exact, but for a
/// screen, which may drop some (the count before it is the bound).
pub fn shapes_after(rule: &Rule, motif: &Motif) -> usize {
    let n = motif.shapes.len();
    let selected = |sel: Select| motif.shapes.iter().filter(|s| s.is_selected(&sel)).count();
    let copies = match rule {
        Rule::Repeat(r) => selected(r.select()).saturating_mul(r.count.saturating_sub(1) as usize),
        Rule::Mirror(r) if r.keep => selected(r.select()),
        Rule::Add(r) => selected(r.select()),
        Rule::Bezier(r) if matches!(r.mode, crate::pattern::rule::BezierMode::Curve) => 1,
        _ => 0,
    };
    n.saturating_add(copies)
}

/// Evaluate the whole rule stack.
pub fn evaluate(p: &Pattern) -> Result<Motif, Problem> {
    evaluate_upto(p, None)
}

/// Apply one rule.
pub fn apply(rule: &Rule, motif: &mut Motif, ctx: &Ctx) {
    match rule {
        Rule::Replace(r) => rules::replace::apply(r, motif, ctx),
        Rule::Add(r) => rules::add::apply(r, motif, ctx),
        Rule::Scale(r) => rules::scale::apply(r, motif, ctx),
        Rule::Mirror(r) => rules::mirror::apply(r, motif, ctx),
        Rule::Repeat(r) => rules::repeat::apply(r, motif, ctx),
        Rule::Rotate(r) => rules::rotate::apply(r, motif, ctx),
        Rule::Skew(r) => rules::skew::apply(r, motif, ctx),
        Rule::Screen(r) => rules::screen::apply(r, motif, ctx),
        Rule::Bezier(r) => rules::bezier::apply(r, motif, ctx),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pattern(extra: &str) -> Pattern {
        let text = format!(
            "labels = [\"a\"]\n[primitive]\nshape = \"square\"\nsize = 10.0\nlabel = \"a\"\n\n[[rules]]\nrule = \"repeat\"\ncount = 3\noffset = [20.0, 0.0]\n{extra}\n[[rules]]\nrule = \"rotate\"\nangle = 45.0\n"
        );
        crate::pattern::load::parse("t.toml", &text)
            .unwrap()
            .pattern
    }

    #[test]
    fn a_switched_off_rule_is_skipped_but_kept() {
        let on = evaluate(&pattern("")).unwrap();
        assert_eq!(on.shapes.len(), 3);
        let p = pattern("enabled = false\n");
        assert_eq!(p.rules.len(), 2, "still in the stack");
        let off = evaluate(&p).unwrap();
        assert_eq!(off.shapes.len(), 1);
        // the rotation after it still runs
        let e = off.shapes[0].outline.anchors()[1] - off.shapes[0].outline.anchors()[0];
        assert!((e.to_angle().to_degrees() - 45.0).abs() < 1e-9);
        // and switching it back on restores it
        let mut q = p.clone();
        q.rules[0].set_enabled(true);
        assert_eq!(evaluate(&q).unwrap(), on);
    }

    #[test]
    fn evaluate_upto_stops_early() {
        let p = pattern("");
        assert_eq!(evaluate_upto(&p, Some(0)).unwrap().shapes.len(), 1);
        assert_eq!(evaluate_upto(&p, Some(1)).unwrap().shapes.len(), 3);
    }

    #[test]
    fn untargeted_shapes_pass_through() {
        let mut p = pattern("target = \"a\"\n");
        p.labels.push("b".into());
        p.primitive.label = Some("b".into());
        // the repeat targets "a": nothing carries it now
        assert_eq!(evaluate(&p).unwrap().shapes.len(), 1);
    }
}
