//! The regions: the fabric of a tiling and R8's, a rectangle, a circle,
//! a polygon or garment pieces from a DXF or SVG file, with the keys each
//! shape takes.

use super::{Checker, MAX_MM, num, p};
use crate::error::Key;
use crate::pattern::rule::{PieceAlign, PieceLine, Region, RegionShape};
use crate::pattern::spec::REGION_KEYS;

/// The most pieces one fabric lays out.
const MAX_PIECES: usize = 64;

/// The most mm between two pieces laid side by side.
const MAX_SPACING: f64 = 1000.0;

impl Checker<'_> {
    /// The region at `base`: the keys its shape takes, the pieces it
    /// names, and what its shape needs.
    pub(super) fn region(&mut self, base: &[Key], r: &Region) {
        let name = r.shape.name();
        for k in REGION_KEYS {
            self.not_for(
                base,
                k.key,
                r.given(k.key) && !k.applies_to(r.shape),
                name,
                k.words,
            );
        }
        if let Some(sa) = r.seam_allowance {
            self.positive(p(base, "seam_allowance"), "seam_allowance", sa, 1000.0);
        }
        self.piece_lines(base, r);
        self.pieces(base, r);
        if let Some(k) = r.scale {
            self.positive(p(base, "scale"), "scale", k, 1e4);
        }
        if let Some(o) = &r.origin {
            self.point(p(base, "origin"), o);
        }
        if let Some(c) = &r.center {
            self.point(p(base, "center"), c);
        }
        self.shape(base, r);
    }

    /// The piece's lines: the sew line and the grain line come from a DXF
    /// piece's own layers, and the sew line excludes a seam allowance.
    fn piece_lines(&mut self, base: &[Key], r: &Region) {
        let name = r.shape.name();
        let sew = r.outline == Some(PieceLine::Sew);
        self.not_for(
            base,
            "outline",
            sew && !(r.shape == RegionShape::Dxf && r.names_pieces()),
            name,
            "shape = \"dxf\" with a `piece` named (its sew line is on a layer of the piece's own)",
        );
        self.not_for(
            base,
            "align",
            r.align == Some(PieceAlign::Grain)
                && !(r.shape == RegionShape::Dxf && r.names_pieces()),
            name,
            "shape = \"dxf\" with a `piece` named (its grain line is on the piece's layer 7)",
        );
        if sew && r.seam_allowance.is_some() {
            self.err(
                p(base, "outline"),
                "the sew line and a seam allowance each keep the allowance bare: give one",
                "outline = \"sew\" takes the drawn sew line; seam_allowance = <mm> insets the cut line",
            );
        }
    }

    /// Several pieces side by side (`pieces`, `spacing`): each named once.
    fn pieces(&mut self, base: &[Key], r: &Region) {
        let name = r.shape.name();
        self.not_for(
            base,
            "spacing",
            r.spacing.is_some() && r.pieces.is_none(),
            name,
            "`pieces = [\"…\", \"…\"]`, which it lays apart",
        );
        if let Some(d) = r.spacing
            && self.finite(p(base, "spacing"), d)
            && !(0.0..=MAX_SPACING).contains(&d)
        {
            self.err(
                p(base, "spacing"),
                format!("spacing = {} mm is out of range", num(d)),
                format!(
                    "0 ≤ spacing ≤ {} mm between neighbouring pieces",
                    num(MAX_SPACING)
                ),
            );
        }
        if let Some(all) = &r.pieces {
            if r.piece_name.is_some() {
                self.err(
                    p(base, "pieces"),
                    "`piece` names one piece and `pieces` several: give one of them",
                    "pieces = [\"…\", \"…\"] to print several side by side, piece = \"…\" for one",
                );
            }
            if all.is_empty() || all.len() > MAX_PIECES {
                self.err(
                    p(base, "pieces"),
                    format!("`pieces` names {} pieces", all.len()),
                    format!("from 1 to {MAX_PIECES} piece names"),
                );
            }
            for (i, n) in all.iter().enumerate() {
                let at = || {
                    let mut k = p(base, "pieces");
                    k.push(Key::Index(i));
                    k
                };
                if n.trim().is_empty() {
                    self.err(
                        at(),
                        "a piece's name is empty",
                        "a DXF block's name, its \"Piece Name:\" text, or an SVG id",
                    );
                } else if all[..i].contains(n) {
                    self.err(
                        at(),
                        format!("the piece {n:?} is named twice"),
                        "name each piece once (its tiles are named after it in the G-code)",
                    );
                }
            }
        }
        if r.names_pieces() && r.id.is_some() {
            self.err(
                p(base, "piece"),
                "an SVG piece is named by `piece` or by `id`, not both",
                "keep `piece = \"…\"` (the element's id)",
            );
        }
    }

    /// What the region's shape needs: a rect's size, a circle's radius, a
    /// piece's file, a polygon's vertices.
    fn shape(&mut self, base: &[Key], r: &Region) {
        let name = r.shape.name();
        match r.shape {
            RegionShape::Rect => match r.size {
                None => self.err(
                    base.to_vec(),
                    "a rect region needs `size`",
                    "size = [width, height] in mm; origin = [x, y] (lower-left, default [0, 0])",
                ),
                Some([w, h]) => {
                    self.positive(p(base, "size"), "width", w, MAX_MM);
                    self.positive(p(base, "size"), "height", h, MAX_MM);
                }
            },
            RegionShape::Circle => match r.radius {
                None => self.err(
                    base.to_vec(),
                    "a circle region needs `radius`",
                    "radius = <mm>; center = [x, y] (default [0, 0])",
                ),
                Some(v) => self.positive(p(base, "radius"), "radius", v, MAX_MM),
            },
            RegionShape::Dxf | RegionShape::Svg => {
                if r.file.as_deref().is_none_or(str::is_empty) {
                    self.err(
                        base.to_vec(),
                        format!("a {name} fabric needs `file`"),
                        format!(
                            "file = \"piece.{name}\" (relative to the pattern's folder); optional {}",
                            if r.shape == RegionShape::Dxf {
                                "layer = \"…\", scale = <mm per drawing unit>"
                            } else {
                                "id = \"…\" (of a path or group), scale = <mm per CSS pixel>"
                            }
                        ),
                    );
                }
            }
            RegionShape::Polygon => match &r.vertices {
                Some(v) if v.len() >= 3 => self.outline(p(base, "vertices"), v, "the region"),
                _ => self.err(
                    p(base, "vertices"),
                    "a polygon region needs at least 3 vertices",
                    "vertices = [[x, y], ...]",
                ),
            },
        }
    }
}
