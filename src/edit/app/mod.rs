//! The editor's state and its update function: a key in, a state change
//! out. Nothing here draws; [`super::view`] renders the state.
//!
//! The pattern in the state is always valid: an edit that the validator or
//! a pipeline stage refuses leaves the pattern as it was and says why (the
//! rule, what would be valid). Every accepted change is undoable, marks the
//! file dirty and is written to the recovery file at once.
//!
//! The checks (tens of ms on a large design) run on a worker thread that
//! always takes the newest design, and slicing on a thread of its own, so
//! no key waits for them.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use glam::DVec2;

use super::fields::{self, Entry, Field};
use super::recovery;
use crate::design::Built;
use crate::error::Problem;
use crate::pattern::Pattern;
use crate::pipeline::{Session, Stage};

pub use crate::pattern::spec::new_rule;

mod fault;
mod files;
mod history;
mod jobs;
mod keys;
pub mod neighbours;
pub mod send;
mod state;

pub use fault::{Fault, describe, fault_place};
use jobs::Worker;
pub use state::*;

/// The whole editor.
pub struct App {
    /// The pattern and what has been made of it: the design always, and
    /// the relief and its layers once a slice or the metrics made them.
    session: Session,
    /// The session's design (made when the pattern was installed).
    built: Arc<Built>,
    /// Bumped on every accepted change.
    pub generation: u64,
    /// The first stage the last change reached (None: none, as for a
    /// check limit or the name).
    pub last_stage: Option<Stage>,
    /// The file, or `None` for the untitled default.
    pub path: Option<PathBuf>,
    /// The pattern as last saved (or opened).
    saved: Pattern,
    /// The text `saved` was read from or written as: a save rewrites only
    /// the values changed since, keeping the file's comments.
    pub saved_text: Option<String>,
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    /// Index into [`Entry::all`].
    pub sel: usize,
    /// Index into the selected entry's fields.
    pub field: usize,
    pub focus: Focus,
    pub mode: Mode,
    pub view: View,
    pub status: Option<(String, Level)>,
    /// The last problem reported with a place in the pattern (a refused
    /// edit's, a failed slice's or fix's) until a design builds, which
    /// [`App::go_to_fault`] selects; kept as a problem, and worded only
    /// where it is drawn.
    pub fault: Option<Fault>,
    pub checked: Checked,
    pub slice: SliceState,
    pub quit: bool,
    /// Where unsaved changes are kept; `None` turns recovery off (tests).
    pub recovery: Option<PathBuf>,
    /// A recovery file's pattern, offered in [`Mode::Recover`].
    pub recovered: Option<Pattern>,
    worker: Worker,
    /// The metrics of the design last asked for.
    measured: Measured,
    /// When the pending check is to start.
    check_due: Option<Instant>,
    /// The last preview drawn, with what it was drawn from: a frame that
    /// changes none of that (moving through the stack, typing) reuses it.
    preview: std::cell::RefCell<Option<PreviewCache>>,
    /// How many previews were rastered afresh (not taken from the last):
    /// what tells a reused preview from a new one that looks the same.
    pub rasters: std::cell::Cell<u64>,
    /// How long an edit's build is waited for before it goes on in the
    /// background (`None`: to the end). Meanwhile the last good design
    /// stays on screen and Esc cancels the edit.
    pub build_wait: Option<Duration>,
    /// An edit whose build outlasted [`App::build_wait`].
    pub pending: Option<PendingBuild>,
    /// The neighbour row, while it is open.
    pub neighbours: Option<neighbours::Row>,
}

/// The build of an edit, going on in the background.
pub struct PendingBuild {
    rx: mpsc::Receiver<Rebuilt>,
    new: Pattern,
    sel: usize,
    /// The selection when the edit was made, for its undo step.
    from: (usize, usize),
    pub what: String,
    /// The typed line the edit came from, reopened if the build fails.
    retry: Option<Mode>,
    pub started: Instant,
}

impl std::fmt::Debug for PendingBuild {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PendingBuild({})", self.what)
    }
}

/// A braille preview and the inputs it was drawn from.
struct PreviewCache {
    built: Arc<Built>,
    motif: bool,
    cells: bool,
    view: crate::geom::poly::BBox,
    marks: Vec<DVec2>,
    cols: usize,
    rows: usize,
    style: crate::render::preview::Style,
    lines: Vec<String>,
}

/// A design built after an edit: its session, its design, and the first
/// stage the edit reached; or why it does not build.
pub(super) type Rebuilt = Result<(Session, Arc<Built>, Option<Stage>), Problem>;

