//! The `tiling` section: the lattice or the grown tiling, the wallpaper
//! group, the fabric, and the variations over the tiles.

use serde::{Deserialize, Serialize};

use crate::pattern::rule::Region;

/// The tiling's gap g, mm, where it is not given.
pub const GAP: f64 = 2.0;
/// A brick lattice's row shift, a fraction of Δx, where it is not given.
pub const ROW_OFFSET: f64 = 0.5;
/// The rotating alternations' angle, degrees, where it is not given.
pub const ALTERNATE_ANGLE: f64 = 180.0;
/// The side of the square fabric, mm, where none is given.
pub const FABRIC_SIDE: f64 = 150.0;

fn d_gap() -> f64 {
    GAP
}
fn d_fabric() -> Region {
    Region::rect([0.0, 0.0], [FABRIC_SIDE, FABRIC_SIDE])
}
fn d_half() -> f64 {
    ROW_OFFSET
}
fn d_180() -> f64 {
    ALTERNATE_ANGLE
}

/// Lattice translation (section 2.4): Δx, Δy are the motif's bounding box
/// plus the gap g.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tiling {
    /// square (default), brick, hexagonal or triangular.
    #[serde(default)]
    pub lattice: Lattice,
    /// Inter-unit gap g in mm (the paper uses 1 to 5), default 2.
    #[serde(default = "d_gap")]
    pub gap: f64,
    /// Exactly [columns, rows] tiles; without it the fabric is filled.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<[u32; 2]>,
    /// Brick: shift of every other row, as a fraction of Δx (default 0.5).
    #[serde(default = "d_half")]
    pub row_offset: f64,
    /// Mirror or rotate every other row, column or tile.
    #[serde(default)]
    pub alternate: Alternate,
    /// Degrees for the rotating alternations (default 180).
    #[serde(default = "d_180")]
    pub alternate_angle: f64,
    /// At the fabric boundary: clip the tiles (default) or keep whole tiles only.
    #[serde(default)]
    pub trim: Trim,
    /// The fabric region, default a 150 × 150 mm rectangle at the origin.
    #[serde(default = "d_fabric")]
    pub fabric: Region,
    /// Controlled variation fields.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub vary: Vec<Variation>,
    /// A wallpaper group (p1 … p6m): each lattice cell holds the group's
    /// copies of the motif. It sets the lattice.
    #[serde(default, skip_serializing_if = "Symmetry::is_none")]
    pub symmetry: Symmetry,
    /// With a symmetry: the cell's sides [a, b] in mm (the conventional,
    /// rectangular cell of cm and cmm); by default as small as keeps the
    /// copies the gap apart.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell: Option<[f64; 2]>,
    /// With p1 or p2: the angle between the cell's sides, degrees
    /// (default 90); the other groups fix it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell_angle: Option<f64>,
    /// How the tiles are laid: on a lattice (default), or as an
    /// aperiodic tiling (Penrose rhombs, hats).
    #[serde(default, skip_serializing_if = "TilingKind::is_lattice")]
    pub kind: TilingKind,
    /// With an aperiodic or isohedral kind: the tiles' edge in mm (a
    /// hat's short edges, its long ones √3 as long; an isohedral tile's
    /// mean side between its corners); by default as short as keeps the
    /// motifs the gap apart.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<f64>,
    /// With `kind = "isohedral"`: the type, by Tactile's number (IH1 to
    /// IH93; 81 of them).
    #[serde(default, rename = "type", skip_serializing_if = "Option::is_none")]
    pub ih_type: Option<u32>,
    /// With `kind = "isohedral"`: the type's own free parameters, as many
    /// as it has; by default Tactile's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameters: Option<Vec<f64>>,
    /// With `kind = "isohedral"`: how far each edge bends, as a share of
    /// its length (J edges lean, U edges arch twice, S edges wave, I
    /// edges stay straight); default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve: Option<f64>,
}

impl Tiling {
    /// An isohedral tiling's prototile, from its type, parameters and
    /// curve; the error says what is wrong, in words.
    pub fn prototile(&self) -> Result<crate::geom::isohedral::Prototile, String> {
        crate::geom::isohedral::Prototile::new(
            self.ih_type.unwrap_or(0) as usize,
            self.parameters.as_deref(),
            self.curve.unwrap_or(0.0),
        )
    }
}

impl Default for Tiling {
    fn default() -> Self {
        Tiling {
            lattice: Lattice::default(),
            gap: d_gap(),
            count: None,
            row_offset: d_half(),
            alternate: Alternate::default(),
            alternate_angle: d_180(),
            trim: Trim::default(),
            fabric: d_fabric(),
            vary: Vec::new(),
            symmetry: Symmetry::None,
            cell: None,
            cell_angle: None,
            kind: TilingKind::Lattice,
            edge: None,
            ih_type: None,
            parameters: None,
            curve: None,
        }
    }
}

