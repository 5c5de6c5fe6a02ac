//! The pattern's fields as data: for each section and each rule, its keys
//! with their kind, range, default and a line of help. The editor's
//! parameter panel lists and steps them, the validator's limits are the
//! constants here, and `tessera sweep` reads from them which keys take
//! whole numbers.
//! Adding a field means adding its line here (and its type and behaviour).

use toml::{Table, Value};

use crate::pattern::rule::RegionShape;
use crate::pattern::{Pattern, Rule, ShapeKind};

mod rules;
mod sections;

pub use rules::{RULES, RuleSpec, new_rule, rule_names, summary};

/// Largest tiling gap g, mm.
pub const MAX_GAP: f64 = 100.0;
/// Largest relief height and relief size (taper, chamfer, roof, wall,
/// perforation, base), mm.
pub const MAX_RELIEF_MM: f64 = 1000.0;
/// Largest scale factor of R1 and R3, and stroke width in mm.
pub const MAX_FACTOR: f64 = 1000.0;
/// Smallest scale factor of R1 and R3, either way: a millionth, below
/// which the shapes are gone at any printable size.
pub const MIN_FACTOR: f64 = 1e-6;
/// Largest scale from one R5 unit to the next.
pub const MAX_REPEAT_SCALE: f64 = 10.0;
/// Largest shear of R7, either way.
pub const MAX_SKEW: f64 = 10.0;
/// Largest adhesion height and fabric thickness, mm.
pub const MAX_PAUSE_MM: f64 = 100.0;
/// Largest printability limit (t, g, r), mm.
pub const MAX_LIMIT_MM: f64 = 100.0;
/// Largest `count` of a repetition rule.
pub const MAX_REPEAT: u32 = 500;
/// Largest side count of an n-gon, segment count of a circle.
pub const MAX_SIDES: u32 = 1000;
/// Largest star point count.
pub const MAX_STAR_POINTS: u32 = 200;
/// Largest size or coordinate in mm.
pub const MAX_MM: f64 = 10_000.0;
/// Largest tile count along one axis of `tiling.count`.
pub const MAX_COUNT_AXIS: u32 = 1000;
/// Shortest tile edge of an aperiodic tiling, mm: below it the tiles are
/// finer than a nozzle prints.
pub const MIN_EDGE: f64 = 0.5;
/// Largest angle in degrees, either way (a hundred thousand turns).
pub const MAX_DEGREES: f64 = 36_000_000.0;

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

/// What a field is when its key is absent: the value the build uses
/// then, typed as the field stores it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Absent {
    /// Not set, and absence means "none".
    Unset,
    /// Worked out by the build (shown as `auto`).
    Auto,
    Num(f64),
    Int(i64),
    /// A choice's word.
    Word(&'static str),
    Bool(bool),
}

impl Absent {
    /// The default as the TOML value a table would hold (`auto` as the
    /// word); none when unset.
    pub fn value(self) -> Option<Value> {
        Some(match self {
            Absent::Unset => return None,
            Absent::Auto => Value::String("auto".into()),
            Absent::Num(v) => Value::Float(v),
            Absent::Int(v) => Value::Integer(v),
            Absent::Word(w) => Value::String(w.into()),
            Absent::Bool(b) => Value::Boolean(b),
        })
    }

    /// The number the build uses, where the default is one.
    pub fn number(self) -> Option<f64> {
        match self {
            Absent::Num(v) => Some(v),
            Absent::Int(v) => Some(v as f64),
            _ => None,
        }
    }
}

/// One editable value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    /// Dotted path in the entry's table; a number indexes an array
    /// (`offset.0`).
    pub path: &'static str,
    pub kind: Kind,
    /// What the field is when its key is absent.
    pub default: Absent,
    /// A line of help for the status bar.
    pub help: &'static str,
}

