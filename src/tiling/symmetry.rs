//! The 17 plane symmetry (wallpaper) groups, `[tiling] symmetry`: the
//! motif is the content of the group's fundamental region, and each
//! lattice cell holds the group's copies of it, turned, mirrored and
//! glided as the group's operations say.
//!
//! Each group's operations are written as the International Tables for
//! Crystallography (vol. A) write them: in the conventional cell's own
//! coordinates (x, y), fractions of its sides a and b, as an integer
//! matrix and a fractional translation. The centred groups (cm, cmm) list
//! the centring's copies too, so the conventional (rectangular) cell holds
//! twice the primitive (rhombic) cell's operations; `info` reports the
//! primitive cell's.
//!
//! The motif's centre sits at a general point p0 of the cell (on no
//! mirror and no rotation centre), so every operation gives a copy of its
//! own. For the rectangular and square groups p0 and its copies sit at
//! the centres of an na × nb grid of sub-cells, one copy to a sub-cell at
//! most: a cell of na × nb motif boxes (plus the gap) is clear by
//! construction, and the default cell is the smallest uniform shrink of
//! it whose copies stay the gap apart. The hexagonal groups start from a
//! cell where the copies' circles clear each other and shrink the same way.

use glam::{DAffine2, DMat2, DVec2};

pub use crate::pattern::sections::Symmetry as Group;

/// The shape of a group's lattice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum System {
    /// Any a, b and angle (p1, p2).
    Oblique,
    /// a, b at 90°.
    Rectangular,
    /// A rectangular conventional cell with a copy at its centre (cm,
    /// cmm); the primitive cell is a rhombus.
    Centred,
    /// a = b at 90°.
    Square,
    /// a = b at 120°.
    Hexagonal,
}

/// One operation in the conventional cell's coordinates: x ↦ m·x + t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Op {
    /// Rows of the integer matrix: [[m00, m01], [m10, m11]].
    pub m: [[i8; 2]; 2],
    /// The translation, fractions of a and b.
    pub t: [f64; 2],
}

const fn op(m00: i8, m01: i8, m10: i8, m11: i8, tx: f64, ty: f64) -> Op {
    Op {
        m: [[m00, m01], [m10, m11]],
        t: [tx, ty],
    }
}

const H: f64 = 0.5;

