//! The file's optional relief keys resolved once into typed values, with
//! their defaults applied and their conflicts refused: what the relief
//! builder, the SCAD export and the checks read instead of the `Option`s.

use super::sections::{BaseMode, Relief, ReliefKind};
use crate::error::Problem;

/// Default base plate thickness, mm.
pub const DEFAULT_BASE: f64 = 1.0;

/// How the top of a loft is made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoftTop {
    /// The top scaled by this factor about each piece's centroid (1: the
    /// walls stand straight).
    Scale(f64),
    /// A chamfer this many mm wide and high along the top edge.
    Chamfer(f64),
    /// A faceted pyramid this many mm high over each piece.
    Roof(f64),
}

/// How the top of a hollow relief is made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HollowTop {
    Open,
    Closed,
    /// Closed, and pierced by round holes of this diameter, mm.
    Perforated(f64),
}

/// The solid a relief makes of each piece.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReliefShape {
    Extrude,
    Loft(LoftTop),
    /// Walls and floor `wall` mm thick around a cavity.
    Hollow {
        wall: f64,
        top: HollowTop,
    },
}

/// The base plate under the texture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Base {
    /// Region or Tile (never None).
    pub mode: BaseMode,
    /// mm.
    pub thickness: f64,
}

/// A relief section resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReliefPlan {
    pub shape: ReliefShape,
    /// The height h where no tile has its own, mm.
    pub height: f64,
    pub base: Option<Base>,
}

impl Relief {
    /// The typed relief, or the first conflict between its keys.
    pub fn resolve(&self) -> Result<ReliefPlan, Problem> {
        let r = self;
        if r.perforation.is_some() && r.kind != ReliefKind::Hollow {
            return Err(Problem::field(
                "relief",
                "perforation",
                "perforations need kind = \"hollow\"",
                "set kind = \"hollow\" and wall, or remove `perforation`",
            ));
        }
        if r.perforation.is_some() && r.open_top == Some(true) {
            return Err(Problem::field(
                "relief",
                "perforation",
                "a perforated shell has a closed top with holes in it; open_top = true conflicts",
                "remove open_top, or remove perforation",
            ));
        }
        let shape = match r.kind {
            ReliefKind::Extrude => ReliefShape::Extrude,
            ReliefKind::Loft => ReliefShape::Loft(match (r.top_scale, r.chamfer, r.roof) {
                (s, None, None) => LoftTop::Scale(s.unwrap_or(1.0)),
                (None, Some(c), None) => LoftTop::Chamfer(c),
                (None, None, Some(h)) => LoftTop::Roof(h),
                _ => {
                    return Err(Problem::field(
                        "relief",
                        "kind",
                        "a loft takes one of top_scale, chamfer or roof",
                        "keep one of them",
                    ));
                }
            }),
            ReliefKind::Hollow => {
                let Some(wall) = r.wall else {
                    return Err(Problem::field(
                        "relief",
                        "wall",
                        "a hollow relief needs `wall`",
                        "wall = <mm>, the shell thickness",
                    ));
                };
                // a perforated top is a closed one; without perforations
                // the top is open unless the file closes it
                let top = match (r.perforation, r.open_top) {
                    (Some(d), _) => HollowTop::Perforated(d),
                    (None, Some(false)) => HollowTop::Closed,
                    (None, _) => HollowTop::Open,
                };
                ReliefShape::Hollow { wall, top }
            }
        };
        let base = (r.base != BaseMode::None).then(|| Base {
            mode: r.base,
            thickness: r.base_thickness.unwrap_or(DEFAULT_BASE),
        });
        Ok(ReliefPlan {
            shape,
            height: r.height,
            base,
        })
    }
}

impl ReliefPlan {
    /// The base plate's thickness, 0 without one, mm.
    pub fn base_thickness(&self) -> f64 {
        self.base.map_or(0.0, |b| b.thickness)
    }
}