/// How the fabric is tiled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default, Hash)]
#[serde(rename_all = "lowercase")]
pub enum TilingKind {
    /// A lattice, and on it a wallpaper group where `symmetry` names one.
    #[default]
    Lattice,
    /// One of Kaplan's isohedral types: copies of one tile, each sitting
    /// in the tiling as every other does.
    Isohedral,
    /// Penrose's P3: thick and thin rhombs, by subdivision.
    Penrose,
    /// Smith, Myers, Kaplan and Goodman-Strauss's hat monotile, by the
    /// H, T, P, F metatile substitution.
    Hat,
}

impl TilingKind {
    /// The kinds that can be built, as the files name them.
    pub const NAMES: [&'static str; 4] = ["lattice", "isohedral", "penrose", "hat"];

    pub fn name(self) -> &'static str {
        match self {
            TilingKind::Lattice => "lattice",
            TilingKind::Isohedral => "isohedral",
            TilingKind::Penrose => "penrose",
            TilingKind::Hat => "hat",
        }
    }

    pub fn is_lattice(&self) -> bool {
        *self == TilingKind::Lattice
    }

    /// A kind laid as a patch of tiles, each with its own frame and
    /// outline (aperiodic or isohedral), rather than as a lattice of
    /// the motif.
    pub fn is_grown(self) -> bool {
        self != TilingKind::Lattice
    }

    /// The labels its tiles carry.
    pub fn labels(self) -> &'static [TileLabel] {
        match self {
            TilingKind::Penrose => &[TileLabel::Thick, TileLabel::Thin],
            TilingKind::Hat => &[TileLabel::Hat, TileLabel::HatReflected],
            TilingKind::Isohedral => &[TileLabel::Tile],
            TilingKind::Lattice => &[],
        }
    }

    /// What it does, in a line: the editor's help for it.
    pub fn describe(self) -> &'static str {
        match self {
            TilingKind::Lattice => {
                "lattice: the motif repeated on a lattice (and a symmetry group)"
            }
            TilingKind::Isohedral => "isohedral: copies of one tile (Kaplan's 81 types)",
            TilingKind::Penrose => "penrose: thick and thin rhombs, never repeating (P3)",
            TilingKind::Hat => "hat: one tile and its mirror image, never repeating",
        }
    }
}

/// The label of a tile of an aperiodic tiling, which a variation may be
/// limited to (`on`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Hash, PartialOrd, Ord)]
#[serde(rename_all = "kebab-case")]
pub enum TileLabel {
    /// Penrose's thick rhomb (72° and 108°).
    Thick,
    /// Penrose's thin rhomb (36° and 144°).
    Thin,
    /// A hat.
    Hat,
    /// A hat's mirror image.
    HatReflected,
    /// An isohedral tile (each is a copy of the one prototile).
    Tile,
}

impl TileLabel {
    pub fn name(self) -> &'static str {
        match self {
            TileLabel::Thick => "thick",
            TileLabel::Thin => "thin",
            TileLabel::Hat => "hat",
            TileLabel::HatReflected => "hat-reflected",
            TileLabel::Tile => "tile",
        }
    }
}

/// A wallpaper group, or none (the plain lattice of `tiling.lattice`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default, Hash)]
#[serde(rename_all = "lowercase")]
pub enum Symmetry {
    #[default]
    None,
    P1,
    P2,
    Pm,
    Pg,
    Cm,
    Pmm,
    Pmg,
    Pgg,
    Cmm,
    P4,
    P4m,
    P4g,
    P3,
    P3m1,
    P31m,
    P6,
    P6m,
}

impl Symmetry {
    pub const ALL: [Symmetry; 17] = [
        Symmetry::P1,
        Symmetry::P2,
        Symmetry::Pm,
        Symmetry::Pg,
        Symmetry::Cm,
        Symmetry::Pmm,
        Symmetry::Pmg,
        Symmetry::Pgg,
        Symmetry::Cmm,
        Symmetry::P4,
        Symmetry::P4m,
        Symmetry::P4g,
        Symmetry::P3,
        Symmetry::P3m1,
        Symmetry::P31m,
        Symmetry::P6,
        Symmetry::P6m,
    ];

    /// The names the files use, `none` first.
    pub const NAMES: [&'static str; 18] = [
        "none", "p1", "p2", "pm", "pg", "cm", "pmm", "pmg", "pgg", "cmm", "p4", "p4m", "p4g", "p3",
        "p3m1", "p31m", "p6", "p6m",
    ];

