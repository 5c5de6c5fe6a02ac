//! The staged session: a pattern and what has been made of it so far,
//! each stage's output kept until an edit reaches that stage. The command
//! line, the editor, sweeps and `check --fix` all build through it, so the
//! chain grammar → paint → tiling → relief → layers → plan → G-code is
//! written once, here.

use std::sync::Arc;

use crate::design::{self, Built};
use crate::error::{Key, Problem};
use crate::mesh::Mesh;
use crate::pattern::Pattern;
use crate::pattern::load::{Loaded, Source};
use crate::profile::{Material, Printer};
use crate::slice::plan::{Head, Planning};
use crate::slice::{Cut, Settings};

/// The stages, in order: an edit that reaches one redoes it and all that
/// follow, and reuses the ones before it. Which edits reach which stage is
/// [`stage_of`]'s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Stage {
    /// The rule stack evaluated into the motif: the primitive, the labels,
    /// the rules and the quality tolerance; and the tiling too for a `tile`
    /// primitive, whose outline is the tiling's prototile inset by its gap.
    Grammar,
    /// The motif painted into its region and mended: `[paint]`, and the
    /// print limits (or the tiling's scale variations) a round mends to.
    Paint,
    /// The region tiled over the fabric into the layout: `[tiling]`.
    Tiling,
    /// The relief mesh: `[relief]`.
    Relief,
    /// The mesh cut into layers, at the two layer heights the printer and
    /// material profiles give: `print.printer` and `print.material`.
    Layers,
    /// The layers planned (paths, order, travels, pauses and objects): the
    /// pause and fabric settings, `print.adhesion_height`, `fabric`,
    /// `fabric_thickness` and `pause_at`. The plan is laid a batch of
    /// layers at a time and not kept.
    Plan,
    /// The plan written as G-code, streamed to its file and never held.
    /// No edit of the pattern reaches this stage alone; the command line's
    /// `--arcs` and `--relative-e` do.
    Gcode,
}

/// The first stage an edit from `old` to `new` reaches, or None when it
/// reaches none: a name, a description, or a check limit that no round
/// mends to (the check is run again on every edit, but it is not a stage
/// that anything after it is made from).
pub fn stage_of(old: &Pattern, new: &Pattern) -> Option<Stage> {
    use crate::paint::mend::Limits;
    use crate::pattern::ShapeKind;
    let (a, b) = (&old.print, &new.print);
    let tile = new.primitive.shape == ShapeKind::Tile;
    if old.primitive != new.primitive
        || old.rules != new.rules
        || old.labels != new.labels
        || old.quality != new.quality
        || (tile && old.tiling != new.tiling)
    {
        Some(Stage::Grammar)
    } else if old.paint != new.paint || Limits::of(old) != Limits::of(new) {
        Some(Stage::Paint)
    } else if old.tiling != new.tiling {
        Some(Stage::Tiling)
    } else if old.relief != new.relief {
        Some(Stage::Relief)
    } else if a.printer != b.printer || a.material != b.material {
        Some(Stage::Layers)
    } else if a.adhesion_height != b.adhesion_height
        || a.fabric != b.fabric
        || a.fabric_thickness != b.fabric_thickness
        || a.pause_at != b.pause_at
    {
        Some(Stage::Plan)
    } else {
        None
    }
}

/// How many times a session (and the sessions it was cloned from) ran
/// each stage it keeps: what an edit saved is what it did not run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Runs {
    pub grammar: usize,
    pub paint: usize,
    pub tiling: usize,
    pub relief: usize,
    pub layers: usize,
}

impl Runs {
    /// These runs and `other`'s, stage by stage.
    pub fn add(&mut self, other: Runs) {
        self.grammar += other.grammar;
        self.paint += other.paint;
        self.tiling += other.tiling;
        self.relief += other.relief;
        self.layers += other.layers;
    }

    /// The runs made since `before` (a count these include).
    pub fn since(self, before: Runs) -> Runs {
        Runs {
            grammar: self.grammar - before.grammar,
            paint: self.paint - before.paint,
            tiling: self.tiling - before.tiling,
            relief: self.relief - before.relief,
            layers: self.layers - before.layers,
        }
    }
}

