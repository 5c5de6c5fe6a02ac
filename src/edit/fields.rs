//! What the parameter panel shows and edits: for each entry of the stack a
//! list of fields, each a path into the entry's TOML form. Edits go through
//! that form (serialize, change one value, deserialize), so the editor
//! changes exactly what a hand edit of the file would, and serde's and the
//! validator's rules apply unchanged.

use toml::{Table, Value};

use crate::pattern::{Pattern, Rule, ShapeKind};

/// One entry of the stack, as the editor lists it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Entry {
    Primitive,
    /// Index into `rules`.
    Rule(usize),
    Tiling,
    Relief,
    Print,
}

impl Entry {
    /// The entries of a pattern in display order.
    pub fn all(p: &Pattern) -> Vec<Entry> {
        let mut v = vec![Entry::Primitive];
        v.extend((0..p.rules.len()).map(Entry::Rule));
        v.extend([Entry::Tiling, Entry::Relief, Entry::Print]);
        v
    }

    /// The entry's section as a TOML table.
    pub fn table(self, p: &Pattern) -> Table {
        let v = match self {
            Entry::Primitive => Value::try_from(&p.primitive),
            Entry::Rule(i) => Value::try_from(&p.rules[i]),
            Entry::Tiling => Value::try_from(&p.tiling),
            Entry::Relief => Value::try_from(&p.relief),
            Entry::Print => Value::try_from(&p.print),
        };
        match v {
            Ok(Value::Table(t)) => t,
            _ => Table::new(),
        }
    }

    /// Put a changed table back. The error is serde's message.
    pub fn store(self, p: &mut Pattern, t: Table) -> Result<(), String> {
        let v = Value::Table(t);
        let e = |e: toml::de::Error| e.message().trim().to_string();
        match self {
            Entry::Primitive => p.primitive = v.try_into().map_err(e)?,
            Entry::Rule(i) => p.rules[i] = v.try_into().map_err(e)?,
            Entry::Tiling => p.tiling = v.try_into().map_err(e)?,
            Entry::Relief => p.relief = v.try_into().map_err(e)?,
            Entry::Print => p.print = v.try_into().map_err(e)?,
        }
        Ok(())
    }
}

/// How a field is edited.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A number: `h`/`l` step by `coarse`, `H`/`L` by `fine`, kept in
    /// `min..=max`; integers are stored as TOML integers.
    Num {
        coarse: f64,
        fine: f64,
        min: f64,
        max: f64,
        int: bool,
    },
    /// One of a list of words.
    Choice(&'static [&'static str]),
    Bool,
    /// Free text (labels).
    Text,
}

/// One editable value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    /// Dotted path in the entry's table; a number indexes an array
    /// (`offset.0`).
    pub path: &'static str,
    pub kind: Kind,
    /// The value used when the key is absent, as TOML text (`""` when the
    /// key has no default and absence means "not set").
    pub default: &'static str,
    /// A line of help for the status bar.
    pub help: &'static str,
}

const fn num(
    path: &'static str,
    coarse: f64,
    fine: f64,
    min: f64,
    max: f64,
    default: &'static str,
    help: &'static str,
) -> Field {
    Field {
        path,
        kind: Kind::Num {
            coarse,
            fine,
            min,
            max,
            int: false,
        },
        default,
        help,
    }
}

const fn int(
    path: &'static str,
    min: f64,
    max: f64,
    default: &'static str,
    help: &'static str,
) -> Field {
    Field {
        path,
        kind: Kind::Num {
            coarse: 1.0,
            fine: 1.0,
            min,
            max,
            int: true,
        },
        default,
        help,
    }
}

const fn choice(
    path: &'static str,
    opts: &'static [&'static str],
    default: &'static str,
    help: &'static str,
) -> Field {
    Field {
        path,
        kind: Kind::Choice(opts),
        default,
        help,
    }
}

const fn flag(path: &'static str, default: &'static str, help: &'static str) -> Field {
    Field {
        path,
        kind: Kind::Bool,
        default,
        help,
    }
}

const fn text(path: &'static str, help: &'static str) -> Field {
    Field {
        path,
        kind: Kind::Text,
        default: "",
        help,
    }
}

/// Primitive shapes a user can switch to (a polygon needs vertices typed
/// into the file).
pub const SHAPES: &[&str] = &[
    "triangle", "square", "pentagon", "hexagon", "ngon", "circle", "star",
];
const KINDS: &[&str] = &[
    "triangle", "square", "pentagon", "hexagon", "ngon", "circle", "star", "polygon", "curve",
];
const PIVOTS: &[&str] = &["center", "origin", "each"];
const MM: f64 = 10_000.0;