const P1: &[Op] = &[op(1, 0, 0, 1, 0.0, 0.0)];
const P2: &[Op] = &[op(1, 0, 0, 1, 0.0, 0.0), op(-1, 0, 0, -1, 0.0, 0.0)];
const PM: &[Op] = &[op(1, 0, 0, 1, 0.0, 0.0), op(-1, 0, 0, 1, 0.0, 0.0)];
const PG: &[Op] = &[op(1, 0, 0, 1, 0.0, 0.0), op(-1, 0, 0, 1, 0.0, H)];
const CM: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(-1, 0, 0, 1, 0.0, 0.0),
    op(1, 0, 0, 1, H, H),
    op(-1, 0, 0, 1, H, H),
];
const PMM: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(-1, 0, 0, -1, 0.0, 0.0),
    op(-1, 0, 0, 1, 0.0, 0.0),
    op(1, 0, 0, -1, 0.0, 0.0),
];
const PMG: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(-1, 0, 0, -1, 0.0, 0.0),
    op(-1, 0, 0, 1, H, 0.0),
    op(1, 0, 0, -1, H, 0.0),
];
const PGG: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(-1, 0, 0, -1, 0.0, 0.0),
    op(-1, 0, 0, 1, H, H),
    op(1, 0, 0, -1, H, H),
];
const CMM: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(-1, 0, 0, -1, 0.0, 0.0),
    op(-1, 0, 0, 1, 0.0, 0.0),
    op(1, 0, 0, -1, 0.0, 0.0),
    op(1, 0, 0, 1, H, H),
    op(-1, 0, 0, -1, H, H),
    op(-1, 0, 0, 1, H, H),
    op(1, 0, 0, -1, H, H),
];
const P4: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(-1, 0, 0, -1, 0.0, 0.0),
    op(0, -1, 1, 0, 0.0, 0.0),
    op(0, 1, -1, 0, 0.0, 0.0),
];
const P4M: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(-1, 0, 0, -1, 0.0, 0.0),
    op(0, -1, 1, 0, 0.0, 0.0),
    op(0, 1, -1, 0, 0.0, 0.0),
    op(-1, 0, 0, 1, 0.0, 0.0),
    op(1, 0, 0, -1, 0.0, 0.0),
    op(0, 1, 1, 0, 0.0, 0.0),
    op(0, -1, -1, 0, 0.0, 0.0),
];
const P4G: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(-1, 0, 0, -1, 0.0, 0.0),
    op(0, -1, 1, 0, 0.0, 0.0),
    op(0, 1, -1, 0, 0.0, 0.0),
    op(-1, 0, 0, 1, H, H),
    op(1, 0, 0, -1, H, H),
    op(0, 1, 1, 0, H, H),
    op(0, -1, -1, 0, H, H),
];
// hexagonal axes: a along x, b at 120°
const P3: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(0, -1, 1, -1, 0.0, 0.0),
    op(-1, 1, -1, 0, 0.0, 0.0),
];
const P3M1: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(0, -1, 1, -1, 0.0, 0.0),
    op(-1, 1, -1, 0, 0.0, 0.0),
    op(0, -1, -1, 0, 0.0, 0.0),
    op(-1, 1, 0, 1, 0.0, 0.0),
    op(1, 0, 1, -1, 0.0, 0.0),
];
const P31M: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(0, -1, 1, -1, 0.0, 0.0),
    op(-1, 1, -1, 0, 0.0, 0.0),
    op(0, 1, 1, 0, 0.0, 0.0),
    op(1, -1, 0, -1, 0.0, 0.0),
    op(-1, 0, -1, 1, 0.0, 0.0),
];
const P6: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(0, -1, 1, -1, 0.0, 0.0),
    op(-1, 1, -1, 0, 0.0, 0.0),
    op(-1, 0, 0, -1, 0.0, 0.0),
    op(0, 1, -1, 1, 0.0, 0.0),
    op(1, -1, 1, 0, 0.0, 0.0),
];
const P6M: &[Op] = &[
    op(1, 0, 0, 1, 0.0, 0.0),
    op(0, -1, 1, -1, 0.0, 0.0),
    op(-1, 1, -1, 0, 0.0, 0.0),
    op(-1, 0, 0, -1, 0.0, 0.0),
    op(0, 1, -1, 1, 0.0, 0.0),
    op(1, -1, 1, 0, 0.0, 0.0),
    op(0, -1, -1, 0, 0.0, 0.0),
    op(-1, 1, 0, 1, 0.0, 0.0),
    op(1, 0, 1, -1, 0.0, 0.0),
    op(0, 1, 1, 0, 0.0, 0.0),
    op(1, -1, 0, -1, 0.0, 0.0),
    op(-1, 0, -1, 1, 0.0, 0.0),
];

impl Group {
    pub fn system(self) -> System {
        match self {
            Group::None | Group::P1 | Group::P2 => System::Oblique,
            Group::Pm | Group::Pg | Group::Pmm | Group::Pmg | Group::Pgg => System::Rectangular,
            Group::Cm | Group::Cmm => System::Centred,
            Group::P4 | Group::P4m | Group::P4g => System::Square,
            _ => System::Hexagonal,
        }
    }

