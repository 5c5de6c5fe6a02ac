//! The fields of the pattern's sections: the primitive, the tiling, the
//! relief and the print limits.

use super::{
    Absent, Field, MAX_COUNT_AXIS, MAX_FACTOR, MAX_GAP, MAX_LIMIT_MM, MAX_MM as MM, MAX_PAUSE_MM,
    MAX_RELIEF_MM, REGION_KEYS, angle, choice, flag, int, num, primitive_fields, text,
};
use crate::pattern::Pattern;
use crate::pattern::sections::{
    ADHESION_HEIGHT, ALTERNATE_ANGLE, Alternate, BaseMode, DEFAULT_FABRIC_THICKNESS, FABRIC_SIDE,
    GAP, Lattice, MIN_GAP, MIN_RADIUS, MIN_THICKNESS, RELIEF_HEIGHT, ROW_OFFSET, ReliefKind, Trim,
};

/// The primitive S: its shape, size, placement and paint.
pub fn primitive(p: &Pattern) -> Vec<Field> {
    let mut v = primitive_fields(p.primitive.shape, false);
    // the tile takes its place and size from the tiling
    if p.primitive.shape != crate::pattern::ShapeKind::Tile {
        v.extend([
            num(
                "size",
                1.0,
                0.1,
                0.1,
                MM,
                Absent::Num(10.0),
                "mm: edge length, or diameter of circles and stars",
            ),
            num(
                "center.0",
                1.0,
                0.1,
                -MM,
                MM,
                Absent::Num(0.0),
                "mm: centre x",
            ),
            num(
                "center.1",
                1.0,
                0.1,
                -MM,
                MM,
                Absent::Num(0.0),
                "mm: centre y",
            ),
            angle("rotation", "degrees counter-clockwise"),
        ]);
    }
    v.extend([
        num(
            "fillet",
            0.5,
            0.1,
            0.0,
            MM,
            Absent::Num(0.0),
            "mm: corner fillet radius (0 = sharp)",
        ),
        choice(
            "paint",
            crate::pattern::PaintMode::NAMES,
            Absent::Word("stroke"),
            "stroke the outline, or fill it",
        ),
        num(
            "stroke_width",
            0.5,
            0.1,
            0.05,
            MAX_FACTOR,
            Absent::Num(2.0),
            "mm: stroke width w (the paper: t ≥ 2)",
        ),
        choice(
            "join",
            crate::geom::clip::Join::NAMES,
            Absent::Word("round"),
            "stroke joins and ends",
        ),
        text("label", "a label from `labels`, for rule targets"),
    ]);
    v
}

/// The tiling: lattice, gap, counts, alternation, fabric and variation.
pub fn tiling(p: &Pattern) -> Vec<Field> {
    let kind = choice(
        "kind",
        &crate::pattern::sections::TilingKind::NAMES,
        Absent::Word("lattice"),
        p.tiling.kind.describe(),
    );
    if p.tiling.kind.is_grown() {
        return grown(p, kind);
    }
    let mut v = lattice(kind);
    v.push(choice(
        "symmetry",
        &crate::pattern::sections::Symmetry::NAMES,
        Absent::Word("none"),
        p.tiling.symmetry.describe(),
    ));
    if !p.tiling.symmetry.is_none() {
        v.extend(cell(p));
    }
    v.extend(fabric(p));
    v
}

/// A grown tiling's fields (isohedral, Penrose, the hat): its `kind`
/// field, an isohedral type's own, the edge, the gap, the trim and the
/// fabric.
fn grown(p: &Pattern, kind: Field) -> Vec<Field> {
    let mut v = vec![kind];
    if p.tiling.kind == crate::pattern::sections::TilingKind::Isohedral {
        v.extend(isohedral(p));
    }
    v.extend([
            num(
                "edge",
                0.5,
                0.1,
                crate::pattern::spec::MIN_EDGE,
                MM,
                Absent::Auto,
                "mm: the tiles' edge (hats: the short edges; isohedral: the mean side; absent: as short as keeps the motifs the gap apart)",
            ),
            gap("mm: the least gap between motifs, which the edge keeps when absent"),
            trim(),
        ]);
    v.extend(fabric(p));
    v
}