pub(crate) const fn num(
    path: &'static str,
    coarse: f64,
    fine: f64,
    min: f64,
    max: f64,
    default: Absent,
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

/// An angle in degrees: steps of 5° (1° fine), one turn either way,
/// default 0.
pub(crate) const fn angle(path: &'static str, help: &'static str) -> Field {
    num(path, 5.0, 1.0, -360.0, 360.0, Absent::Num(0.0), help)
}

pub(crate) const fn int(
    path: &'static str,
    min: f64,
    max: f64,
    default: Absent,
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

pub(crate) const fn choice(
    path: &'static str,
    opts: &'static [&'static str],
    default: Absent,
    help: &'static str,
) -> Field {
    Field {
        path,
        kind: Kind::Choice(opts),
        default,
        help,
    }
}

pub(crate) const fn flag(path: &'static str, default: Absent, help: &'static str) -> Field {
    Field {
        path,
        kind: Kind::Bool,
        default,
        help,
    }
}

pub(crate) const fn text(path: &'static str, help: &'static str) -> Field {
    Field {
        path,
        kind: Kind::Text,
        default: Absent::Unset,
        help,
    }
}

/// Primitive shapes a user can switch to (a polygon needs vertices typed
/// into the file): the named shapes, the first seven of [`ShapeKind`]'s.
pub const SHAPES: &[&str] = ShapeKind::NAMES.split_at(7).0;
/// The primitive's shapes: those and an isohedral tiling's own tile.
pub const PRIMITIVE_SHAPES: &[&str] = &[
    ShapeKind::Triangle.name(),
    ShapeKind::Square.name(),
    ShapeKind::Pentagon.name(),
    ShapeKind::Hexagon.name(),
    ShapeKind::Ngon.name(),
    ShapeKind::Circle.name(),
    ShapeKind::Star.name(),
    ShapeKind::Tile.name(),
];
/// The kinds a rule's target may name: every shape but the tile.
pub(crate) const KINDS: &[&str] = ShapeKind::NAMES.split_at(9).0;
pub(crate) const PIVOTS: &[&str] = &crate::pattern::rule::Pivot::NAMES;

/// A key that belongs to some shapes only: the shapes it applies to, and
/// those in words for a `help:` line. The validator refuses it on any
/// other shape, and the parameter panel lists the panel's own (the
/// fields of `SHAPE_FIELDS`) for the shapes it applies to, in this
/// order.
#[derive(Clone, Copy, Debug)]
pub struct ShapeKey {
    pub key: &'static str,
    pub shapes: &'static [ShapeKind],
    pub words: &'static str,
    /// Written, as the panel's default, when the editor switches to a
    /// shape that takes it: the count an n-gon or a star is built from.
    pub written: bool,
}

impl ShapeKey {
    pub fn applies_to(&self, kind: ShapeKind) -> bool {
        self.shapes.contains(&kind)
    }

    /// What the editor writes for the key on switching to a shape that
    /// takes it ([`ShapeKey::written`]): the panel field's default.
    pub fn start(&self) -> Option<Value> {
        if !self.written {
            return None;
        }
        SHAPE_FIELDS
            .iter()
            .find(|f| f.path == self.key)
            .and_then(|f| f.default.value())
    }
}

/// The keys of the primitive (and of the shapes inside R1 and R2) that
/// only some shapes take.
pub const SHAPE_KEYS: &[ShapeKey] = &[
    shape_key("sides", &[ShapeKind::Ngon], "shape = \"ngon\"", true),
    shape_key("segments", &[ShapeKind::Circle], "circles", false),
    shape_key("tolerance", &[ShapeKind::Circle], "circles", false),
    shape_key("points", &[ShapeKind::Star], "stars", true),
    shape_key("inner_ratio", &[ShapeKind::Star], "stars", false),
    shape_key(
        "vertices",
        &[ShapeKind::Polygon],
        "shape = \"polygon\"",
        false,
    ),
];

const fn shape_key(
    key: &'static str,
    shapes: &'static [ShapeKind],
    words: &'static str,
    written: bool,
) -> ShapeKey {
    ShapeKey {
        key,
        shapes,
        words,
        written,
    }
}

/// A key that belongs to some region shapes only (the fabric's, and
/// R8's region): the shapes it applies to, and those in words for a
/// `help:` line. The validator refuses it on any other shape.
#[derive(Clone, Copy, Debug)]
pub struct RegionKey {
    pub key: &'static str,
    pub shapes: &'static [RegionShape],
    pub words: &'static str,
}

impl RegionKey {
    pub fn applies_to(&self, shape: RegionShape) -> bool {
        self.shapes.contains(&shape)
    }
}

/// The garment pieces' shapes, read from a file.
const PIECES: &[RegionShape] = &[RegionShape::Dxf, RegionShape::Svg];
/// [`PIECES`] in words.
const PIECE_WORDS: &str = "shape = \"dxf\" or \"svg\"";

/// The region keys that only some shapes take, in the order the
/// validator checks them. (A named piece's `outline = "sew"` and
/// `align = "grain"`, and `spacing`, depend on more than the shape, and
/// are checked where they are.)
pub const REGION_KEYS: &[RegionKey] = &[
    region_key("origin", &[RegionShape::Rect], "shape = \"rect\""),
    region_key("size", &[RegionShape::Rect], "shape = \"rect\""),
    region_key("center", &[RegionShape::Circle], "shape = \"circle\""),
    region_key("radius", &[RegionShape::Circle], "shape = \"circle\""),
    region_key("vertices", &[RegionShape::Polygon], "shape = \"polygon\""),
    region_key("file", PIECES, PIECE_WORDS),
    region_key(
        "layer",
        &[RegionShape::Dxf],
        "shape = \"dxf\" (an SVG piece is chosen by `id`)",
    ),
    region_key(
        "id",
        &[RegionShape::Svg],
        "shape = \"svg\" (a DXF piece is chosen by `layer`)",
    ),
    region_key("piece", PIECES, PIECE_WORDS),
    region_key("seam_allowance", PIECES, PIECE_WORDS),
    region_key("pieces", PIECES, PIECE_WORDS),
    region_key("scale", PIECES, PIECE_WORDS),
];

const fn region_key(
    key: &'static str,
    shapes: &'static [RegionShape],
    words: &'static str,
) -> RegionKey {
    RegionKey { key, shapes, words }
}

/// The parameter panel's fields of [`SHAPE_KEYS`] (a circle's tolerance
/// and a polygon's vertices are typed into the file).
const SHAPE_FIELDS: &[Field] = &[
    int(
        "sides",
        3.0,
        MAX_SIDES as f64,
        Absent::Int(7),
        "side count of the n-gon",
    ),
    int(
        "segments",
        3.0,
        MAX_SIDES as f64,
        Absent::Int(64),
        "segments of the circle",
    ),
    int(
        "points",
        3.0,
        MAX_STAR_POINTS as f64,
        Absent::Int(5),
        "star points",
    ),
    num(
        "inner_ratio",
        0.05,
        0.01,
        0.01,
        0.99,
        Absent::Num(0.5),
        "inner radius / outer radius",
    ),
];

pub(crate) fn primitive_fields(kind: ShapeKind, prefix: bool) -> Vec<Field> {
    // the same fields serve the primitive and the shapes inside R1 and R2
    let mut v = vec![if prefix {
        choice(
            "shape",
            SHAPES,
            Absent::Unset,
            "the shape S (R1 builds it in each replaced shape's frame)",
        )
    } else {
        choice(
            "shape",
            PRIMITIVE_SHAPES,
            Absent::Unset,
            "the primitive shape S (tile: an isohedral tiling's own tile)",
        )
    }];
    for k in SHAPE_KEYS.iter().filter(|k| k.applies_to(kind)) {
        v.extend(SHAPE_FIELDS.iter().filter(|f| f.path == k.key));
    }
    v
}

/// A number with at most four decimals and no trailing zeros.
pub fn fmt_num(f: f64) -> String {
    let s = format!("{f:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The fields of an entry, for its current state (a star shows its point
/// count, a loft its taper).
pub fn fields(e: Entry, p: &Pattern) -> Vec<Field> {
    match e {
        Entry::Primitive => sections::primitive(p),
        Entry::Rule(i) => rules::fields(&p.rules[i]),
        Entry::Tiling => sections::tiling(p),
        Entry::Relief => sections::relief(p),
        Entry::Print => sections::print(),
    }
}

/// Every shape a primitive can be but the tile: the named ones and the
/// polygon.
const SHAPE_KINDS: [ShapeKind; 8] = [
    ShapeKind::Triangle,
    ShapeKind::Square,
    ShapeKind::Pentagon,
    ShapeKind::Hexagon,
    ShapeKind::Ngon,
    ShapeKind::Circle,
    ShapeKind::Star,
    ShapeKind::Polygon,
];

/// Every field an entry can show, whatever its current shape or kind (a
/// sweep may set a loft's taper on an extruded pattern together with the
/// kind).
pub fn all_fields(e: Entry, p: &Pattern) -> Vec<Field> {
    use crate::pattern::rule::RegionShape;
    use crate::pattern::sections::ReliefKind;
    const REGIONS: [RegionShape; 3] =
        [RegionShape::Rect, RegionShape::Circle, RegionShape::Polygon];
    let mut states = vec![p.clone()];
    let mut with = |f: &dyn Fn(&mut Pattern)| {
        let mut q = p.clone();
        f(&mut q);
        states.push(q);
    };
    match e {
        Entry::Primitive => SHAPE_KINDS
            .iter()
            .for_each(|k| with(&|q| q.primitive.shape = *k)),
        Entry::Tiling => {
            REGIONS
                .iter()
                .for_each(|k| with(&|q| q.tiling.fabric.shape = *k));
            // a grown kind's edge, and an isohedral type of six parameters
            with(&|q| {
                q.tiling.kind = crate::pattern::sections::TilingKind::Isohedral;
                q.tiling.ih_type = Some(4);
            });
        }
        Entry::Relief => [ReliefKind::Extrude, ReliefKind::Loft, ReliefKind::Hollow]
            .iter()
            .for_each(|k| with(&|q| q.relief.kind = *k)),
        Entry::Rule(i) => {
            for k in SHAPE_KINDS {
                with(&|q| match &mut q.rules[i] {
                    Rule::Replace(x) => x.with.shape = k,
                    Rule::Add(x) => x.shape.shape = k,
                    _ => {}
                });
            }
            for k in REGIONS {
                with(&|q| {
                    if let Rule::Screen(x) = &mut q.rules[i] {
                        x.region.shape = k;
                    }
                });
            }
        }
        Entry::Print => {}
    }
    let mut out: Vec<Field> = Vec::new();
    for q in &states {
        for f in fields(e, q) {
            if !out.iter().any(|g| g.path == f.path) {
                out.push(f);
            }
        }
    }
    out
}

/// A primitive field of a shape nested under `key` (R1's `with`, R2's
/// `shape`); the paths are static, so the few in use are spelled out.
pub(crate) fn prefixed(f: Field, key: &str) -> Field {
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

#[cfg(test)]
mod tests {
    use super::{REGION_KEYS, SHAPE_FIELDS, SHAPE_KEYS, SHAPE_KINDS, primitive_fields};
    use crate::pattern::rule::RegionShape;
    use crate::pattern::{Primitive, ShapeKind};

    /// `s` with the shape key `key` given a valid value.
    fn with(mut s: Primitive, key: &str) -> Primitive {
        match key {
            "sides" => s.sides = Some(6),
            "segments" => s.segments = Some(32),
            "tolerance" => s.tolerance = Some(0.01),
            "points" => s.points = Some(5),
            "inner_ratio" => s.inner_ratio = Some(0.4),
            "vertices" => s.vertices = Some(vec![[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]]),
            _ => panic!("no value for {key}"),
        }
        s
    }

    // (the default fixture's pattern, to set keys on)
    use crate::pattern::default_pattern;

    /// `pat`, which gives `key`, has it refused as not applying to its
    /// shape `what` exactly when the table says `applies` is false, with
    /// the table's `words` in the help.
    fn refused_as_the_table_says(
        pat: &crate::pattern::Pattern,
        key: &str,
        applies: bool,
        words: &str,
        what: &dyn std::fmt::Debug,
    ) {
        let refused: Vec<_> = crate::pattern::validate::validate(pat)
            .into_iter()
            .filter(|p| p.message.starts_with(&format!("`{key}` does not apply")))
            .collect();
        if applies {
            assert!(refused.is_empty(), "{key} on {what:?}: {refused:?}");
        } else {
            assert_eq!(refused.len(), 1, "{key} on {what:?}");
            let help = refused[0].help.clone().unwrap_or_default();
            assert!(help.contains(words), "{help}");
        }
    }

    #[test]
    fn the_validator_refuses_a_shape_key_on_exactly_the_shapes_the_spec_leaves_out() {
        let base = default_pattern();
        for kind in SHAPE_KINDS {
            let mut bare = Primitive::of(kind);
            if kind == ShapeKind::Polygon {
                bare = with(bare, "vertices");
            } else {
                bare.size = Some(10.0);
            }
            if kind == ShapeKind::Ngon {
                bare = with(bare, "sides");
            }
            for k in SHAPE_KEYS {
                let mut pat = base.clone();
                pat.primitive = with(bare.clone(), k.key);
                assert!(pat.primitive.given(k.key));
                refused_as_the_table_says(&pat, k.key, k.applies_to(kind), k.words, &kind);
            }
            // the panel lists the shape's own fields, each a key of the spec
            let own: Vec<&str> = primitive_fields(kind, false)
                .iter()
                .skip(1)
                .map(|f| f.path)
                .collect();
            let want: Vec<&str> = SHAPE_KEYS
                .iter()
                .filter(|k| k.applies_to(kind) && SHAPE_FIELDS.iter().any(|f| f.path == k.key))
                .map(|k| k.key)
                .collect();
            assert_eq!(own, want, "{kind:?}");
        }
        assert!(
            SHAPE_FIELDS
                .iter()
                .all(|f| SHAPE_KEYS.iter().any(|k| k.key == f.path))
        );
    }

    #[test]
    fn the_validator_refuses_a_region_key_on_exactly_the_shapes_the_spec_leaves_out() {
        let base = default_pattern();
        // each key of the table given a value of its type (what else the
        // shape lacks is refused in other words, not these)
        let given = |key: &str| -> toml::Value {
            match key {
                "origin" | "center" => toml::Value::try_from([0.0, 0.0]).unwrap(),
                "size" => toml::Value::try_from([10.0, 10.0]).unwrap(),
                "vertices" => toml::Value::try_from([[0.0, 0.0], [9.0, 0.0], [0.0, 9.0]]).unwrap(),
                "radius" | "seam_allowance" | "scale" => toml::Value::Float(2.0),
                "pieces" => toml::Value::try_from(["a"]).unwrap(),
                _ => toml::Value::String("a".into()),
            }
        };
        let shapes = [
            RegionShape::Rect,
            RegionShape::Circle,
            RegionShape::Polygon,
            RegionShape::Dxf,
            RegionShape::Svg,
        ];
        for shape in shapes {
            for k in REGION_KEYS {
                let mut t = toml::Table::new();
                t.insert("shape".into(), toml::Value::String(shape.name().into()));
                t.insert(k.key.into(), given(k.key));
                let r: crate::pattern::rule::Region = toml::Value::Table(t).try_into().unwrap();
                assert!(r.given(k.key), "{}", k.key);
                let mut pat = base.clone();
                pat.tiling.fabric = r;
                refused_as_the_table_says(&pat, k.key, k.applies_to(shape), k.words, &shape);
            }
        }
    }

    /// The tiling panel shows the fabric keys its shape takes and no
    /// other: a rectangle's two sides, a circle's radius, a piece's name,
    /// and one field for each of several pieces in place of the name.
    #[test]
    fn the_fabric_panel_shows_the_keys_its_shape_takes() {
        let base = default_pattern();
        let shown = |shape: RegionShape, pieces: Option<Vec<String>>| {
            let mut pat = base.clone();
            pat.tiling.fabric.shape = shape;
            pat.tiling.fabric.pieces = pieces;
            super::sections::tiling(&pat)
                .into_iter()
                .filter_map(|f| f.path.strip_prefix("fabric."))
                .collect::<Vec<_>>()
        };
        for shape in [
            RegionShape::Rect,
            RegionShape::Circle,
            RegionShape::Polygon,
            RegionShape::Dxf,
            RegionShape::Svg,
        ] {
            for path in shown(shape, None) {
                let key = path.split('.').next().unwrap();
                let k = REGION_KEYS.iter().find(|k| k.key == key).unwrap();
                assert!(k.applies_to(shape), "{shape:?} shows {path}");
            }
        }
        assert_eq!(shown(RegionShape::Rect, None), ["size.0", "size.1"]);
        assert_eq!(shown(RegionShape::Circle, None), ["radius"]);
        assert!(shown(RegionShape::Polygon, None).is_empty());
        assert_eq!(shown(RegionShape::Svg, None), ["piece"]);
        let two = Some(vec!["a".to_string(), "b".to_string()]);
        assert_eq!(shown(RegionShape::Dxf, two), ["pieces.0", "pieces.1"]);
    }
}