    /// The conventional cell's operations (for cm and cmm, the centring's
    /// copies too).
    pub fn ops(self) -> &'static [Op] {
        match self {
            Group::None | Group::P1 => P1,
            Group::P2 => P2,
            Group::Pm => PM,
            Group::Pg => PG,
            Group::Cm => CM,
            Group::Pmm => PMM,
            Group::Pmg => PMG,
            Group::Pgg => PGG,
            Group::Cmm => CMM,
            Group::P4 => P4,
            Group::P4m => P4M,
            Group::P4g => P4G,
            Group::P3 => P3,
            Group::P3m1 => P3M1,
            Group::P31m => P31M,
            Group::P6 => P6,
            Group::P6m => P6M,
        }
    }

    /// The motif's centre in the conventional cell (fractions of a and b),
    /// and the sub-cell grid its copies occupy (rectangular and square
    /// groups; none for the hexagonal ones).
    pub fn site(self) -> ([f64; 2], Option<[u32; 2]>) {
        let q = |x: f64, y: f64, na: u32, nb: u32| ([x, y], Some([na, nb]));
        match self {
            Group::None | Group::P1 => q(0.0, 0.0, 1, 1),
            Group::P2 | Group::Pm | Group::Pg => q(0.25, 0.5, 2, 1),
            Group::Cm | Group::Pmm | Group::Pgg | Group::P4 => q(0.25, 0.25, 2, 2),
            Group::Pmg => q(0.0, 0.25, 2, 2),
            Group::Cmm => q(0.25, 0.125, 2, 4),
            Group::P4m => q(0.375, 0.125, 4, 4),
            Group::P4g => q(0.125, 0.125, 4, 4),
            // the hexagonal groups: the point whose copies lie farthest
            // apart (a search over a 60 × 60 grid of the cell)
            Group::P3 | Group::P3m1 => ([0.0, 1.0 / 3.0], None),
            Group::P31m => ([13.0 / 60.0, 26.0 / 60.0], None),
            Group::P6 => ([8.0 / 60.0, 25.0 / 60.0], None),
            _ => ([33.0 / 60.0, 53.0 / 60.0], None),
        }
    }

    /// The cell angle the group fixes, degrees (none for the oblique
    /// groups, whose angle is free).
    pub fn fixed_angle(self) -> Option<f64> {
        match self.system() {
            System::Oblique => None,
            System::Hexagonal => Some(120.0),
            _ => Some(90.0),
        }
    }

    /// Whether the group fixes a = b.
    pub fn equal_sides(self) -> bool {
        matches!(self.system(), System::Square | System::Hexagonal)
    }

    /// How many operations a primitive cell has (half the conventional
    /// cell's for the centred groups).
    pub fn order(self) -> usize {
        let n = self.ops().len();
        if self.system() == System::Centred {
            n / 2
        } else {
            n
        }
    }
}

/// A cell: its two side vectors in mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    pub a: DVec2,
    pub b: DVec2,
}

impl Cell {
    /// Sides `a` and `b` mm at `angle` degrees, a along x.
    pub fn new(a: f64, b: f64, angle: f64) -> Cell {
        let g = angle.to_radians();
        Cell {
            a: DVec2::new(a, 0.0),
            b: DVec2::new(b * g.cos(), b * g.sin()),
        }
    }

    fn basis(&self) -> DMat2 {
        DMat2::from_cols(self.a, self.b)
    }

    /// Fractions of the cell to mm.
    pub fn point(&self, f: DVec2) -> DVec2 {
        self.basis() * f
    }

    /// mm to fractions of the cell.
    pub fn fraction(&self, p: DVec2) -> DVec2 {
        self.basis().inverse() * p
    }

    /// An operation as a map of mm (about the cell's origin).
    pub fn map(&self, o: &Op) -> DAffine2 {
        let m = DMat2::from_cols(
            DVec2::new(o.m[0][0] as f64, o.m[1][0] as f64),
            DVec2::new(o.m[0][1] as f64, o.m[1][1] as f64),
        );
        let b = self.basis();
        let lin = b * m * b.inverse();
        DAffine2::from_mat2_translation(lin, b * DVec2::new(o.t[0], o.t[1]))
    }