fn primitive_fields(kind: ShapeKind, prefix: bool) -> Vec<Field> {
    // the same fields serve the primitive and the shapes inside R1 and R2
    let mut v = vec![if prefix {
        choice(
            "shape",
            SHAPES,
            "",
            "the shape S (R1 builds it in each replaced shape's frame)",
        )
    } else {
        choice("shape", SHAPES, "", "the primitive shape S")
    }];
    match kind {
        ShapeKind::Ngon => v.push(int("sides", 3.0, 1000.0, "7", "side count of the n-gon")),
        ShapeKind::Star => {
            v.push(int("points", 3.0, 200.0, "5", "star points"));
            v.push(num(
                "inner_ratio",
                0.05,
                0.01,
                0.01,
                0.99,
                "0.5",
                "inner radius / outer radius",
            ));
        }
        ShapeKind::Circle => v.push(int("segments", 3.0, 1000.0, "64", "segments of the circle")),
        _ => {}
    }
    v
}

/// The fields of an entry, for its current state (a star shows its point
/// count, a loft its taper).
pub fn fields(e: Entry, p: &Pattern) -> Vec<Field> {
    match e {
        Entry::Primitive => {
            let mut v = primitive_fields(p.primitive.shape, false);
            v.extend([
                num(
                    "size",
                    1.0,
                    0.1,
                    0.1,
                    MM,
                    "10",
                    "mm: edge length, or diameter of circles and stars",
                ),
                num("center.0", 1.0, 0.1, -MM, MM, "0", "mm: centre x"),
                num("center.1", 1.0, 0.1, -MM, MM, "0", "mm: centre y"),
                num(
                    "rotation",
                    5.0,
                    1.0,
                    -360.0,
                    360.0,
                    "0",
                    "degrees counter-clockwise",
                ),
                num(
                    "fillet",
                    0.5,
                    0.1,
                    0.0,
                    MM,
                    "0",
                    "mm: corner fillet radius (0 = sharp)",
                ),
                choice(
                    "paint",
                    &["stroke", "fill"],
                    "stroke",
                    "stroke the outline, or fill it",
                ),
                num(
                    "stroke_width",
                    0.5,
                    0.1,
                    0.05,
                    MM,
                    "2",
                    "mm: stroke width w (the paper: t ≥ 2)",
                ),
                choice(
                    "join",
                    &["round", "miter"],
                    "round",
                    "stroke joins and ends",
                ),
                text("label", "a label from `labels`, for rule targets"),
            ]);
            v
        }
        Entry::Rule(i) => rule_fields(&p.rules[i]),
        Entry::Tiling => {
            let mut v = vec![
                choice(
                    "lattice",
                    &["square", "brick", "hexagonal", "triangular"],
                    "square",
                    "how tiles are placed",
                ),
                num(
                    "gap",
                    0.5,
                    0.1,
                    0.0,
                    MM,
                    "2",
                    "mm: inter-unit gap g (the paper: 1 to 5)",
                ),
                int(
                    "count.0",
                    1.0,
                    1000.0,
                    "3",
                    "columns (absent: fill the fabric)",
                ),
                int(
                    "count.1",
                    1.0,
                    1000.0,
                    "3",
                    "rows (absent: fill the fabric)",
                ),
                num(
                    "row_offset",
                    0.1,
                    0.01,
                    0.0,
                    1.0,
                    "0.5",
                    "brick: row shift as a fraction of Δx",
                ),
                choice(
                    "alternate",
                    &[
                        "none",
                        "mirror_rows",
                        "mirror_columns",
                        "mirror_checker",
                        "rotate_rows",
                        "rotate_columns",
                        "rotate_checker",
                    ],
                    "none",
                    "mirror or rotate every other row, column or tile",
                ),
                num(
                    "alternate_angle",
                    15.0,
                    1.0,
                    -360.0,
                    360.0,
                    "180",
                    "degrees for the rotating alternations",
                ),
                choice(
                    "trim",
                    &["clip", "whole"],
                    "clip",
                    "at the fabric edge: clip tiles or keep whole ones",
                ),
            ];
            match p.tiling.fabric.shape {
                crate::pattern::rule::RegionShape::Circle => v.push(num(
                    "fabric.radius",
                    5.0,
                    1.0,
                    1.0,
                    MM,
                    "75",
                    "mm: fabric radius",
                )),
                crate::pattern::rule::RegionShape::Rect => v.extend([
                    num(
                        "fabric.size.0",
                        5.0,
                        1.0,
                        1.0,
                        MM,
                        "150",
                        "mm: fabric width",
                    ),
                    num(
                        "fabric.size.1",
                        5.0,
                        1.0,
                        1.0,
                        MM,
                        "150",
                        "mm: fabric height",
                    ),
                ]),
                crate::pattern::rule::RegionShape::Polygon => {}
            }
            v
        }
        Entry::Relief => {
            let mut v = vec![
                choice(
                    "kind",
                    &["extrude", "loft", "hollow"],
                    "extrude",
                    "straight, tapered or hollow relief",
                ),
                num("height", 0.5, 0.1, 0.1, 1000.0, "2", "mm: relief height h"),
            ];
            match p.relief.kind {
                crate::pattern::sections::ReliefKind::Loft => v.extend([
                    num(
                        "top_scale",
                        0.05,
                        0.01,
                        0.01,
                        1.0,
                        "1",
                        "loft: top outline scale",
                    ),
                    num(
                        "chamfer",
                        0.2,
                        0.05,
                        0.0,
                        100.0,
                        "",
                        "loft: chamfer inset, mm",
                    ),
                    num(
                        "roof",
                        0.2,
                        0.05,
                        0.0,
                        100.0,
                        "",
                        "loft: pyramid roof height, mm",
                    ),
                ]),
                crate::pattern::sections::ReliefKind::Hollow => v.extend([
                    num(
                        "wall",
                        0.2,
                        0.05,
                        0.1,
                        100.0,
                        "1",
                        "hollow: wall thickness, mm",
                    ),
                    flag("open_top", "false", "hollow: leave the top open"),
                    num(
                        "perforation",
                        0.5,
                        0.1,
                        0.1,
                        100.0,
                        "",
                        "hollow: perforation hole diameter, mm",
                    ),
                ]),
                crate::pattern::sections::ReliefKind::Extrude => {}
            }
            v.extend([
                choice(
                    "base",
                    &["none", "region", "tile"],
                    "none",
                    "a base plate under the fabric or each tile",
                ),
                num(
                    "base_thickness",
                    0.2,
                    0.05,
                    0.1,
                    100.0,
                    "0.6",
                    "mm: base plate thickness",
                ),
            ]);
            v
        }
        Entry::Print => vec![
            choice(
                "material",
                &["pla", "abs", "tpu"],
                "pla",
                "material profile for checks and slicing",
            ),
            text("printer", "printer profile name (see `tessera profiles`)"),
            num(
                "adhesion_height",
                0.2,
                0.05,
                0.0,
                1000.0,
                "1",
                "mm printed before the pause for the fabric",
            ),
            num(
                "fabric_thickness",
                0.1,
                0.05,
                0.0,
                20.0,
                "0.5",
                "mm: every layer after the pause is raised by it",
            ),
            num(
                "min_thickness",
                0.5,
                0.1,
                0.0,
                100.0,
                "2",
                "mm: thinnest printable part t",
            ),
            num(
                "min_gap",
                0.5,
                0.1,
                0.0,
                100.0,
                "1",
                "mm: narrowest opening g",
            ),
            num(
                "min_radius",
                0.5,
                0.1,
                0.0,
                100.0,
                "1",
                "mm: tightest bend r",
            ),
        ],
    }
}