/// A pattern and the outputs of the stages run on it so far. Cloning one
/// is cheap (the outputs are shared), so a copy can be handed to a thread
/// and what it made taken back with [`Session::adopt`].
#[derive(Clone, Debug)]
pub struct Session {
    pattern: Pattern,
    /// Where the pattern was read from, to locate its problems; None for
    /// the editor's, which shows them as they are.
    source: Option<Arc<Source>>,
    /// The design, and the first of its stages that is out of date, when
    /// one is: the stages before it are reused from this one.
    built: Option<(Arc<Built>, Option<Stage>)>,
    /// The relief of the current design.
    mesh: Option<Arc<Mesh>>,
    /// The layers cut from `mesh`, with the heights they were cut at.
    cut: Option<Arc<Cut>>,
    runs: Runs,
}

impl Session {
    /// A session on `pattern`, nothing made yet; its problems are left
    /// unlocated.
    pub fn new(pattern: Pattern) -> Session {
        Session {
            pattern,
            source: None,
            built: None,
            mesh: None,
            cut: None,
            runs: Runs::default(),
        }
    }

    /// A session on a loaded pattern, whose problems are located in its
    /// file ([`Session::located`]).
    pub fn loaded(l: Loaded) -> Session {
        Session {
            source: Some(Arc::new(l.source)),
            ..Session::new(l.pattern)
        }
    }

    pub fn pattern(&self) -> &Pattern {
        &self.pattern
    }

    /// The pattern, the session let go.
    pub fn into_pattern(self) -> Pattern {
        self.pattern
    }

    /// The file the pattern came from, as messages and the G-code's title
    /// name it.
    pub fn file(&self) -> &str {
        self.source
            .as_deref()
            .map_or(crate::pattern::DEFAULT_NAME, |s| &s.file)
    }

    /// The source, where the pattern has one.
    pub fn source(&self) -> Option<&Source> {
        self.source.as_deref()
    }

    pub fn runs(&self) -> Runs {
        self.runs
    }

    /// Run `stage` with its problem located in the pattern's file (or, for
    /// a session without one, unlocated) as an input error.
    pub fn located<T>(
        &mut self,
        stage: impl FnOnce(&mut Session) -> Result<T, Problem>,
    ) -> crate::error::Result<T> {
        stage(self).map_err(|e| self.error(e))
    }

    /// A problem as the input error it is, located where the pattern has
    /// a source.
    pub fn error(&self, e: Problem) -> crate::error::Error {
        let empty;
        let source = match self.source.as_deref() {
            Some(s) => s,
            None => {
                empty = Source::new(crate::pattern::DEFAULT_NAME, "");
                &empty
            }
        };
        source.error(&[e], Some(&self.pattern))
    }

    /// Let go of `from` and every stage after it: the next call that needs
    /// one runs it again. The design's earlier stages stay, to be reused.
    pub fn invalidate(&mut self, from: Stage) {
        if from <= Stage::Tiling
            && let Some((_, stale)) = &mut self.built
        {
            *stale = Some(stale.map_or(from, |s| s.min(from)));
        }
        if from <= Stage::Relief {
            self.mesh = None;
        }
        if from <= Stage::Layers {
            self.cut = None;
        }
    }

    /// The session on `new` after an edit from this one's pattern: what
    /// the edit did not reach is shared with this one. The stage it
    /// reached, if any, comes with it.
    pub fn edited(&self, new: Pattern) -> (Session, Option<Stage>) {
        let stage = stage_of(&self.pattern, &new);
        // (field by field: cloning the whole would copy the old pattern)
        let mut s = Session {
            pattern: new,
            source: self.source.clone(),
            built: self.built.clone(),
            mesh: self.mesh.clone(),
            cut: self.cut.clone(),
            runs: self.runs,
        };
        if let Some(at) = stage {
            s.invalidate(at);
        }
        (s, stage)
    }

    /// Take from `other`, a session on the same design, the relief and
    /// layers it made that this one has not: the editor's slice and check
    /// threads make them on copies.
    pub fn adopt(&mut self, other: &Session) {
        let same = match (&self.built, &other.built) {
            (Some((a, None)), Some((b, None))) => Arc::ptr_eq(a, b),
            _ => false,
        };
        if !same || self.pattern.relief != other.pattern.relief {
            return;
        }
        if self.mesh.is_none() {
            self.mesh = other.mesh.clone();
        }
        let on = |m: &Option<Arc<Mesh>>| matches!((m, &self.mesh), (Some(a), Some(b)) if Arc::ptr_eq(a, b));
        if self.cut.is_none() && on(&other.mesh) {
            self.cut = other.cut.clone();
        }
    }

