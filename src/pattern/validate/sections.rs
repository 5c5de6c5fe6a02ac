//! The sections after the rule stack: the tiling (with its fabric and
//! variations), the relief, the print limits and the quality.

use super::{Checker, MAX_COUNT_AXIS, MAX_DEGREES, MAX_MM, num, p};
use crate::error::Key;
use crate::pattern::Pattern;
use crate::pattern::sections::{MapperKind, Tiling, VaryParam};
use crate::pattern::spec::{
    MAX_FACTOR, MAX_GAP, MAX_LIMIT_MM, MAX_PAUSE_MM, MAX_RELIEF_MM, MIN_EDGE,
};

impl Checker<'_> {
    /// The lattice keys, the fabric and every variation.
    pub(super) fn tiling(&mut self, t: &Tiling) {
        let tb = [Key::Field("tiling".into())];
        if self.finite(p(&tb, "gap"), t.gap) && !(0.0..=MAX_GAP).contains(&t.gap) {
            self.err(
                p(&tb, "gap"),
                format!("gap = {} mm is out of range", t.gap),
                format!("0 ≤ gap ≤ {MAX_GAP} mm (the paper uses 1 to 5)"),
            );
        }
        if let Some([nx, ny]) = t.count {
            for (v, i) in [(nx, 0usize), (ny, 1)] {
                if v == 0 || v > MAX_COUNT_AXIS {
                    let mut q = p(&tb, "count");
                    q.push(Key::Index(i));
                    self.err(
                        q,
                        format!("tile count {v} is out of range"),
                        format!("count = [columns, rows], each 1 to {MAX_COUNT_AXIS}"),
                    );
                }
            }
        }
        if self.finite(p(&tb, "row_offset"), t.row_offset) && !(0.0..=1.0).contains(&t.row_offset) {
            self.err(
                p(&tb, "row_offset"),
                format!("row_offset = {} is out of range", t.row_offset),
                "0 ≤ row_offset ≤ 1 (a fraction of Δx)",
            );
        }
        self.finite(p(&tb, "alternate_angle"), t.alternate_angle);
        self.symmetry(t);
        self.kind(t);
        self.region(&p(&tb, "fabric"), &t.fabric);
        for (i, v) in t.vary.iter().enumerate() {
            self.vary(i, v);
        }
    }

    /// The tiling's kind and the keys that go with it: a lattice's keys
    /// only with a lattice, `edge` only with a grown kind, an isohedral
    /// type's keys only with it, and each variation's `on` a label of the
    /// kind's tiles.
    fn kind(&mut self, t: &Tiling) {
        use crate::pattern::sections::{Alternate, Lattice, TilingKind};
        let tb = [Key::Field("tiling".into())];
        if t.kind.is_grown() {
            let name = t.kind.name();
            let takes = if t.kind == TilingKind::Isohedral {
                "`type`, `parameters`, `curve`, `edge`, `gap`, `trim`, `fabric` and `vary`"
            } else {
                "`edge`, `gap`, `trim`, `fabric` and `vary`"
            };
            for (key, set) in [
                ("lattice", t.lattice != Lattice::Square),
                ("symmetry", !t.symmetry.is_none()),
                ("count", t.count.is_some()),
                ("row_offset", t.row_offset != 0.5),
                ("alternate", t.alternate != Alternate::None),
                ("cell", t.cell.is_some()),
                ("cell_angle", t.cell_angle.is_some()),
            ] {
                if set {
                    self.err(
                        p(&tb, key),
                        format!("`{key}` goes with kind = \"lattice\", and this tiling is kind = \"{name}\""),
                        format!(
                            "remove `{key}`: {} {name} tiling takes {takes}",
                            if name == "isohedral" { "an" } else { "a" }
                        ),
                    );
                }
            }
            if let Some(e) = t.edge
                && self.finite(p(&tb, "edge"), e)
                && !(MIN_EDGE..=MAX_MM).contains(&e)
            {
                self.err(
                    p(&tb, "edge"),
                    format!("edge = {} mm is out of range", num(e)),
                    format!(
                        "{} ≤ edge ≤ {} mm, or leave it out to fit the tiles to the motif",
                        num(MIN_EDGE),
                        num(MAX_MM)
                    ),
                );
            }
        } else if t.edge.is_some() {
            self.err(
                p(&tb, "edge"),
                "`edge` goes with a tiling of tiles (isohedral, penrose or hat), and this one is a lattice",
                "set kind = \"isohedral\", \"penrose\" or \"hat\", or remove `edge` (a lattice's step is the motif's box plus the gap)",
            );
        }
        if t.kind == TilingKind::Isohedral {
            self.isohedral(t);
        } else {
            for (key, set) in [
                ("type", t.ih_type.is_some()),
                ("parameters", t.parameters.is_some()),
                ("curve", t.curve.is_some()),
            ] {
                if set {
                    self.err(
                        p(&tb, key),
                        format!(
                            "`{key}` goes with kind = \"isohedral\", and this tiling is kind = \"{}\"",
                            t.kind.name()
                        ),
                        format!("set kind = \"isohedral\", or remove `{key}`"),
                    );
                }
            }
        }
        let labels = t.kind.labels();
        for (i, v) in t.vary.iter().enumerate() {
            let Some(on) = v.on else { continue };
            let mut q = p(&tb, "vary");
            q.push(Key::Index(i));
            q.push(Key::Field("on".into()));
            if labels.is_empty() {
                self.err(
                    q,
                    "`on` goes with a tiling of tiles, which carry labels",
                    "set kind = \"penrose\" (thick, thin), \"hat\" (hat, hat-reflected) or \"isohedral\" (tile), or remove `on`",
                );
            } else if !labels.contains(&on) {
                let names: Vec<String> =
                    labels.iter().map(|l| format!("\"{}\"", l.name())).collect();
                self.err(
                    q,
                    format!(
                        "on = \"{}\" is not a label of a {} tiling",
                        on.name(),
                        t.kind.name()
                    ),
                    format!("on = {}", names.join(" or ")),
                );
            }
        }
    }

    /// An isohedral type: one of the 81, its parameters as many as it has
    /// and each within range, its curve within range, and its tile, so
    /// bent, crossing itself nowhere.
    fn isohedral(&mut self, t: &Tiling) {
        use crate::geom::isohedral::{Prototile, defaults, types};
        let tb = [Key::Field("tiling".into())];
        let missing: Vec<String> = (1..=93)
            .filter(|n| !types().contains(n))
            .map(|n| n.to_string())
            .collect();
        let valid = format!("type = 1 to 93 but for {}", missing.join(", "));
        let Some(ty) = t.ih_type else {
            self.err(
                tb.to_vec(),
                "an isohedral tiling needs `type`",
                format!("{valid} (Tactile's numbering; type = 41 is a square of J edges)"),
            );
            return;
        };
        let ty = ty as usize;
        let Some(own) = defaults(ty) else {
            self.err(
                p(&tb, "type"),
                format!("type = {ty} is not one of the 81 isohedral types"),
                valid,
            );
            return;
        };
        let mut sound = true;
        if let Some(given) = &t.parameters {
            sound &= self.ih_parameters(ty, &own, given);
        }
        if let Some(c) = t.curve {
            sound &= self.ih_curve(c);
        }
        if !sound {
            return;
        }
        if let Err(e) = t.prototile() {
            // straight, the tile still crosses itself: the parameters do it
            let straight = Prototile::new(ty, t.parameters.as_deref(), 0.0).is_ok();
            let (key, help) = if straight && t.curve.is_some() {
                (
                    "curve",
                    "bend the edges less (a curve nearer 0)".to_string(),
                )
            } else {
                (
                    "parameters",
                    format!(
                        "IH{ty}'s own parameters are {}: stay nearer them",
                        shown(&own)
                    ),
                )
            };
            let at = if t.parameters.is_some() || key == "curve" {
                p(&tb, key)
            } else {
                p(&tb, "type")
            };
            self.err(at, e, help);
        }
    }

    /// IH`ty`'s `given` parameters against its `own`: as many, each finite
    /// and within [`MAX_PARAMETER`](crate::geom::isohedral::MAX_PARAMETER).
    /// Whether they are.
    fn ih_parameters(&mut self, ty: usize, own: &[f64], given: &[f64]) -> bool {
        use crate::geom::isohedral::MAX_PARAMETER;
        let tb = [Key::Field("tiling".into())];
        let mut sound = true;
        if given.len() != own.len() {
            self.err(
                p(&tb, "parameters"),
                format!(
                    "IH{ty} has {} parameter{}, and {} {} given",
                    own.len(),
                    if own.len() == 1 { "" } else { "s" },
                    given.len(),
                    if given.len() == 1 { "was" } else { "were" }
                ),
                format!(
                    "parameters = {} (IH{ty}'s own), or leave it out",
                    shown(own)
                ),
            );
            sound = false;
        }
        for (i, v) in given.iter().enumerate() {
            let mut q = p(&tb, "parameters");
            q.push(Key::Index(i));
            if !self.finite(q.clone(), *v) {
                sound = false;
            } else if v.abs() > MAX_PARAMETER {
                self.err(
                    q,
                    format!("parameter {} = {} is out of range", i + 1, num(*v)),
                    format!("−{m} ≤ each parameter ≤ {m}", m = num(MAX_PARAMETER)),
                );
                sound = false;
            }
        }
        sound
    }

    /// An isohedral tiling's `curve`: finite and within
    /// [`MAX_CURVE`](crate::geom::isohedral::MAX_CURVE). Whether it is.
    fn ih_curve(&mut self, c: f64) -> bool {
        use crate::geom::isohedral::MAX_CURVE;
        let tb = [Key::Field("tiling".into())];
        if !self.finite(p(&tb, "curve"), c) {
            return false;
        }
        if c.abs() > MAX_CURVE {
            self.err(
                p(&tb, "curve"),
                format!("curve = {} is out of range", num(c)),
                format!(
                    "−{m} ≤ curve ≤ {m} (a share of each edge's length; 0 keeps edges straight)",
                    m = num(MAX_CURVE)
                ),
            );
            return false;
        }
        true
    }

    /// A wallpaper group and the keys that go with it: `cell` and
    /// `cell_angle` only with a group, the sides and angle it fixes kept,
    /// no alternation, and no lattice that disagrees with the group's.
    fn symmetry(&mut self, t: &Tiling) {
        use crate::pattern::sections::{Alternate, Lattice, Symmetry};
        let tb = [Key::Field("tiling".into())];
        let g = t.symmetry;
        if g == Symmetry::None {
            for (key, set) in [
                ("cell", t.cell.is_some()),
                ("cell_angle", t.cell_angle.is_some()),
            ] {
                if set {
                    self.err(
                        p(&tb, key),
                        format!("`{key}` goes with a symmetry group"),
                        "set symmetry = \"p1\" … \"p6m\", or remove it (the plain lattice's step is the motif's box plus the gap)",
                    );
                }
            }
            return;
        }
        let name = g.name();
        if t.alternate != Alternate::None {
            self.err(
                p(&tb, "alternate"),
                format!("alternate does not go with symmetry = \"{name}\": the group turns and mirrors the copies itself"),
                "remove `alternate`, or `symmetry`",
            );
        }
        let hexagonal = matches!(
            g,
            Symmetry::P3 | Symmetry::P3m1 | Symmetry::P31m | Symmetry::P6 | Symmetry::P6m
        );
        let agrees = match t.lattice {
            Lattice::Square => true,
            Lattice::Hexagonal => hexagonal,
            Lattice::Brick | Lattice::Triangular => false,
        };
        if !agrees {
            self.err(
                p(&tb, "lattice"),
                format!(
                    "symmetry = \"{name}\" sets the lattice, and lattice = \"{}\" disagrees",
                    t.lattice.name()
                ),
                "remove `lattice`: the group's lattice is used",
            );
        }
        let fixed = g.fixed_angle();
        let equal = matches!(g, Symmetry::P4 | Symmetry::P4m | Symmetry::P4g) || hexagonal;
        if let Some([a, b]) = t.cell {
            for (i, v) in [a, b].into_iter().enumerate() {
                let mut q = p(&tb, "cell");
                q.push(Key::Index(i));
                self.positive(q, "a cell side", v, MAX_MM);
            }
            if equal && (a - b).abs() > crate::geom::tol::SAME_MM {
                self.err(
                    p(&tb, "cell"),
                    format!(
                        "{name} needs equal sides, and cell = [{}, {}]",
                        num(a),
                        num(b)
                    ),
                    format!("cell = [{}, {}]", num(a), num(a)),
                );
            }
        }
        if let Some(x) = t.cell_angle
            && self.finite(p(&tb, "cell_angle"), x)
        {
            match fixed {
                Some(f) if (x - f).abs() > crate::geom::tol::SAME => self.err(
                    p(&tb, "cell_angle"),
                    format!(
                        "{name} fixes the cell angle at {}°, and cell_angle = {}",
                        num(f),
                        num(x)
                    ),
                    "remove `cell_angle`: only p1 and p2 take any angle",
                ),
                None if !(20.0..=160.0).contains(&x) => self.err(
                    p(&tb, "cell_angle"),
                    format!("cell_angle = {}° is out of range", num(x)),
                    "20° ≤ cell_angle ≤ 160°",
                ),
                _ => {}
            }
        }
    }

    /// One `[[tiling.vary]]`: its range for its parameter, its noise and its mapper.
    pub(super) fn vary(&mut self, i: usize, v: &crate::pattern::sections::Variation) {
        let tb = [Key::Field("tiling".into())];
        let mut vb = p(&tb, "vary");
        vb.push(Key::Index(i));
        let [lo, hi] = v.range;
        if self.finite(p(&vb, "range"), lo) && self.finite(p(&vb, "range"), hi) {
            self.vary_bounds(&vb, v);
        }
        if let Some(f) = v.frequency {
            self.positive(p(&vb, "frequency"), "frequency", f, 10.0);
        }
        if let Some(o) = v.octaves
            && !(1..=8).contains(&o)
        {
            self.err(
                p(&vb, "octaves"),
                format!("octaves = {o} is out of range"),
                "octaves = 1 to 8",
            );
        }
        match (v.field, &v.file) {
            (crate::pattern::sections::Field::Image, None) => self.err(
                p(&vb, "file"),
                "an image field needs its picture",
                "file = \"gradient.png\" (a PNG, relative to the pattern's folder)",
            ),
            (crate::pattern::sections::Field::Image, Some(_)) | (_, None) => {}
            (_, Some(_)) => self.err(
                p(&vb, "file"),
                "`file` applies to field = \"image\"",
                "remove `file`, or set field = \"image\"",
            ),
        }
        match (&v.mapper, &v.points) {
            (MapperKind::Custom, None) => self.err(
                p(&vb, "points"),
                "a custom mapper needs `points`",
                "points = [[0, 0], [0.5, 1], [1, 0]] with x from 0 to 1",
            ),
            (MapperKind::Custom, Some(pts)) => {
                let sorted = pts.windows(2).all(|w| w[0][0] <= w[1][0]);
                let in_range = pts
                    .iter()
                    .all(|q| (0.0..=1.0).contains(&q[0]) && q[1].is_finite());
                if pts.len() < 2 || !sorted || !in_range {
                    self.err(
                        p(&vb, "points"),
                        "mapper points must be at least 2, with x rising from 0 to 1",
                        "points = [[0, 0], [0.5, 1], [1, 0]]",
                    );
                }
            }
            (_, Some(_)) => self.err(
                p(&vb, "points"),
                "`points` applies to mapper = \"custom\"",
                "remove `points`, or set mapper = \"custom\"",
            ),
            _ => {}
        }
    }

    /// A variation's values over all tiles (its range, and a custom
    /// mapper's points beyond it) within what its parameter may take:
    /// the bounds are checked before any tile is placed, since the
    /// spacing and the sampled turns are worked out from them.
    fn vary_bounds(&mut self, vb: &[Key], v: &crate::pattern::sections::Variation) {
        let (lo, hi) = v.bounds();
        let [a, b] = v.range;
        let (ok, what, help) = match v.param {
            VaryParam::Rotation => (
                lo >= -MAX_DEGREES && hi <= MAX_DEGREES,
                "rotation",
                format!(
                    "range = [min, max] in degrees, each within ±{} (a turn is 360: [0, 360] turns tiles every way)",
                    num(MAX_DEGREES)
                ),
            ),
            VaryParam::Scale => (
                lo > 0.0 && hi <= MAX_FACTOR,
                "scale",
                format!("range = [min, max] with 0 < min, max ≤ {}", num(MAX_FACTOR)),
            ),
            VaryParam::Height => (
                lo >= 0.0 && hi <= MAX_RELIEF_MM,
                "height",
                format!("range = [min, max] in mm, each 0 to {}", num(MAX_RELIEF_MM)),
            ),
        };
        if ok {
            return;
        }
        let reach = if (lo, hi) == (a.min(b), a.max(b)) {
            String::new()
        } else {
            format!(" (its mapper's points reach {} to {})", num(lo), num(hi))
        };
        let key = if reach.is_empty() { "range" } else { "points" };
        self.err(
            p(vb, key),
            format!(
                "{what} range [{}, {}]{reach} is out of range",
                num(a),
                num(b)
            ),
            help,
        );
    }

    /// The relief's numbers (their combinations are [`crate::pattern::resolve`]'s).
    pub(super) fn relief(&mut self, pat: &Pattern) {
        let rb = [Key::Field("relief".into())];
        self.positive(p(&rb, "height"), "height", pat.relief.height, MAX_RELIEF_MM);
        for (k, v) in [
            ("top_scale", pat.relief.top_scale),
            ("chamfer", pat.relief.chamfer),
            ("roof", pat.relief.roof),
            ("wall", pat.relief.wall),
            ("perforation", pat.relief.perforation),
            ("base_thickness", pat.relief.base_thickness),
        ] {
            if let Some(v) = v {
                self.positive(p(&rb, k), k, v, MAX_RELIEF_MM);
            }
        }
    }

    /// The print section: pause heights and the printability limits.
    pub(super) fn print(&mut self, pat: &Pattern) {
        let pb = [Key::Field("print".into())];
        let pr = &pat.print;
        for (k, v) in [
            ("adhesion_height", Some(pr.adhesion_height)),
            ("fabric_thickness", pr.fabric_thickness),
        ] {
            let Some(v) = v else { continue };
            if self.finite(p(&pb, k), v) && !(0.0..=MAX_PAUSE_MM).contains(&v) {
                self.err(
                    p(&pb, k),
                    format!("{k} = {v} is out of range"),
                    format!("0 ≤ {k} ≤ {MAX_PAUSE_MM} mm"),
                );
            }
        }
        for (i, z) in pr.pause_at.iter().enumerate() {
            let mut q = p(&pb, "pause_at");
            q.push(Key::Index(i));
            if self.finite(q.clone(), *z) && *z <= 0.0 {
                self.err(
                    q,
                    format!("pause height {z} mm is not above the bed"),
                    "pause_at = [heights in mm, > 0]",
                );
            }
        }
        for (k, v) in [
            ("min_thickness", pr.min_thickness),
            ("min_gap", pr.min_gap),
            ("min_radius", pr.min_radius),
        ] {
            self.positive(p(&pb, k), k, v, MAX_LIMIT_MM);
        }
        if let Some(s) = pr.max_stiffness
            && self.finite(p(&pb, "max_stiffness"), s)
        {
            if !(1.0..=1e6).contains(&s) {
                self.err(
                    p(&pb, "max_stiffness"),
                    format!("max_stiffness = {} is out of range", num(s)),
                    "1 ≤ max_stiffness ≤ 1000000 (times bare fabric; 1 is the fabric itself)",
                );
            } else if pr.fabric.is_none() {
                self.err(
                    p(&pb, "max_stiffness"),
                    "max_stiffness needs the fabric it is measured against",
                    "name it: fabric = \"denim\" (tessera profiles lists the fabrics; tessera fabric measures yours)",
                );
            }
        }
        if let Some(a) = pr.min_island_area {
            self.positive(p(&pb, "min_island_area"), "min_island_area", a, 1e6);
        }
    }

    /// The flattening tolerance.
    /// The rounding radius, when given in mm.
    pub(super) fn paint(&mut self, pat: &Pattern) {
        if let Some(crate::pattern::sections::Round::Mm(r)) = pat.paint.round {
            let path = vec![Key::Field("paint".into()), Key::Field("round".into())];
            self.positive(path, "round", r, MAX_LIMIT_MM);
        }
    }

    pub(super) fn quality(&mut self, pat: &Pattern) {
        let tol = pat.quality.tolerance;
        if self.finite(
            vec![Key::Field("quality".into()), Key::Field("tolerance".into())],
            tol,
        ) && !(0.001..=1.0).contains(&tol)
        {
            self.err(
                vec![Key::Field("quality".into()), Key::Field("tolerance".into())],
                format!("tolerance = {tol} mm is out of range"),
                "0.001 ≤ tolerance ≤ 1 mm",
            );
        }
    }
}

/// Parameters as a TOML array: `[0.5, 1]`.
fn shown(v: &[f64]) -> String {
    let v: Vec<String> = v.iter().map(|x| num(*x)).collect();
    format!("[{}]", v.join(", "))
}