    /// The primitive cell: the rhombus of a centred cell, else the cell.
    pub fn primitive(&self, g: Group) -> Cell {
        if g.system() == System::Centred {
            Cell {
                a: (self.a + self.b) * 0.5,
                b: (self.b - self.a) * 0.5,
            }
        } else {
            *self
        }
    }
}

/// A group as laid on the fabric: its cell and where one of the cells'
/// origins lies, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Laid {
    pub group: Group,
    pub cell: Cell,
    pub origin: DVec2,
}

/// What `info --json` reports of a layout's symmetry
/// (`layout.symmetry`): the group, the primitive cell's two vectors and
/// every operation of that cell as a 2 × 3 affine matrix [a, b, c, d, e,
/// f], (x, y) ↦ (a x + b y + c, d x + e y + f), all in fabric mm, each
/// translation reduced into the cell.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Report {
    pub group: String,
    pub lattice: [[f64; 2]; 2],
    pub operations: Vec<[f64; 6]>,
}

impl Laid {
    /// The primitive cell's operations as maps of fabric mm, their
    /// translations reduced into the primitive cell.
    pub fn operations(&self) -> Vec<DAffine2> {
        let g = self.group;
        let prim = self.cell.primitive(g);
        let o = self.origin;
        g.ops()[..g.order()]
            .iter()
            .map(|op| {
                let m = self.cell.map(op);
                // about the fabric's origin: X ↦ L(X − O) + t + O
                let l = m.matrix2;
                let t = m.translation + o - l * o;
                // reduced into the primitive cell (about the cell's origin)
                let f = prim.fraction(t - (o - l * o));
                let f = DVec2::new(f.x.rem_euclid(1.0), f.y.rem_euclid(1.0));
                let f = DVec2::new(
                    if f.x > 1.0 - crate::geom::tol::SAME {
                        0.0
                    } else {
                        f.x
                    },
                    if f.y > 1.0 - crate::geom::tol::SAME {
                        0.0
                    } else {
                        f.y
                    },
                );
                DAffine2::from_mat2_translation(l, prim.point(f) + (o - l * o))
            })
            .collect()
    }

    pub fn report(&self) -> Report {
        let r = |v: f64| {
            let x = (v * 1e6).round() / 1e6;
            if x == 0.0 { 0.0 } else { x }
        };
        let prim = self.cell.primitive(self.group);
        Report {
            group: self.group.name().to_string(),
            lattice: [[r(prim.a.x), r(prim.a.y)], [r(prim.b.x), r(prim.b.y)]],
            operations: self
                .operations()
                .iter()
                .map(|m| {
                    let (l, t) = (m.matrix2, m.translation);
                    [l.x_axis.x, l.y_axis.x, t.x, l.x_axis.y, l.y_axis.y, t.y].map(r)
                })
                .collect(),
        }
    }
}

/// A copy's placement of the motif: its centre (mm from the cell's
/// origin), turn (degrees) and whether it is mirrored, as a tile takes
/// them ([`super::Tile`]: mirrored across the motif's y axis, then
/// turned).
pub fn copy(cell: &Cell, p0: DVec2, o: &Op) -> (DVec2, f64, bool) {
    let m = cell.map(o);
    let at = m.transform_point2(cell.point(p0));
    let l = m.matrix2;
    let mirrored = l.determinant() < 0.0;
    // L = R(θ)·diag(±1, 1) sends the y axis to R(θ)'s
    let y = l * DVec2::Y;
    let turn = (-y.x).atan2(y.y).to_degrees();
    (at, turn, mirrored)
}