/// A lattice's fields after its `kind` field: the lattice, the gap, the
/// counts, the row offset, the alternation and the trim.
fn lattice(kind: Field) -> Vec<Field> {
    vec![
        kind,
        choice(
            "lattice",
            Lattice::NAMES,
            Absent::Word("square"),
            "how tiles are placed",
        ),
        gap("mm: inter-unit gap g (the paper: 1 to 5)"),
        int(
            "count.0",
            1.0,
            MAX_COUNT_AXIS as f64,
            Absent::Int(3),
            "columns (absent: fill the fabric)",
        ),
        int(
            "count.1",
            1.0,
            MAX_COUNT_AXIS as f64,
            Absent::Int(3),
            "rows (absent: fill the fabric)",
        ),
        num(
            "row_offset",
            0.1,
            0.01,
            0.0,
            1.0,
            Absent::Num(ROW_OFFSET),
            "brick: row shift as a fraction of Δx",
        ),
        choice(
            "alternate",
            Alternate::NAMES,
            Absent::Word("none"),
            "mirror or rotate every other row, column or tile",
        ),
        num(
            "alternate_angle",
            15.0,
            1.0,
            -360.0,
            360.0,
            Absent::Num(ALTERNATE_ANGLE),
            "degrees for the rotating alternations",
        ),
        trim(),
    ]
}

/// A wallpaper group's cell: its sides, and its angle where the group
/// leaves it free.
fn cell(p: &Pattern) -> Vec<Field> {
    let mut v = vec![
        num(
            "cell.0",
            1.0,
            0.1,
            0.1,
            MM,
            Absent::Auto,
            "mm: cell side a (absent: as small as keeps the copies the gap apart)",
        ),
        num(
            "cell.1",
            1.0,
            0.1,
            0.1,
            MM,
            Absent::Auto,
            "mm: cell side b (p4*, p3* and p6*: equal to a)",
        ),
    ];
    if p.tiling.symmetry.fixed_angle().is_none() {
        v.push(num(
            "cell_angle",
            5.0,
            1.0,
            20.0,
            160.0,
            Absent::Num(90.0),
            "degrees between the cell's sides (p1, p2)",
        ));
    }
    v
}

/// An isohedral tiling's own fields: its type, each of the type's
/// parameters (Tactile's value shown when unset) and the edges' bend.
fn isohedral(p: &Pattern) -> Vec<Field> {
    use crate::geom::isohedral::{MAX_CURVE, MAX_PARAMETER, defaults, types};
    const PATHS: [&str; 6] = [
        "parameters.0",
        "parameters.1",
        "parameters.2",
        "parameters.3",
        "parameters.4",
        "parameters.5",
    ];
    let mut v = vec![int(
        "type",
        1.0,
        93.0,
        Absent::Unset,
        "Tactile's isohedral type IH1 to IH93 (81 of them; `tessera info` names its edges)",
    )];
    let ty = p.tiling.ih_type.unwrap_or(0) as usize;
    if types().contains(&ty) {
        for (k, d) in defaults(ty).unwrap_or_default().into_iter().enumerate() {
            v.push(num(
                PATHS[k],
                0.05,
                0.01,
                -MAX_PARAMETER,
                MAX_PARAMETER,
                Absent::Num(d),
                "a free parameter of the type, which moves its corners (Tactile's value shown until set)",
            ));
        }
    }
    v.push(num(
        "curve",
        0.05,
        0.01,
        -MAX_CURVE,
        MAX_CURVE,
        Absent::Num(0.0),
        "how far each edge bends, a share of its length: J leans, U arches twice, S waves, I stays straight",
    ));
    v
}

/// The gap g, in every kind of tiling, with its help.
fn gap(help: &'static str) -> Field {
    num("gap", 0.5, 0.1, 0.0, MAX_GAP, Absent::Num(GAP), help)
}

/// The trim at the fabric's edge, which every kind of tiling takes.
fn trim() -> Field {
    choice(
        "trim",
        Trim::NAMES,
        Absent::Word("clip"),
        "at the fabric edge: clip tiles or keep whole ones",
    )
}

/// The parameter panel's fields of the fabric's [`REGION_KEYS`]: a
/// rectangle's size, a circle's radius, a garment piece's name (its
/// origin, centre, file and layer are typed into the file).
const FABRIC_FIELDS: &[Field] = &[
    num(
        "fabric.size.0",
        5.0,
        1.0,
        1.0,
        MM,
        Absent::Num(FABRIC_SIDE),
        "mm: fabric width",
    ),
    num(
        "fabric.size.1",
        5.0,
        1.0,
        1.0,
        MM,
        Absent::Num(FABRIC_SIDE),
        "mm: fabric height",
    ),
    num(
        "fabric.radius",
        5.0,
        1.0,
        1.0,
        MM,
        Absent::Num(FABRIC_SIDE / 2.0),
        "mm: fabric radius",
    ),
    text(
        "fabric.piece",
        "a garment piece by name: ←/→ go through the file's (tessera info FILE lists them)",
    ),
];

