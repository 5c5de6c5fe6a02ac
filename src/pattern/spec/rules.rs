//! The rules of the stack (Table 1: R1 to R9) as the editor offers them:
//! each one's name, a line of help, the rule the editor adds, its fields
//! and the summary of its numbers in the stack list.

use super::fmt_num;
use super::{
    Absent, Field, KINDS, Kind, MAX_FACTOR, MAX_MM as MM, MAX_REPEAT, MAX_REPEAT_SCALE, MAX_SKEW,
    PIVOTS, angle, choice, flag, int, num, prefixed, primitive_fields, text,
};
use crate::pattern::rule as r;
use crate::pattern::rule::{Add, Replace, Screen};
use crate::pattern::{Pattern, Primitive, Rule, ShapeKind};

/// One rule of Table 1.
pub struct RuleSpec {
    /// As the file's `rule = "…"` names it.
    pub name: &'static str,
    /// What the add menu says of it.
    pub help: &'static str,
    /// The rule the editor adds, from the pattern it goes into.
    pub new: fn(&Pattern) -> Rule,
}

/// The rules, in the order of Table 1 (and of the add menu).
pub const RULES: [RuleSpec; 9] = [
    RuleSpec {
        name: "replace",
        help: "R1 replace: another primitive in each shape's frame",
        new: new_replace,
    },
    RuleSpec {
        name: "add",
        help: "R2 add: a new element at a centre, vertex or edge",
        new: new_add,
    },
    RuleSpec {
        name: "scale",
        help: "R3 scale: by λx, λy about a pivot",
        new: new_scale,
    },
    RuleSpec {
        name: "mirror",
        help: "R4 mirror: about X, Y or a line",
        new: new_mirror,
    },
    RuleSpec {
        name: "repeat",
        help: "R5 repeat: N units, each moved, turned, scaled",
        new: new_repeat,
    },
    RuleSpec {
        name: "rotate",
        help: "R6 rotate: by θ about a pivot",
        new: new_rotate,
    },
    RuleSpec {
        name: "skew",
        help: "R7 skew: shear by Hx, Hy",
        new: new_skew,
    },
    RuleSpec {
        name: "screen",
        help: "R8 screen: keep the shapes inside Ω",
        new: new_screen,
    },
    RuleSpec {
        name: "bezier",
        help: "R9 bezier: a curve, or bend straight edges",
        new: new_bezier,
    },
];

/// The rules' names, in order.
pub fn rule_names() -> Vec<&'static str> {
    RULES.iter().map(|r| r.name).collect()
}

/// A new rule of Table 1 (by its index in [`RULES`]; past the end, the
/// last), set up for the pattern it goes into.
pub fn new_rule(which: usize, p: &Pattern) -> Rule {
    (RULES.get(which).unwrap_or(&RULES[RULES.len() - 1]).new)(p)
}

/// A rule's main numbers, for the stack list.
pub fn summary(r: &Rule) -> String {
    let n = fmt_num;
    match r {
        Rule::Replace(x) => format!("→ {}", x.with.shape.name()),
        Rule::Add(x) => format!("{} at {:?}", x.shape.shape.name(), x.at).to_lowercase(),
        Rule::Scale(x) => match x.factor {
            Some(k) => format!("×{}", n(k)),
            None => format!("×{} ×{}", n(x.sx.unwrap_or(1.0)), n(x.sy.unwrap_or(1.0))),
        },
        Rule::Mirror(x) => match x.axis {
            Some(a) => format!("axis {a:?}").to_lowercase(),
            None => "line".into(),
        },
        Rule::Repeat(x) => {
            let mut s = format!("×{}", x.count);
            if let Some(a) = x.rotate {
                s.push_str(&format!(" {}°", n(a)));
            }
            if let Some(k) = x.scale {
                s.push_str(&format!(" ×{}", n(k)));
            }
            s
        }
        Rule::Rotate(x) => format!("{}°", n(x.angle)),
        Rule::Skew(x) => format!("{} {}", n(x.hx), n(x.hy)),
        Rule::Screen(x) => format!("{:?}", x.region.shape).to_lowercase(),
        Rule::Bezier(x) => format!("{:?}", x.mode).to_lowercase(),
    }
}