/// The session on `new` after an edit from `from`'s pattern, its design
/// made again from the first stage the edit reached.
pub(super) fn rebuild(from: &Session, new: Pattern) -> Rebuilt {
    let (mut s, stage) = from.edited(new);
    let b = s.built()?;
    Ok((s, b, stage))
}

impl App {
    /// The pattern being edited.
    pub fn pattern(&self) -> &Pattern {
        self.session.pattern()
    }

    /// Its design.
    pub fn built(&self) -> &Arc<Built> {
        &self.built
    }

    /// The braille preview of the current design through `view`, drawn
    /// again only when the design, the view, the marks or the size changed;
    /// with the tiling's cells where the view has them on.
    pub fn preview_lines(
        &self,
        motif: bool,
        view: crate::geom::poly::BBox,
        marks: &[DVec2],
        o: crate::render::preview::Options,
    ) -> Vec<String> {
        let mut cache = self.preview.borrow_mut();
        if let Some(c) = cache.as_ref()
            && Arc::ptr_eq(&c.built, &self.built)
            && c.motif == motif
            && c.cells == self.view.cells
            && c.view == view
            && c.marks == marks
            && (c.cols, c.rows, c.style) == (o.cols, o.rows, o.style)
        {
            return c.lines.clone();
        }
        let lines = if self.view.cells && !motif {
            crate::render::preview::of_built_with_cells(&self.built, Some(view), marks, o)
        } else {
            crate::render::preview::of_built(&self.built, motif, Some(view), marks, o)
        };
        self.rasters.set(self.rasters.get() + 1);
        *cache = Some(PreviewCache {
            built: self.built.clone(),
            motif,
            cells: self.view.cells,
            view,
            marks: marks.to_vec(),
            cols: o.cols,
            rows: o.rows,
            style: o.style,
            lines: lines.clone(),
        });
        lines
    }

    /// Layer `i` of the slice shown, through the layers view's framing,
    /// `o` big: drawn again only when the slice, the layer, the framing
    /// or the size changed (a frame that changes none of them, a status
    /// line or a gauge, takes the last), and then only the paths in view.
    pub fn layer_lines(&self, i: usize, o: crate::render::preview::Options) -> Vec<String> {
        let Some(s) = &self.slice.result else {
            return Vec::new();
        };
        let Some(l) = s.paths.layers.get(i) else {
            return Vec::new();
        };
        let view = self.slice.framing.view(s.bounds);
        let slice = s.gcode.path();
        let mut cache = self.slice.drawn.borrow_mut();
        if let Some(c) = cache.as_ref()
            && c.slice == slice
            && c.layer == i
            && c.view == view
            && (c.cols, c.rows) == (o.cols, o.rows)
        {
            return c.lines.clone();
        }
        self.slice
            .layer_rasters
            .set(self.slice.layer_rasters.get() + 1);
        let lines = crate::render::preview::render_beads(
            &l.paths,
            &l.widths,
            s.boxes.get(i).map(Vec::as_slice),
            s.width,
            view,
            o,
        );
        *cache = Some(LayerDrawn {
            slice: slice.to_path_buf(),
            layer: i,
            view,
            cols: o.cols,
            rows: o.rows,
            lines: lines.clone(),
        });
        lines
    }

    /// An editor on a pattern (a file's, or the default when `path` is
    /// `None`). `recovery` is where unsaved changes go; a file already
    /// there that differs from the pattern is offered back.
    pub fn new(
        pattern: Pattern,
        path: Option<PathBuf>,
        recovery: Option<PathBuf>,
    ) -> Result<App, crate::error::Problem> {
        let saved = pattern.clone();
        let mut session = Session::new(pattern);
        let built = session.built()?;
        let mut app = App {
            saved,
            saved_text: None,
            session,
            built,
            generation: 0,
            last_stage: Some(Stage::Grammar),
            path,
            undo: Vec::new(),
            redo: Vec::new(),
            sel: 0,
            field: 0,
            focus: Focus::Stack,
            mode: Mode::Normal,
            view: View::default(),
            status: None,
            fault: None,
            checked: Checked::default(),
            slice: SliceState::default(),
            quit: false,
            recovery,
            recovered: None,
            worker: Worker::start(),
            measured: Measured::default(),
            check_due: None,
            preview: Default::default(),
            rasters: Default::default(),
            build_wait: None,
            pending: None,
            neighbours: None,
        };
        if let Some(rp) = app.recovery.clone() {
            // a recovery file is only removed when it holds nothing new
            match recovery::read(&rp) {
                Some(Ok(p)) if p == *app.pattern() => recovery::remove(&rp),
                Some(Ok(p)) => match Session::new(p.clone()).built() {
                    Ok(_) => {
                        app.recovered = Some(p);
                        app.mode = Mode::Recover;
                    }
                    Err(e) => {
                        let kept = recovery::set_aside(&rp);
                        app.say_error(format!(
                            "the recovery file does not build ({}); it is kept as {}",
                            describe(&e, &p),
                            kept.display()
                        ))
                    }
                },
                Some(Err(e)) => {
                    let kept = recovery::set_aside(&rp);
                    app.say_error(format!(
                        "the recovery file is unreadable; it is kept as {}: {e}",
                        kept.display()
                    ))
                }
                None => {}
            }
        }
        app.send_check();
        Ok(app)
    }