    pub fn name(self) -> &'static str {
        match self {
            Symmetry::None => "none",
            g => Symmetry::NAMES[Symmetry::ALL.iter().position(|x| *x == g).unwrap_or(0) + 1],
        }
    }

    pub fn is_none(&self) -> bool {
        *self == Symmetry::None
    }

    /// What the group does, in a line: the editor's help for it.
    pub fn describe(self) -> &'static str {
        match self {
            Symmetry::None => "none: the plain lattice of `lattice`, no symmetry group",
            Symmetry::P1 => "p1: translations only, any cell angle",
            Symmetry::P2 => "p2: half turns, any cell angle",
            Symmetry::Pm => "pm: mirrors, all parallel",
            Symmetry::Pg => "pg: glide reflections, all parallel (mirror and half a cell on)",
            Symmetry::Cm => "cm: mirrors, with glides between them (a centred cell)",
            Symmetry::Pmm => "pmm: mirrors both ways; half turns where they cross",
            Symmetry::Pmg => "pmg: mirrors one way, glides across them, half turns off the mirrors",
            Symmetry::Pgg => "pgg: glides both ways, half turns off them",
            Symmetry::Cmm => "cmm: mirrors both ways, half turns on and off them (a centred cell)",
            Symmetry::P4 => "p4: 90° turns",
            Symmetry::P4m => "p4m: 90° turns, mirrors through every turn centre (the square's)",
            Symmetry::P4g => "p4g: 90° turns, mirrors off the turn centres",
            Symmetry::P3 => "p3: 120° turns",
            Symmetry::P3m1 => "p3m1: 120° turns, every turn centre on mirrors",
            Symmetry::P31m => "p31m: 120° turns, mirrors through some turn centres only",
            Symmetry::P6 => "p6: 60° turns",
            Symmetry::P6m => "p6m: 60° turns and mirrors (the hexagon's)",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Lattice {
    #[default]
    Square,
    /// Offset rows.
    Brick,
    /// Hexagonal packing: spacing is the motif's circumscribed diameter + g.
    Hexagonal,
    /// Rows of alternately upright and inverted tiles, packed as close as
    /// the gap allows.
    Triangular,
}

words!(Lattice {
    Square = "square",
    Brick = "brick",
    Hexagonal = "hexagonal",
    Triangular = "triangular",
});

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Alternate {
    #[default]
    None,
    MirrorRows,
    MirrorColumns,
    MirrorChecker,
    RotateRows,
    RotateColumns,
    RotateChecker,
}

words!(Alternate {
    None = "none",
    MirrorRows = "mirror_rows",
    MirrorColumns = "mirror_columns",
    MirrorChecker = "mirror_checker",
    RotateRows = "rotate_rows",
    RotateColumns = "rotate_columns",
    RotateChecker = "rotate_checker",
});

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Trim {
    #[default]
    Clip,
    Whole,
}

words!(Trim { Clip = "clip", Whole = "whole" });

/// What a variation field drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VaryParam {
    /// Tile rotation in degrees.
    Rotation,
    /// Tile scale factor.
    Scale,
    /// Relief height in mm (used by the relief stage).
    Height,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Field {
    /// Independent seeded random value per tile.
    Random,
    /// Perlin gradient noise sampled at the tile centre.
    Perlin,
    /// The grey value of a picture (`file`) under the tile centre, the
    /// picture stretched over the fabric's bounds: black 0, white 1.
    Image,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MapperKind {
    #[default]
    Linear,
    /// Smoothstep 3t² - 2t³.
    Ease,
    /// One period of a sine, 0.5 + 0.5 sin(2πt).
    Sine,
    /// Gaussian bell centred at 0.5.
    Bell,
    /// Piecewise linear through `points`.
    Custom,
}

/// A field in [0, 1] at each tile, mapped through a graph mapper onto
/// `range` of the driven parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variation {
    pub param: VaryParam,
    pub field: Field,
    #[serde(default)]
    pub seed: u64,
    /// Perlin: features per mm (default 0.02, one every 50 mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
    /// Perlin: octaves (1 to 8, default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub octaves: Option<u32>,
    #[serde(default)]
    pub mapper: MapperKind,
    /// Custom mapper: [x, y] points with x in [0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<[f64; 2]>>,
    /// [min, max] of the parameter: degrees, a factor, or mm.
    pub range: [f64; 2],
    /// Image: the picture (PNG), relative to the pattern's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Image: the picture as read when the pattern was loaded.
    #[serde(skip)]
    pub image: crate::pattern::picture::Picture,
    /// With an aperiodic tiling: only the tiles of this label vary.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub on: Option<TileLabel>,
}

impl Variation {
    /// The parameter's extreme values over all tiles: the range, widened
    /// by a custom mapper's points where they leave [0, 1].
    pub fn bounds(&self) -> (f64, f64) {
        let [a, b] = self.range;
        let start = (a.min(b), a.max(b));
        if self.mapper != MapperKind::Custom {
            return start;
        }
        self.points
            .as_deref()
            .unwrap_or(&[])
            .iter()
            .map(|p| a + (b - a) * p[1])
            .fold(start, |(lo, hi), y| (lo.min(y), hi.max(y)))
    }
}