/// The fields of a rule of the stack.
pub fn fields(r: &Rule) -> Vec<Field> {
    let mut v = vec![flag(
        "enabled",
        Absent::Bool(true),
        "a switched-off rule stays in the stack and is skipped",
    )];
    let pivot = choice(
        "pivot",
        PIVOTS,
        Absent::Word(PIVOTS[0]),
        "centre of the transformation (type [x, y] for a point)",
    );
    match r {
        Rule::Replace(x) => replace(&mut v, x),
        Rule::Add(x) => add(&mut v, x),
        Rule::Scale(_) => v.extend([
            num(
                "factor",
                0.1,
                0.01,
                0.001,
                MAX_FACTOR,
                Absent::Num(1.0),
                "uniform λ (sets both)",
            ),
            num("sx", 0.1, 0.01, 0.001, MAX_FACTOR, Absent::Num(1.0), "λx"),
            num("sy", 0.1, 0.01, 0.001, MAX_FACTOR, Absent::Num(1.0), "λy"),
            pivot,
        ]),
        Rule::Mirror(_) => v.extend([
            choice(
                "axis",
                crate::pattern::rule::MirrorAxis::NAMES,
                Absent::Unset,
                "mirror over X, Y or through the pivot",
            ),
            flag(
                "keep",
                Absent::Bool(true),
                "keep the original beside its image",
            ),
            pivot,
        ]),
        Rule::Repeat(_) => repeat(&mut v, pivot),
        Rule::Rotate(_) => v.extend([angle("angle", "θ, degrees counter-clockwise"), pivot]),
        Rule::Skew(_) => v.extend([
            num(
                "hx",
                0.1,
                0.01,
                -MAX_SKEW,
                MAX_SKEW,
                Absent::Num(0.0),
                "x' = x + Hx·y",
            ),
            num(
                "hy",
                0.1,
                0.01,
                -MAX_SKEW,
                MAX_SKEW,
                Absent::Num(0.0),
                "y' = y + Hy·x",
            ),
            pivot,
        ]),
        Rule::Screen(x) => screen(&mut v, x),
        Rule::Bezier(_) => bezier(&mut v),
    }
    v.extend([
        text("target", "only shapes with this label (empty: all)"),
        Field {
            path: "of_kind",
            kind: Kind::Choice(KINDS),
            default: Absent::Unset,
            help: "only shapes of this kind (x clears)",
        },
    ]);
    v
}

fn replace(v: &mut Vec<Field>, x: &Replace) {
    v.extend(
        primitive_fields(x.with.shape, true)
            .into_iter()
            .map(|f| prefixed(f, "with")),
    );
    v.extend([
        num(
            "scale",
            0.1,
            0.01,
            0.001,
            MAX_FACTOR,
            Absent::Num(1.0),
            "extra scale of the replacement",
        ),
        angle("rotation", "extra rotation of the replacement, degrees"),
    ]);
}

fn add(v: &mut Vec<Field>, x: &Add) {
    v.extend(
        primitive_fields(x.shape.shape, false)
            .into_iter()
            .map(|f| prefixed(f, "shape")),
    );
    v.extend([
        num(
            "shape.size",
            1.0,
            0.1,
            0.1,
            MM,
            Absent::Num(10.0),
            "mm: size of the new element",
        ),
        num(
            "shape.center.0",
            1.0,
            0.1,
            -MM,
            MM,
            Absent::Num(0.0),
            "mm: offset x from the anchor",
        ),
        num(
            "shape.center.1",
            1.0,
            0.1,
            -MM,
            MM,
            Absent::Num(0.0),
            "mm: offset y from the anchor",
        ),
        choice(
            "at",
            crate::pattern::rule::Anchor::NAMES,
            Absent::Word("center"),
            "anchor on each selected shape",
        ),
        int(
            "index",
            0.0,
            1000.0,
            Absent::Int(0),
            "vertex or edge number",
        ),
        flag(
            "align",
            Absent::Bool(false),
            "turn the new element with the anchor",
        ),
    ]);
}