/// The turns and mirrors of a group's copies: (radians, mirrored), for the
/// box that holds every tile.
pub fn orientations(g: Group) -> Vec<(f64, bool)> {
    let cell = match g.system() {
        System::Hexagonal => Cell::new(1.0, 1.0, 120.0),
        _ => Cell::new(1.0, 1.0, 90.0),
    };
    let mut out: Vec<(f64, bool)> = Vec::new();
    for o in g.ops() {
        let (_, turn, m) = copy(&cell, DVec2::ZERO, o);
        let v = (turn.to_radians(), m);
        if !out.iter().any(|w| {
            w.1 == v.1
                && (w.0 - v.0)
                    .rem_euclid(std::f64::consts::TAU)
                    .min((v.0 - w.0).rem_euclid(std::f64::consts::TAU))
                    < crate::geom::tol::SAME
        }) {
            out.push(v);
        }
    }
    out
}

/// Two convex polygons at least `gap` apart along one of their edges'
/// normals or the line between their centres of mass (a sufficient
/// test: such an axis proves the distance); a nanometre's slack for the
/// rounding of copies laid exactly the gap apart.
fn apart(p: &[DVec2], q: &[DVec2], gap: f64) -> bool {
    let axes = |s: &[DVec2]| -> Vec<DVec2> {
        (0..s.len())
            .filter_map(|i| {
                let e = s[(i + 1) % s.len()] - s[i];
                (e.length_squared() > 0.0).then(|| e.perp().normalize())
            })
            .collect()
    };
    let mean = |s: &[DVec2]| s.iter().copied().sum::<DVec2>() / s.len().max(1) as f64;
    let between = (mean(q) - mean(p)).try_normalize();
    let span = |s: &[DVec2], n: DVec2| {
        s.iter().fold((f64::MAX, f64::MIN), |(a, b), v| {
            (a.min(n.dot(*v)), b.max(n.dot(*v)))
        })
    };
    axes(p).into_iter().chain(axes(q)).chain(between).any(|n| {
        let (pmin, pmax) = span(p, n);
        let (qmin, qmax) = span(q, n);
        qmin - pmax >= gap - crate::geom::tol::NO_LENGTH_MM
            || pmin - qmax >= gap - crate::geom::tol::NO_LENGTH_MM
    })
}

/// Whether every copy in a cell of `cell` stays `gap` from every other
/// copy there and in the cells around it; `hull` is the motif's convex
/// hull about its centre (at `smax` scale).
fn clear(g: Group, cell: &Cell, p0: DVec2, hull: &[DVec2], gap: f64) -> bool {
    let placed = |o: &Op, shift: DVec2| -> Vec<DVec2> {
        let (at, turn, m) = copy(cell, p0, o);
        let r = DVec2::from_angle(turn.to_radians());
        hull.iter()
            .map(|v| {
                let v = if m { DVec2::new(-v.x, v.y) } else { *v };
                at + shift + r.rotate(v)
            })
            .collect()
    };
    let own: Vec<Vec<DVec2>> = g.ops().iter().map(|o| placed(o, DVec2::ZERO)).collect();
    for i in -1i32..=1 {
        for j in -1i32..=1 {
            let shift = cell.a * i as f64 + cell.b * j as f64;
            for (k, o) in g.ops().iter().enumerate() {
                let other = placed(o, shift);
                for (l, mine) in own.iter().enumerate() {
                    if (i, j, k) == (0, 0, l) {
                        continue;
                    }
                    if !apart(mine, &other, gap) {
                        return false;
                    }
                }
            }
        }
    }
    true
}