    /// The design, current: what is kept, else made again from the first
    /// stage that is out of date.
    pub fn built(&mut self) -> Result<Arc<Built>, Problem> {
        let p = &self.pattern;
        let b = match &self.built {
            Some((b, None)) => return Ok(b.clone()),
            Some((prev, Some(Stage::Tiling))) => {
                self.runs.tiling += 1;
                Built {
                    motif: prev.motif.clone(),
                    region: prev.region.clone(),
                    layout: design::tiled(p, &prev.region)?,
                }
            }
            Some((prev, Some(Stage::Paint))) => {
                self.runs.paint += 1;
                let region = design::painted(p, &prev.motif)?;
                self.runs.tiling += 1;
                Built {
                    motif: prev.motif.clone(),
                    layout: design::tiled(p, &region)?,
                    region,
                }
            }
            _ => {
                self.runs.grammar += 1;
                self.runs.paint += 1;
                self.runs.tiling += 1;
                design::build_pattern(p)?
            }
        };
        let b = Arc::new(b);
        self.built = Some((b.clone(), None));
        Ok(b)
    }

    /// The design, where it is current: nothing is run.
    pub fn current(&self) -> Option<&Arc<Built>> {
        match &self.built {
            Some((b, None)) => Some(b),
            _ => None,
        }
    }

    /// The relief mesh of the design. A relief that makes nothing is a
    /// problem of the relief section.
    pub fn mesh(&mut self) -> Result<Arc<Mesh>, Problem> {
        let b = self.built()?;
        if let Some(m) = &self.mesh {
            return Ok(m.clone());
        }
        self.runs.relief += 1;
        let m = crate::relief::build(&b.layout, &self.pattern.relief)?;
        if m.triangles.is_empty() {
            // the layout has tiles (see design::tiled): the relief made nothing
            return Err(Problem::new(
                vec![Key::Field("relief".into())],
                "the relief makes no solid from the layout",
            )
            .help("a relief height above 0, and walls or a roof thick enough to print"));
        }
        let m = Arc::new(m);
        self.mesh = Some(m.clone());
        Ok(m)
    }

    /// Whether the design's garment pieces, laid side by side, fit the
    /// bed of `printer`: when they do not, by how much and which piece.
    pub fn fits(&mut self, printer: &Printer) -> Result<(), Problem> {
        let b = self.built()?;
        match crate::slice::setup::pieces_misfit(&b, printer) {
            None => Ok(()),
            Some(e) => Err(e),
        }
    }

    /// The limits the pattern is checked against, with `layer` mm for the
    /// height check in place of the profiles'.
    pub fn limits(&self, layer: Option<f64>) -> Result<crate::check::Limits, Problem> {
        crate::check::Limits::at(&self.pattern, layer)
    }

    /// The relief and its printability report, with `layer` mm for the
    /// height check; a bad printer or material is named before any work.
    pub fn checked(
        &mut self,
        layer: Option<f64>,
    ) -> Result<(Arc<Mesh>, crate::check::Report), Problem> {
        let limits = self.limits(layer)?;
        let m = self.mesh()?;
        let b = self.built()?;
        let r = crate::check::check(&self.pattern, &b, Some(&m), &limits);
        Ok((m, r))
    }