fn screen(v: &mut Vec<Field>, x: &Screen) {
    v.extend([
        choice(
            "test",
            crate::pattern::rule::ScreenTest::NAMES,
            Absent::Word("centroid"),
            "inside by centroid, or wholly inside",
        ),
        flag(
            "invert",
            Absent::Bool(false),
            "keep the shapes outside Ω instead",
        ),
    ]);
    match x.region.shape {
        crate::pattern::rule::RegionShape::Rect => v.extend([
            num(
                "region.origin.0",
                1.0,
                0.1,
                -MM,
                MM,
                Absent::Num(0.0),
                "mm: Ω lower-left x",
            ),
            num(
                "region.origin.1",
                1.0,
                0.1,
                -MM,
                MM,
                Absent::Num(0.0),
                "mm: Ω lower-left y",
            ),
            num(
                "region.size.0",
                1.0,
                0.1,
                0.01,
                MM,
                Absent::Num(10.0),
                "mm: Ω width",
            ),
            num(
                "region.size.1",
                1.0,
                0.1,
                0.01,
                MM,
                Absent::Num(10.0),
                "mm: Ω height",
            ),
        ]),
        crate::pattern::rule::RegionShape::Circle => v.extend([
            num(
                "region.center.0",
                1.0,
                0.1,
                -MM,
                MM,
                Absent::Num(0.0),
                "mm: Ω centre x",
            ),
            num(
                "region.center.1",
                1.0,
                0.1,
                -MM,
                MM,
                Absent::Num(0.0),
                "mm: Ω centre y",
            ),
            num(
                "region.radius",
                1.0,
                0.1,
                0.01,
                MM,
                Absent::Num(10.0),
                "mm: Ω radius",
            ),
        ]),
        crate::pattern::rule::RegionShape::Polygon
        | crate::pattern::rule::RegionShape::Dxf
        | crate::pattern::rule::RegionShape::Svg => {}
    }
}

fn repeat(v: &mut Vec<Field>, pivot: Field) {
    v.extend([
        int(
            "count",
            1.0,
            MAX_REPEAT as f64,
            Absent::Int(2),
            "units in the result, the original included",
        ),
        num(
            "offset.0",
            1.0,
            0.1,
            -MM,
            MM,
            Absent::Num(0.0),
            "mm: x step from unit to unit",
        ),
        num(
            "offset.1",
            1.0,
            0.1,
            -MM,
            MM,
            Absent::Num(0.0),
            "mm: y step from unit to unit",
        ),
        angle("rotate", "degrees each unit turns from the last"),
        num(
            "scale",
            0.05,
            0.01,
            0.001,
            MAX_REPEAT_SCALE,
            Absent::Num(1.0),
            "scale of each unit relative to the last",
        ),
        pivot,
    ]);
}

fn bezier(v: &mut Vec<Field>) {
    v.push(choice(
        "mode",
        crate::pattern::rule::BezierMode::NAMES,
        Absent::Word("curve"),
        "add a curve, or bend straight edges",
    ));
    for (p, h0, h1) in [
        ("p0", "P0 x (curve: mm)", "P0 y"),
        ("p1", "P1 u or x", "P1 v or y"),
        ("p2", "P2 u or x", "P2 v or y"),
        ("p3", "P3 x (curve: mm)", "P3 y"),
    ] {
        let (a, b): (&'static str, &'static str) = match p {
            "p0" => ("p0.0", "p0.1"),
            "p1" => ("p1.0", "p1.1"),
            "p2" => ("p2.0", "p2.1"),
            _ => ("p3.0", "p3.1"),
        };
        v.push(num(a, 1.0, 0.05, -MM, MM, Absent::Num(0.0), h0));
        v.push(num(b, 1.0, 0.05, -MM, MM, Absent::Num(0.0), h1));
    }
    v.push(num(
        "stroke_width",
        0.5,
        0.1,
        0.05,
        MAX_FACTOR,
        Absent::Num(2.0),
        "curve: stroke width, mm",
    ));
}