/// The fabric's own keys, those of [`REGION_KEYS`] its shape takes that
/// the panel shows; several pieces are each stepped through on their own.
fn fabric(p: &Pattern) -> Vec<Field> {
    let f = &p.tiling.fabric;
    let mut v = Vec::new();
    for k in REGION_KEYS.iter().filter(|k| k.applies_to(f.shape)) {
        match (k.key, &f.pieces) {
            ("pieces", Some(all)) => v.extend(PIECES_AT.iter().take(all.len()).map(|path| {
                text(
                    path,
                    "one of the pieces printed side by side: ←/→ go through the file's",
                )
            })),
            // (several pieces take the place of one)
            ("piece", Some(_)) => {}
            (key, _) => v.extend(FABRIC_FIELDS.iter().filter(|fd| {
                fd.path
                    .strip_prefix("fabric.")
                    .is_some_and(|t| t.split('.').next() == Some(key))
            })),
        }
    }
    v
}

/// The editor's fields of a fabric's `pieces`, the first few of them.
pub const PIECES_AT: [&str; 8] = [
    "fabric.pieces.0",
    "fabric.pieces.1",
    "fabric.pieces.2",
    "fabric.pieces.3",
    "fabric.pieces.4",
    "fabric.pieces.5",
    "fabric.pieces.6",
    "fabric.pieces.7",
];

/// The relief: its kind and that kind's keys, and the base plate.
pub fn relief(p: &Pattern) -> Vec<Field> {
    let mut v = vec![
        choice(
            "kind",
            ReliefKind::NAMES,
            Absent::Word("extrude"),
            "straight, tapered or hollow relief",
        ),
        num(
            "height",
            0.5,
            0.1,
            0.1,
            MAX_RELIEF_MM,
            Absent::Num(RELIEF_HEIGHT),
            "mm: relief height h",
        ),
    ];
    match p.relief.kind {
        crate::pattern::sections::ReliefKind::Loft => v.extend([
            num(
                "top_scale",
                0.05,
                0.01,
                0.01,
                1.0,
                Absent::Num(1.0),
                "loft: top outline scale",
            ),
            num(
                "chamfer",
                0.2,
                0.05,
                0.0,
                100.0,
                Absent::Unset,
                "loft: chamfer inset, mm",
            ),
            num(
                "roof",
                0.2,
                0.05,
                0.0,
                100.0,
                Absent::Unset,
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
                Absent::Num(1.0),
                "hollow: wall thickness, mm",
            ),
            flag(
                "open_top",
                Absent::Bool(false),
                "hollow: leave the top open",
            ),
            num(
                "perforation",
                0.5,
                0.1,
                0.1,
                100.0,
                Absent::Unset,
                "hollow: perforation hole diameter, mm",
            ),
        ]),
        crate::pattern::sections::ReliefKind::Extrude => {}
    }
    v.extend([
        choice(
            "base",
            BaseMode::NAMES,
            Absent::Word("none"),
            "a base plate under the fabric or each tile",
        ),
        num(
            "base_thickness",
            0.2,
            0.05,
            0.1,
            100.0,
            Absent::Num(crate::pattern::resolve::DEFAULT_BASE),
            "mm: base plate thickness",
        ),
    ]);
    v
}

/// The print section: material, printer, pause and limits.
pub fn print() -> Vec<Field> {
    vec![
        choice(
            "material",
            crate::pattern::sections::MATERIALS,
            Absent::Word(crate::pattern::sections::DEFAULT_MATERIAL),
            "material profile for checks and slicing",
        ),
        text("printer", "printer profile name (see `tessera profiles`)"),
        num(
            "adhesion_height",
            0.2,
            0.05,
            0.0,
            MAX_PAUSE_MM,
            Absent::Num(ADHESION_HEIGHT),
            "mm printed before the pause for the fabric",
        ),
        num(
            "fabric_thickness",
            0.1,
            0.05,
            0.0,
            MAX_PAUSE_MM,
            Absent::Num(DEFAULT_FABRIC_THICKNESS),
            "mm: every layer after the pause is raised by it (unset: the fabric profile's)",
        ),
        num(
            "min_thickness",
            0.5,
            0.1,
            0.1,
            MAX_LIMIT_MM,
            Absent::Num(MIN_THICKNESS),
            "mm: thinnest printable part t",
        ),
        num(
            "min_gap",
            0.5,
            0.1,
            0.1,
            MAX_LIMIT_MM,
            Absent::Num(MIN_GAP),
            "mm: narrowest opening g",
        ),
        num(
            "min_radius",
            0.5,
            0.1,
            0.1,
            MAX_LIMIT_MM,
            Absent::Num(MIN_RADIUS),
            "mm: tightest bend r",
        ),
    ]
}
