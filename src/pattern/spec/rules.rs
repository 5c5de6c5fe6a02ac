//! The fields of each rule of the stack (Table 1: R1 to R9).

use super::{
    Field, KINDS, Kind, MAX_MM as MM, MAX_REPEAT, PIVOTS, choice, flag, int, num, prefixed,
    primitive_fields, text,
};
use crate::pattern::Rule;
use crate::pattern::rule::{Add, Replace, Screen};

/// The fields of a rule of the stack.
pub fn fields(r: &Rule) -> Vec<Field> {
    let mut v = vec![flag(
        "enabled",
        "true",
        "a switched-off rule stays in the stack and is skipped",
    )];
    let pivot = choice(
        "pivot",
        PIVOTS,
        "center",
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
                1000.0,
                "1",
                "uniform λ (sets both)",
            ),
            num("sx", 0.1, 0.01, 0.001, 1000.0, "1", "λx"),
            num("sy", 0.1, 0.01, 0.001, 1000.0, "1", "λy"),
            pivot,
        ]),
        Rule::Mirror(_) => v.extend([
            choice(
                "axis",
                &["x", "y", "both"],
                "",
                "mirror over X, Y or through the pivot",
            ),
            flag("keep", "true", "keep the original beside its image"),
            pivot,
        ]),
        Rule::Repeat(_) => repeat(&mut v, pivot),
        Rule::Rotate(_) => v.extend([
            num(
                "angle",
                5.0,
                1.0,
                -360.0,
                360.0,
                "0",
                "θ, degrees counter-clockwise",
            ),
            pivot,
        ]),
        Rule::Skew(_) => v.extend([
            num("hx", 0.1, 0.01, -100.0, 100.0, "0", "x' = x + Hx·y"),
            num("hy", 0.1, 0.01, -100.0, 100.0, "0", "y' = y + Hy·x"),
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
            default: "",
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
            1000.0,
            "1",
            "extra scale of the replacement",
        ),
        num(
            "rotation",
            5.0,
            1.0,
            -360.0,
            360.0,
            "0",
            "extra rotation of the replacement, degrees",
        ),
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
            "10",
            "mm: size of the new element",
        ),
        num(
            "shape.center.0",
            1.0,
            0.1,
            -MM,
            MM,
            "0",
            "mm: offset x from the anchor",
        ),
        num(
            "shape.center.1",
            1.0,
            0.1,
            -MM,
            MM,
            "0",
            "mm: offset y from the anchor",
        ),
        choice(
            "at",
            &["center", "vertex", "edge"],
            "center",
            "anchor on each selected shape",
        ),
        int("index", 0.0, 1000.0, "0", "vertex or edge number"),
        flag("align", "false", "turn the new element with the anchor"),
    ]);
}

fn screen(v: &mut Vec<Field>, x: &Screen) {
    v.extend([
        choice(
            "test",
            &["centroid", "all"],
            "centroid",
            "inside by centroid, or wholly inside",
        ),
        flag("invert", "false", "keep the shapes outside Ω instead"),
    ]);
    match x.region.shape {
        crate::pattern::rule::RegionShape::Rect => v.extend([
            num(
                "region.origin.0",
                1.0,
                0.1,
                -MM,
                MM,
                "0",
                "mm: Ω lower-left x",
            ),
            num(
                "region.origin.1",
                1.0,
                0.1,
                -MM,
                MM,
                "0",
                "mm: Ω lower-left y",
            ),
            num("region.size.0", 1.0, 0.1, 0.01, MM, "10", "mm: Ω width"),
            num("region.size.1", 1.0, 0.1, 0.01, MM, "10", "mm: Ω height"),
        ]),
        crate::pattern::rule::RegionShape::Circle => v.extend([
            num("region.center.0", 1.0, 0.1, -MM, MM, "0", "mm: Ω centre x"),
            num("region.center.1", 1.0, 0.1, -MM, MM, "0", "mm: Ω centre y"),
            num("region.radius", 1.0, 0.1, 0.01, MM, "10", "mm: Ω radius"),
        ]),
        crate::pattern::rule::RegionShape::Polygon => {}
    }
}

fn repeat(v: &mut Vec<Field>, pivot: Field) {
    v.extend([
        int(
            "count",
            1.0,
            MAX_REPEAT as f64,
            "2",
            "units in the result, the original included",
        ),
        num(
            "offset.0",
            1.0,
            0.1,
            -MM,
            MM,
            "0",
            "mm: x step from unit to unit",
        ),
        num(
            "offset.1",
            1.0,
            0.1,
            -MM,
            MM,
            "0",
            "mm: y step from unit to unit",
        ),
        num(
            "rotate",
            5.0,
            1.0,
            -360.0,
            360.0,
            "0",
            "degrees each unit turns from the last",
        ),
        num(
            "scale",
            0.05,
            0.01,
            0.001,
            100.0,
            "1",
            "scale of each unit relative to the last",
        ),
        pivot,
    ]);
}

fn bezier(v: &mut Vec<Field>) {
    v.push(choice(
        "mode",
        &["curve", "bend"],
        "curve",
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
        v.push(num(a, 1.0, 0.05, -MM, MM, "0", h0));
        v.push(num(b, 1.0, 0.05, -MM, MM, "0", h1));
    }
    v.push(num(
        "stroke_width",
        0.5,
        0.1,
        0.05,
        MM,
        "2",
        "curve: stroke width, mm",
    ));
}