fn new_replace(p: &Pattern) -> Rule {
    let target = p.primitive.label.clone();
    Rule::Replace(r::Replace {
        enabled: true,
        target,
        of_kind: None,
        with: Primitive::of(ShapeKind::Hexagon),
        scale: None,
        rotation: None,
    })
}

fn new_add(p: &Pattern) -> Rule {
    let target = p.primitive.label.clone();
    let size = p.primitive.size.unwrap_or(10.0);
    Rule::Add(r::Add {
        enabled: true,
        target,
        of_kind: None,
        shape: Primitive {
            size: Some((size * 0.25).max(1.0)),
            ..Primitive::of(ShapeKind::Circle)
        },
        at: r::Anchor::Vertex,
        index: None,
        align: false,
    })
}

fn new_scale(_p: &Pattern) -> Rule {
    Rule::Scale(r::Scale {
        enabled: true,
        target: None,
        of_kind: None,
        factor: Some(0.9),
        sx: None,
        sy: None,
        pivot: r::Pivot::Center,
    })
}

fn new_mirror(_p: &Pattern) -> Rule {
    Rule::Mirror(r::Mirror {
        enabled: true,
        target: None,
        of_kind: None,
        axis: Some(r::MirrorAxis::Y),
        line: None,
        keep: true,
        pivot: r::Pivot::Center,
    })
}

fn new_repeat(_p: &Pattern) -> Rule {
    Rule::Repeat(r::Repeat {
        enabled: true,
        target: None,
        of_kind: None,
        count: 4,
        offset: None,
        rotate: Some(15.0),
        scale: Some(0.9),
        pivot: r::Pivot::Center,
    })
}

fn new_rotate(_p: &Pattern) -> Rule {
    Rule::Rotate(r::Rotate {
        enabled: true,
        target: None,
        of_kind: None,
        angle: 15.0,
        pivot: r::Pivot::Center,
    })
}

fn new_skew(_p: &Pattern) -> Rule {
    Rule::Skew(r::Skew {
        enabled: true,
        target: None,
        of_kind: None,
        hx: 0.2,
        hy: 0.0,
        pivot: r::Pivot::Center,
    })
}

fn new_screen(p: &Pattern) -> Rule {
    let size = p.primitive.size.unwrap_or(10.0);
    Rule::Screen(r::Screen {
        enabled: true,
        target: None,
        of_kind: None,
        region: r::Region {
            center: Some(p.primitive.center.unwrap_or([0.0, 0.0])),
            radius: Some(size * 0.5),
            ..r::Region::of_shape(r::RegionShape::Circle)
        },
        test: r::ScreenTest::Centroid,
        invert: false,
    })
}

fn new_bezier(p: &Pattern) -> Rule {
    let target = p.primitive.label.clone();
    Rule::Bezier(r::Bezier {
        enabled: true,
        target,
        of_kind: None,
        mode: r::BezierMode::Bend,
        p0: None,
        p1: Some([0.33, 0.15]),
        p2: Some([0.67, -0.15]),
        p3: None,
        edges: None,
        label: None,
        stroke_width: None,
        join: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_row_adds_the_rule_it_names_and_that_rule_is_valid() {
        let p = crate::pattern::load::load(None).unwrap().pattern;
        for (i, spec) in RULES.iter().enumerate() {
            let rule = new_rule(i, &p);
            assert_eq!(rule.name(), spec.name);
            assert!(spec.help.starts_with(&format!("R{} {}:", i + 1, spec.name)));
            let mut q = p.clone();
            q.rules.push(rule.clone());
            assert_eq!(
                crate::pattern::validate::validate(&q),
                vec![],
                "{}",
                spec.name
            );
            assert!(!fields(&rule).is_empty());
            assert!(!summary(&rule).is_empty());
        }
    }
}