fn rule_fields(r: &Rule) -> Vec<Field> {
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
        Rule::Replace(x) => {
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
        Rule::Add(x) => {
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
        Rule::Repeat(_) => v.extend([
            int(
                "count",
                1.0,
                500.0,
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
        ]),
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
        Rule::Screen(x) => {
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
        Rule::Bezier(_) => {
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

/// A primitive field of a shape nested under `key` (R1's `with`, R2's
/// `shape`); the paths are static, so the few in use are spelled out.
fn prefixed(f: Field, key: &str) -> Field {
    let path = match (key, f.path) {
        ("with", "shape") => "with.shape",
        ("with", "sides") => "with.sides",
        ("with", "points") => "with.points",
        ("with", "inner_ratio") => "with.inner_ratio",
        ("with", "segments") => "with.segments",
        ("shape", "shape") => "shape.shape",
        ("shape", "sides") => "shape.sides",
        ("shape", "points") => "shape.points",
        ("shape", "inner_ratio") => "shape.inner_ratio",
        ("shape", "segments") => "shape.segments",
        _ => f.path,
    };
    Field { path, ..f }
}

/// The value at a dotted path.
pub fn get<'a>(t: &'a Table, path: &str) -> Option<&'a Value> {
    let mut parts = path.split('.');
    let mut cur = t.get(parts.next()?)?;
    for k in parts {
        cur = match (cur, k.parse::<usize>()) {
            (Value::Array(a), Ok(i)) => a.get(i)?,
            (Value::Table(t), _) => t.get(k)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// Set (or with `None`, remove) the value at a dotted path. A missing array
/// is made from `fill` (the defaults of its elements); removing an element
/// of an array removes the whole array.
pub fn set(t: &mut Table, path: &str, v: Option<Value>, fill: &[Value]) {
    let parts: Vec<&str> = path.split('.').collect();
    set_in(t, &parts, v, fill);
}

fn set_in(t: &mut Table, parts: &[&str], v: Option<Value>, fill: &[Value]) {
    let (k, rest) = (parts[0], &parts[1..]);
    if rest.is_empty() {
        match v {
            Some(v) => {
                t.insert(k.to_string(), v);
            }
            None => {
                t.remove(k);
            }
        }
        return;
    }
    if let Ok(i) = rest[0].parse::<usize>()
        && rest.len() == 1
    {
        match v {
            None => {
                t.remove(k);
            }
            Some(v) => {
                let a = t
                    .entry(k.to_string())
                    .or_insert_with(|| Value::Array(fill.to_vec()));
                if let Value::Array(a) = a {
                    while a.len() <= i {
                        a.push(fill.get(a.len()).cloned().unwrap_or(Value::Float(0.0)));
                    }
                    a[i] = v;
                }
            }
        }
        return;
    }
    let sub = t
        .entry(k.to_string())
        .or_insert_with(|| Value::Table(Table::new()));
    if let Value::Table(s) = sub {
        set_in(s, rest, v, fill);
    }
}

/// Parse a default or typed value as TOML (`5`, `"x"`, `[1, 2]`, `true`).
/// A bare word that is not TOML (`center`) is a string; `""` is nothing.
pub fn parse_value(s: &str) -> Option<Value> {
    if s.is_empty() {
        return None;
    }
    match toml::from_str::<Table>(&format!("v = {s}")) {
        Ok(t) => t.get("v").cloned(),
        Err(_) => Some(Value::String(s.to_string())),
    }
}

/// A value for showing: numbers without float noise, strings bare.
pub fn show(v: &Value) -> String {
    match v {
        Value::Float(f) => fmt_num(*f),
        Value::Integer(i) => i.to_string(),
        Value::String(s) => s.clone(),
        Value::Boolean(b) => if *b { "on" } else { "off" }.into(),
        Value::Array(a) => format!("[{}]", a.iter().map(show).collect::<Vec<_>>().join(", ")),
        other => other.to_string(),
    }
}

/// A number with at most four decimals and no trailing zeros.
pub fn fmt_num(f: f64) -> String {
    let s = format!("{f:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

fn as_f64(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The value shown for a field: the stored one, or its default, or `None`
/// when it is unset and has no default.
pub fn current(t: &Table, f: &Field) -> Option<Value> {
    get(t, f.path).cloned().or_else(|| parse_value(f.default))
}

/// The fill used to create a missing array around `f` (its siblings'
/// defaults, read from the other fields of the entry).
fn fill_for(f: &Field, all: &[Field], t: &Table) -> Vec<Value> {
    let Some((base, _)) = f.path.rsplit_once('.') else {
        return Vec::new();
    };
    if get(t, base).is_some() {
        return Vec::new();
    }
    (0..4)
        .map_while(|i| {
            let p = format!("{base}.{i}");
            all.iter().find(|g| g.path == p).map(|g| {
                let v = parse_value(g.default).unwrap_or(Value::Float(0.0));
                to_kind(&v, &g.kind).unwrap_or(v)
            })
        })
        .collect()
}

/// Convert a number to the TOML type its field stores.
fn to_kind(v: &Value, k: &Kind) -> Option<Value> {
    match k {
        Kind::Num { int: true, .. } => as_f64(v).map(|f| Value::Integer(f.round() as i64)),
        Kind::Num { int: false, .. } => as_f64(v).map(Value::Float),
        _ => Some(v.clone()),
    }
}

/// A change to one field.
#[derive(Clone, Debug, PartialEq)]
pub enum Change {
    /// Step a number by `steps` (coarse) or a choice by `steps` options,
    /// or flip a switch.
    Nudge { steps: i32, fine: bool },
    /// Set from typed text.
    Typed(String),
    /// Back to the default (remove the key).
    Clear,
}

/// Apply a change to field `f` of an entry's table. Errors say what would
/// be valid.
pub fn change(t: &mut Table, f: &Field, all: &[Field], c: &Change) -> Result<(), String> {
    let fill = fill_for(f, all, t);
    let cur = current(t, f);
    let new: Option<Value> = match (c, &f.kind) {
        (Change::Clear, _) => None,
        (
            Change::Nudge { steps, fine },
            Kind::Num {
                coarse,
                fine: fs,
                min,
                max,
                int,
            },
        ) => {
            let base = cur.as_ref().and_then(as_f64).unwrap_or(min.max(0.0));
            let step = if *fine { *fs } else { *coarse };
            // snap to the step's grid so repeated nudges stay round
            let mut x = base + step * *steps as f64;
            let q = (x / fs).round() * fs;
            if (q - x).abs() < fs * 1e-6 {
                x = q;
            }
            x = (x * 1e6).round() / 1e6;
            let x = x.clamp(*min, *max);
            Some(if *int {
                Value::Integer(x.round() as i64)
            } else {
                Value::Float(x)
            })
        }
        (Change::Nudge { steps, .. }, Kind::Choice(opts)) => {
            let i = cur
                .as_ref()
                .and_then(|v| v.as_str())
                .and_then(|s| opts.iter().position(|o| *o == s));
            let n = opts.len() as i32;
            let j = match i {
                Some(i) => (i as i32 + steps).rem_euclid(n),
                None if *steps >= 0 => 0,
                None => n - 1,
            };
            Some(Value::String(opts[j as usize].to_string()))
        }
        (Change::Nudge { .. }, Kind::Bool) => {
            let b = cur.as_ref().and_then(|v| v.as_bool()).unwrap_or(false);
            Some(Value::Boolean(!b))
        }
        (Change::Nudge { .. }, Kind::Text) => return Err("type a value: press Enter".into()),
        (Change::Typed(s), k) => Some(typed(s.trim(), f, k)?),
    };
    if let (Some(Value::String(s)), Kind::Text) = (&new, &f.kind)
        && s.is_empty()
    {
        set(t, f.path, None, &fill);
        return Ok(());
    }
    set(t, f.path, new, &fill);
    Ok(())
}

fn typed(s: &str, f: &Field, k: &Kind) -> Result<Value, String> {
    match k {
        Kind::Num { min, max, int, .. } => {
            let x: f64 = s.parse().map_err(|_| {
                format!(
                    "`{s}` is not a number; {} takes {} to {}",
                    f.path,
                    fmt_num(*min),
                    fmt_num(*max)
                )
            })?;
            if !x.is_finite() || x < *min || x > *max {
                return Err(format!(
                    "{} = {s} is out of range: {} to {}",
                    f.path,
                    fmt_num(*min),
                    fmt_num(*max)
                ));
            }
            if *int && x.fract() != 0.0 {
                return Err(format!("{} takes a whole number", f.path));
            }
            Ok(if *int {
                Value::Integer(x as i64)
            } else {
                Value::Float(x)
            })
        }
        Kind::Bool => match s {
            "on" | "true" | "yes" | "1" => Ok(Value::Boolean(true)),
            "off" | "false" | "no" | "0" => Ok(Value::Boolean(false)),
            _ => Err(format!("{} is on or off", f.path)),
        },
        Kind::Choice(opts) => {
            if opts.contains(&s) {
                Ok(Value::String(s.into()))
            } else if f.path.ends_with("pivot")
                && let Some(v @ Value::Array(_)) = parse_value(s)
            {
                Ok(v)
            } else {
                Err(format!("{} is one of: {}", f.path, opts.join(", ")))
            }
        }
        Kind::Text => Ok(Value::String(s.into())),
    }
}

/// The keys that only some shapes take; switching the shape drops the ones
/// the new shape does not take and gives the ones it needs.
pub fn reshape(t: &mut Table, prefix: &str, kind: &str) {
    let sub: &mut Table = if prefix.is_empty() {
        t
    } else {
        match t.get_mut(prefix) {
            Some(Value::Table(s)) => s,
            _ => return,
        }
    };
    let keep: &[&str] = match kind {
        "ngon" => &["sides"],
        "star" => &["points", "inner_ratio"],
        "circle" => &["segments", "tolerance"],
        _ => &[],
    };
    for k in [
        "sides",
        "points",
        "inner_ratio",
        "segments",
        "tolerance",
        "vertices",
    ] {
        if !keep.contains(&k) {
            sub.remove(k);
        }
    }
    match kind {
        "ngon" => {
            sub.entry("sides").or_insert(Value::Integer(7));
        }
        "star" => {
            sub.entry("points").or_insert(Value::Integer(5));
        }
        _ => {}
    }
}