    /// The plan's first stages for a slice with `s`, `m` and `p`: the
    /// design's pieces checked against the bed, the relief, and its
    /// layers, which are kept and cut again only when the mesh or the two
    /// layer heights change ([`Cut::fits`]).
    pub fn start_plan<'a>(
        &mut self,
        s: &'a Settings,
        m: &'a Material,
        p: &'a Printer,
    ) -> Result<(Head, Planning<'a>), Problem> {
        self.fits(p)?;
        let b = self.built()?;
        let mesh = self.mesh()?;
        let tiles = b.layout.tile_polygons();
        let kept = self.cut.clone().filter(|c| c.fits(s));
        let started = crate::slice::plan::start_cut(&mesh, kept.as_deref(), &tiles, s, m, p)?;
        if kept.is_none() {
            self.runs.layers += 1;
            self.cut = Some(Arc::new(started.1.cut()));
        }
        Ok(started)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn default() -> Session {
        Session::new(crate::pattern::default_pattern())
    }

    fn slice_runs(s: &mut Session) -> Runs {
        let prof = crate::profile::Profiles::cached();
        let su =
            crate::slice::setup::setup(prof, Some(&s.pattern.print), &Default::default(), "d.toml")
                .unwrap();
        s.start_plan(&su.settings, su.material, su.printer).unwrap();
        s.runs()
    }

    #[test]
    fn each_edit_runs_only_the_stages_it_reaches() {
        let mut s = default();
        let r0 = slice_runs(&mut s);
        assert_eq!(
            r0,
            Runs {
                grammar: 1,
                paint: 1,
                tiling: 1,
                relief: 1,
                layers: 1
            }
        );
        let b0 = s.current().unwrap().clone();
        let edit = |s: &Session, f: &dyn Fn(&mut Pattern)| {
            let mut p = s.pattern.clone();
            f(&mut p);
            s.edited(p)
        };
        // a pause: the layers are kept
        let (mut t, at) = edit(&s, &|p| p.print.pause_at = vec![0.8]);
        assert_eq!(at, Some(Stage::Plan));
        assert_eq!(slice_runs(&mut t), r0);
        // the relief: the design is kept, the mesh and layers are not
        let (mut t, at) = edit(&s, &|p| p.relief.height += 0.5);
        assert_eq!(at, Some(Stage::Relief));
        let r = slice_runs(&mut t);
        assert_eq!((r.tiling, r.relief, r.layers), (1, 2, 2));
        assert!(Arc::ptr_eq(t.current().unwrap(), &b0));
        // the tiling: the motif and region are reused
        let (mut t, at) = edit(&s, &|p| p.tiling.gap += 0.5);
        assert_eq!(at, Some(Stage::Tiling));
        let r = slice_runs(&mut t);
        assert_eq!((r.grammar, r.paint, r.tiling), (1, 1, 2));
        let fresh = design::build_pattern(t.pattern()).unwrap();
        assert_eq!(t.current().unwrap().layout, fresh.layout);
        // a rule: everything
        let (mut t, at) = edit(&s, &|p| p.quality.tolerance *= 0.5);
        assert_eq!(at, Some(Stage::Grammar));
        assert_eq!(slice_runs(&mut t).grammar, 2);
        // a name reaches nothing
        assert_eq!(edit(&s, &|p| p.name = Some("x".into())).1, None);
    }

    #[test]
    fn a_tile_primitive_s_motif_is_made_again_when_its_tiling_changes() {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/fixtures/isohedral-u.toml"
        ))
        .unwrap();
        let p = crate::pattern::load::parse("i.toml", &text)
            .unwrap()
            .pattern;
        assert_eq!(p.primitive.shape, crate::pattern::ShapeKind::Tile);
        let mut s = Session::new(p);
        s.built().unwrap();
        let mut q = s.pattern.clone();
        q.tiling.gap += 0.5;
        let (mut t, at) = s.edited(q);
        assert_eq!(at, Some(Stage::Grammar));
        let fresh = design::build_pattern(t.pattern()).unwrap();
        assert_eq!(t.built().unwrap().region.polygons, fresh.region.polygons);
        // (the old motif would not do: the tile is inset by the gap)
        assert_ne!(s.built().unwrap().region.polygons, fresh.region.polygons);
    }

    #[test]
    fn a_copy_s_relief_and_layers_are_adopted_only_for_the_same_design() {
        let mut s = default();
        s.built().unwrap();
        let mut t = s.clone();
        slice_runs(&mut t);
        s.adopt(&t);
        assert!(Arc::ptr_eq(&s.mesh().unwrap(), &t.mesh().unwrap()));
        assert_eq!(s.runs().relief, 0, "the mesh came from the copy");
        // a copy of another relief is not taken
        let mut q = s.pattern.clone();
        q.relief.height += 0.5;
        let (mut u, _) = s.edited(q);
        let mut v = u.clone();
        v.pattern.relief.height += 0.5;
        slice_runs(&mut v);
        u.adopt(&v);
        assert!(u.mesh.is_none());
    }
}