    /// The file name shown in the title and in messages.
    pub fn file_name(&self) -> String {
        match &self.path {
            Some(p) => p.display().to_string(),
            None => crate::pattern::DEFAULT_NAME.to_string(),
        }
    }

    pub fn dirty(&self) -> bool {
        *self.pattern() != self.saved
    }

    pub fn entries(&self) -> Vec<Entry> {
        Entry::all(self.pattern())
    }

    pub fn entry(&self) -> Entry {
        let e = self.entries();
        e[self.sel.min(e.len() - 1)]
    }

    pub fn fields(&self) -> Vec<Field> {
        fields::fields(self.entry(), self.pattern())
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    pub(super) fn say(&mut self, s: impl Into<String>) {
        self.status = Some((s.into(), Level::Info));
    }

    pub(super) fn say_error(&mut self, s: impl Into<String>) {
        self.status = Some((s.into(), Level::Error));
    }

    /// A problem of the design on screen on the status line, kept for
    /// [`App::go_to_fault`].
    pub(super) fn say_problem(&mut self, p: Problem) {
        self.say_fault(Fault::here(p));
    }

    /// A problem on the status line, with a hint when [`App::go_to_fault`]
    /// has a place to go to, and kept for it; its words, for a typed line
    /// to show too.
    pub(super) fn say_fault(&mut self, f: Fault) -> String {
        let now = self.pattern();
        let placed = f
            .on_screen(now)
            .is_some_and(|p| fault_place(&p, now).is_some());
        let hint = if placed { " (E goes to it)" } else { "" };
        let words = f.words(now);
        self.say_error(format!("{words}{hint}"));
        self.fault = Some(f);
        words
    }

    /// Select the entry and field of the last problem reported
    /// ([`App::fault`]), with the parameters focused; from the slicing
    /// screen, back to the panels.
    pub fn go_to_fault(&mut self) {
        // (on the slicing screen, the problem it shows)
        let shown = if self.mode == Mode::Slice {
            self.slice.error.clone().map(Fault::here)
        } else {
            self.fault.clone()
        };
        let Some(f) = shown else {
            return self.say("no problem to go to");
        };
        let Some(p) = f.on_screen(self.pattern()) else {
            let words = f.words(self.pattern());
            return self.say_error(format!("{words} (in the refused edit only)"));
        };
        let Some((entry, field)) = fault_place(&p, self.pattern()) else {
            return self.say("the problem names no place in the pattern");
        };
        let entries = self.entries();
        self.sel = entries.iter().position(|e| *e == entry).unwrap_or(0);
        self.field = field;
        self.focus = Focus::Params;
        if self.mode == Mode::Slice {
            self.mode = Mode::Normal;
        }
        let what = describe(&p, self.pattern());
        self.say_error(what);
    }

    // ---- actions ----------------------------------------------------

    /// "rule 2 (repeat)", "primitive", "tiling" ...
    pub fn entry_title(&self, e: Entry) -> String {
        match e {
            Entry::Primitive => format!("primitive ({})", self.pattern().primitive.shape.name()),
            Entry::Rule(i) => self.pattern().rule_title(i),
            Entry::Tiling => "tiling".into(),
            Entry::Relief => "relief".into(),
            Entry::Print => "print".into(),
        }
    }

    // ---- keys ---------------------------------------------------------

    /// The update function: one key, one state change.
    /// Stop when asked to by a signal: the recovery file already holds every
    /// change, so only the terminal needs restoring.
    pub fn interrupted(flag: &AtomicBool) -> bool {
        flag.load(Ordering::Relaxed)
    }
}