/// The default cell of group `g` for a motif whose copies each fit a box
/// of half-size `env` (every turn and mirror of the group included),
/// with convex hull `hull` about its centre: the sub-cell grid of motif
/// boxes plus the gap, shrunk as far as the copies stay `gap` apart (for
/// p1, the box plus the gap, as the plain lattice has it).
pub fn default_cell(g: Group, env: DVec2, hull: &[DVec2], gap: f64, angle: f64) -> Cell {
    let (p0, grid) = g.site();
    let p0 = DVec2::from(p0);
    let (w, h) = (2.0 * env.x + gap, 2.0 * env.y + gap);
    let start = match (g.system(), grid) {
        (System::Oblique, Some([na, nb])) => Cell::new(na as f64 * w, nb as f64 * h, angle),
        (System::Square, Some([na, _])) => {
            Cell::new(na as f64 * w.max(h), na as f64 * w.max(h), 90.0)
        }
        (_, Some([na, nb])) => Cell::new(na as f64 * w, nb as f64 * h, 90.0),
        (_, None) => {
            // the copies' circles clear each other in a cell of side s0
            let r = env.length();
            let unit = Cell::new(1.0, 1.0, 120.0);
            let pts: Vec<DVec2> = g.ops().iter().map(|o| copy(&unit, p0, o).0).collect();
            let mut d = f64::MAX;
            for (k, p) in pts.iter().enumerate() {
                for i in -1i32..=1 {
                    for j in -1i32..=1 {
                        for (l, q) in pts.iter().enumerate() {
                            if (i, j) == (0, 0) && k == l {
                                continue;
                            }
                            let q = *q + unit.a * i as f64 + unit.b * j as f64;
                            d = d.min(p.distance(q));
                        }
                    }
                }
            }
            let s0 = (2.0 * r + gap) / d.max(crate::geom::tol::SAME_MM);
            Cell::new(s0, s0, 120.0)
        }
    };
    if g == Group::P1 || g == Group::None {
        return start;
    }
    let scaled = |s: f64| Cell {
        a: start.a * s,
        b: start.b * s,
    };
    if !clear(g, &start, p0, hull, gap) {
        return start;
    }
    let (mut lo, mut hi) = (0.05, 1.0);
    for _ in 0..24 {
        let mid = 0.5 * (lo + hi);
        if clear(g, &scaled(mid), p0, hull, gap) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    scaled(hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(g: Group) -> Cell {
        match g.system() {
            System::Hexagonal => Cell::new(1.0, 1.0, 120.0),
            System::Square => Cell::new(1.0, 1.0, 90.0),
            System::Oblique => Cell::new(1.0, 1.3, 75.0),
            _ => Cell::new(1.0, 1.3, 90.0),
        }
    }

    /// `p` reduced into the cell, as fractions.
    fn reduce(c: &Cell, p: DVec2) -> DVec2 {
        let f = c.basis().inverse() * p;
        DVec2::new(f.x.rem_euclid(1.0), f.y.rem_euclid(1.0))
    }

    fn same(a: DVec2, b: DVec2) -> bool {
        let d = a - b;
        let r = |x: f64| (x - x.round()).abs() < 1e-9;
        r(d.x) && r(d.y)
    }

    /// Every group: the operation counts of its conventional and primitive
    /// cells (the International Tables' 1, 2, 2, 2, 2 (cm), 4 …); every
    /// operation an isometry of the lattice; the set closed under
    /// composition, modulo the lattice; and p0 a general point, so that
    /// every operation gives a copy of its own.
    #[test]
    fn the_groups_are_groups_and_their_copies_distinct() {
        let orders = [1, 2, 2, 2, 2, 4, 4, 4, 4, 4, 8, 8, 3, 6, 6, 6, 12];
        for (g, want) in Group::ALL.iter().zip(orders) {
            assert_eq!(g.order(), want, "{g:?}");
            let c = unit(*g);
            let maps: Vec<DAffine2> = g.ops().iter().map(|o| c.map(o)).collect();
            for m in &maps {
                // an isometry: lengths kept
                let l = m.matrix2;
                assert!(((l * DVec2::X).length() - 1.0).abs() < 1e-9, "{g:?}");
                assert!((l.determinant().abs() - 1.0).abs() < 1e-9, "{g:?}");
            }
            // closed: each product is an operation up to a lattice vector
            let probe = c.point(DVec2::new(0.137, 0.291));
            for a in &maps {
                for b in &maps {
                    let ab = *a * *b;
                    let hit = maps.iter().any(|m| {
                        (m.matrix2 - ab.matrix2).abs_diff_eq(DMat2::ZERO, 1e-9)
                            && same(
                                reduce(&c, m.transform_point2(probe)),
                                reduce(&c, ab.transform_point2(probe)),
                            )
                    });
                    assert!(hit, "{g:?} is not closed");
                }
            }
            let p0 = DVec2::from(g.site().0);
            let copies: Vec<DVec2> = g
                .ops()
                .iter()
                .map(|o| reduce(&c, copy(&c, p0, o).0))
                .collect();
            for i in 0..copies.len() {
                for j in 0..i {
                    assert!(
                        !same(copies[i], copies[j]),
                        "{g:?}: p0 is on a symmetry element"
                    );
                }
            }
            // one copy to a sub-cell, at its centre
            if let (_, Some([na, nb])) = g.site() {
                let mut seen = std::collections::HashSet::new();
                for f in &copies {
                    let (x, y) = (f.x * na as f64, f.y * nb as f64);
                    let k = (x.floor() as i64, y.floor() as i64);
                    assert!(seen.insert(k), "{g:?}: two copies in sub-cell {k:?}");
                }
            }
        }
    }

    /// The turn orders, and which operations are mirrors and which glides:
    /// a mirror fixes a line of points; a glide fixes none, its square is
    /// a lattice translation along its axis whose half is not one.
    #[test]
    fn rotation_orders_mirrors_and_glides() {
        // (group, highest turn order, mirrors, glides) among the primitive
        // cell's operations reduced into the cell
        let want = [
            (Group::P1, 1, 0, 0),
            (Group::P2, 2, 0, 0),
            (Group::Pm, 1, 1, 0),
            (Group::Pg, 1, 0, 1),
            (Group::Cm, 1, 1, 0),
            (Group::Pmm, 2, 2, 0),
            (Group::Pmg, 2, 1, 1),
            (Group::Pgg, 2, 0, 2),
            (Group::Cmm, 2, 2, 0),
            (Group::P4, 4, 0, 0),
            (Group::P4m, 4, 4, 0),
            (Group::P4g, 4, 2, 2),
            (Group::P3, 3, 0, 0),
            (Group::P3m1, 3, 3, 0),
            (Group::P31m, 3, 3, 0),
            (Group::P6, 6, 0, 0),
            (Group::P6m, 6, 6, 0),
        ];
        for (g, turn, mirrors, glides) in want {
            let c = unit(g);
            let ops = &g.ops()[..g.order()];
            let mut top = 1;
            let (mut m, mut gl) = (0, 0);
            for o in ops {
                let a = c.map(o);
                let l = a.matrix2;
                if l.determinant() > 0.0 {
                    let ang = (l * DVec2::X).to_angle().abs();
                    if ang > 1e-9 {
                        top = top.max(
                            (std::f64::consts::TAU / ang.min(std::f64::consts::TAU - ang)).round()
                                as i32,
                        );
                    }
                    continue;
                }
                // a reflection's square is a translation along its axis:
                // none (for one of its lattice shifts) for a mirror, which
                // fixes a line; a lattice vector whose half is not one for
                // a glide, which fixes no point
                let sq = |t: DVec2| l * t + t;
                let mut mirror = false;
                for i in -2i32..=2 {
                    for j in -2i32..=2 {
                        let t = a.translation + c.a * i as f64 + c.b * j as f64;
                        if sq(t).length() < 1e-9 {
                            mirror = true;
                        }
                    }
                }
                if mirror {
                    m += 1;
                } else {
                    let f = c.basis().inverse() * sq(a.translation);
                    let whole = |x: f64| (x - x.round()).abs() < 1e-9;
                    assert!(
                        whole(f.x) && whole(f.y),
                        "{g:?}: g² is a lattice translation"
                    );
                    let h = f * 0.5;
                    assert!(!(whole(h.x) && whole(h.y)), "{g:?}: half of g² is not one");
                    gl += 1;
                }
            }
            assert_eq!((top, m, gl), (turn, mirrors, glides), "{g:?}");
        }
    }
}
