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
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use glam::DVec2;

use super::fields::{self, Entry, Field};
use super::recovery;
use crate::check::Report;
use crate::design::Built;
use crate::error::Problem;
use crate::pattern::Pattern;
use crate::pattern::load::Source;
use crate::pipeline::{Session, Stage};
use crate::slice::read::Toolpaths;

pub use crate::pattern::spec::new_rule;

mod files;
mod history;
mod jobs;
mod keys;
pub mod neighbours;
pub mod send;

use jobs::Worker;

/// Which panel the movement keys act on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Focus {
    Stack,
    Params,
    Preview,
}

/// What a typed line is for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// The selected parameter's exact value.
    Value,
    /// A file name to save the pattern as.
    SaveAs,
    /// A file name for the G-code.
    Gcode,
    /// The printer host to send the written G-code to.
    Host,
}

/// The editor's modes; all but `Normal` take the keys first.
#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    Normal,
    Help,
    /// The metrics of the design: its texture and how much it stiffens
    /// the fabric ([`App::metrics`]).
    Metrics,
    /// The menu of the nine rules, with the highlighted one.
    AddRule(usize),
    /// A line being typed. A refused line stays, with the reason.
    Input {
        purpose: Purpose,
        buf: String,
        error: Option<String>,
    },
    /// Unsaved changes and a quit key: save, discard or stay.
    ConfirmQuit,
    /// A recovery file was found at start.
    Recover,
    /// Slicing and the layer browser.
    Slice,
    /// The selected parameter's neighbours side by side
    /// ([`App::neighbours`]).
    Neighbours,
}

/// How close a view is, and where: the preview's and the layers'.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Framing {
    /// 1 = the whole; 2 = twice as close ([`ZOOM`] bounds it).
    pub zoom: f64,
    /// Centre offset, as a fraction of the whole view's size (within a
    /// half either way).
    pub pan: DVec2,
}

impl Default for Framing {
    fn default() -> Self {
        Framing {
            zoom: 1.0,
            pan: DVec2::ZERO,
        }
    }
}

impl Framing {
    /// Closer by `f` (farther below 1); the whole again is centred.
    pub fn zoom_by(&mut self, f: f64) {
        self.zoom = (self.zoom * f).clamp(ZOOM.0, ZOOM.1);
        if (self.zoom - 1.0).abs() < crate::geom::tol::SAME {
            self.pan = DVec2::ZERO;
        }
    }

    /// Moved by a tenth of what is shown, `x` and `y` of them.
    pub fn pan_by(&mut self, x: f64, y: f64) {
        let step = 0.1 / self.zoom;
        self.pan =
            (self.pan + DVec2::new(x, y) * step).clamp(DVec2::splat(-0.5), DVec2::splat(0.5));
    }

    /// The part of `home` shown.
    pub fn view(&self, home: crate::geom::poly::BBox) -> crate::geom::poly::BBox {
        let size = home.size();
        let c = (home.min + home.max) * 0.5 + self.pan * size;
        let half = size * 0.5 / self.zoom;
        crate::geom::poly::BBox {
            min: c - half,
            max: c + half,
        }
    }
}

/// How the preview looks at the design.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct View {
    /// One motif instead of the tiled layout.
    pub motif: bool,
    pub framing: Framing,
    /// Mark check violations.
    pub marks: bool,
    /// Draw the tiling's cells over the layout: the lattice's, or each
    /// rhomb or hat.
    pub cells: bool,
}

/// How long the keys must pause before the check of the new design starts.
pub const CHECK_DELAY: Duration = Duration::from_millis(150);

/// The zoom range.
pub const ZOOM: (f64, f64) = (1.0, 64.0);

/// The newest check results.
#[derive(Clone, Debug, Default)]
pub struct Checked {
    /// The design generation it belongs to.
    pub generation: u64,
    pub report: Option<Result<Report, crate::error::Problem>>,
}

/// The metrics of a design generation, when asked for, or why there are
/// none.
#[derive(Default)]
pub struct Measured {
    pub generation: u64,
    pub metrics: Option<Result<crate::measure::metrics::Metrics, crate::error::Problem>>,
}

/// A finished slice.
#[derive(Clone, Debug)]
pub struct Sliced {
    /// The totals (its text is in `gcode`).
    pub output: crate::slice::gcode::Output,
    /// The G-code, in the temporary folder until it is written where the
    /// user asks (and removed with the slice).
    pub gcode: Arc<crate::files::Scratch>,
    pub paths: Toolpaths,
    /// The bounds of every layer's toolpaths, mm: the layer view's frame,
    /// so layers line up as they are browsed.
    pub bounds: crate::geom::poly::BBox,
    /// Each layer's paths' bounds: a zoomed view draws only the paths it
    /// shows.
    pub boxes: Vec<Vec<crate::geom::poly::BBox>>,
    pub material: String,
    pub printer: String,
    /// The nominal extrusion width, mm (the layer view draws thinner and
    /// thicker beads apart).
    pub width: f64,
    /// How well the beads fill the layers above the fabric: measured
    /// after the slice is shown, so None until the measure is in.
    pub fit: Option<crate::slice::report::Fit>,
    /// The design it was sliced from (to tell when it is out of date).
    pub generation: u64,
    pub seconds: f64,
    /// The session it was sliced in, with the relief and layers it made:
    /// the editor's own takes them ([`Session::adopt`]) for the next slice
    /// of the same design.
    pub(super) kept: Option<Session>,
}

impl Sliced {
    /// Its G-code's text, read from its file.
    pub fn gcode_text(&self) -> std::io::Result<String> {
        std::fs::read_to_string(self.gcode.path())
    }
}

/// A slice in progress.
pub struct Running {
    pub done: Arc<AtomicUsize>,
    pub total: Arc<AtomicUsize>,
    pub started: Instant,
    rx: mpsc::Receiver<SliceMsg>,
    /// Set to stop the slice (Esc): it ends after the batch of layers
    /// being laid, and its G-code file goes.
    stop: Arc<AtomicBool>,
}

/// What a slice's thread sends: the slice as soon as its G-code is
/// planned and written, then the fill measure of its layers.
pub(super) enum SliceMsg {
    Sliced(Result<Box<Sliced>, Problem>),
    Fit(crate::slice::report::Fit),
}

/// The slicing screen.
#[derive(Default)]
pub struct SliceState {
    pub running: Option<Running>,
    pub result: Option<Sliced>,
    /// The fill measure of the slice shown, while it is worked out.
    pub(super) measuring: Option<mpsc::Receiver<SliceMsg>>,
    /// Why the last slice failed, drawn as [`describe`] words it.
    pub error: Option<Problem>,
    /// The layer shown.
    pub layer: usize,
    /// The file the slice shown was last written to (what `s` sends).
    pub written: Option<PathBuf>,
    /// An upload to a printer host, going on in the background.
    pub upload: Option<send::Upload>,
    /// The printer hosts' names, as read when `s` asked for one.
    pub hosts: Vec<String>,
    /// How close the layers view is, and where.
    pub framing: Framing,
    /// The layer last drawn, with what it was drawn from: a frame that
    /// changes none of that reuses it.
    pub(crate) drawn: std::cell::RefCell<Option<LayerDrawn>>,
    /// How many layers were rastered afresh (not taken from the last).
    pub layer_rasters: std::cell::Cell<u64>,
    /// The stages the slices' threads ran (their sessions' runs): what
    /// the editor's session saved them is what they did not.
    pub runs: Arc<std::sync::Mutex<crate::pipeline::Runs>>,
    /// How many slices' threads are at work (a stopped one winds down).
    pub slicing: Arc<AtomicUsize>,
}

/// A layer as the layers view drew it, and what from: the slice (by its
/// G-code file's name, which no other slice of the process has), the
/// layer, the part of the bed shown and the size.
pub(crate) struct LayerDrawn {
    pub slice: PathBuf,
    pub layer: usize,
    pub view: crate::geom::poly::BBox,
    pub cols: usize,
    pub rows: usize,
    pub lines: Vec<String>,
}

/// A state to return to with undo.
#[derive(Clone, Debug)]
struct Snapshot {
    pattern: Pattern,
    sel: usize,
    field: usize,
    what: String,
}

/// Severity of the status message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Info,
    Error,
}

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
    pub fault: Option<Problem>,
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

    /// A problem on the status line, kept for [`App::go_to_fault`].
    pub(super) fn say_problem(&mut self, p: Problem) {
        let hint = if fault_place(&p, self.pattern()).is_some() {
            " (E goes to it)"
        } else {
            ""
        };
        self.say_error(format!("{}{hint}", describe(&p, self.pattern())));
        self.fault = Some(p);
    }

    /// Select the entry and field of the last problem reported
    /// ([`App::fault`]), with the parameters focused; from the slicing
    /// screen, back to the panels.
    pub fn go_to_fault(&mut self) {
        // (on the slicing screen, the problem it shows)
        let shown = if self.mode == Mode::Slice {
            self.slice.error.as_ref()
        } else {
            self.fault.as_ref()
        };
        let Some(p) = shown else {
            return self.say("no problem to go to");
        };
        let Some((entry, field)) = fault_place(p, self.pattern()) else {
            return self.say("the problem names no place in the pattern");
        };
        let entries = self.entries();
        self.sel = entries.iter().position(|e| *e == entry).unwrap_or(0);
        self.field = field;
        self.focus = Focus::Params;
        if self.mode == Mode::Slice {
            self.mode = Mode::Normal;
        }
        let what = describe(p, self.pattern());
        self.say_error(what);
    }

    // ---- actions ----------------------------------------------------

    /// "rule 2 (repeat)", "primitive", "tiling" ...
    pub fn entry_title(&self, e: Entry) -> String {
        match e {
            Entry::Primitive => format!("primitive ({})", self.pattern().primitive.shape.name()),
            Entry::Rule(i) => format!("rule {} ({})", i + 1, self.pattern().rules[i].name()),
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

/// A problem of an edited pattern in one line, naming the rule.
/// The stack entry and the index of the field in it that a problem's key
/// names: the field whose path is the key's, else the first under it,
/// else the one the key lies under (`tiling.fabric.pieces` is the
/// tiling's `fabric.pieces`; a key that names a whole section selects its
/// first field). None for a key outside the pattern's sections.
pub fn fault_place(p: &Problem, pat: &Pattern) -> Option<(Entry, usize)> {
    use crate::error::Key;
    let (entry, rest) = match p.path.as_slice() {
        [Key::Field(r), Key::Index(i), rest @ ..] if r == "rules" && *i < pat.rules.len() => {
            (Entry::Rule(*i), rest)
        }
        [Key::Field(s), rest @ ..] => (
            match s.as_str() {
                "primitive" => Entry::Primitive,
                "tiling" => Entry::Tiling,
                "relief" => Entry::Relief,
                "print" => Entry::Print,
                _ => return None,
            },
            rest,
        ),
        _ => return None,
    };
    let dotted = rest
        .iter()
        .map(|k| match k {
            Key::Field(f) => f.clone(),
            Key::Index(i) => i.to_string(),
        })
        .collect::<Vec<_>>()
        .join(".");
    let fields = fields::fields(entry, pat);
    let under = |a: &str, b: &str| a.strip_prefix(b).is_some_and(|t| t.starts_with('.'));
    let k = fields
        .iter()
        .position(|f| f.path == dotted)
        .or_else(|| fields.iter().position(|f| under(f.path, &dotted)))
        .or_else(|| fields.iter().position(|f| under(&dotted, f.path)))
        .unwrap_or(0);
    Some((entry, k))
}

pub fn describe(p: &crate::error::Problem, pat: &Pattern) -> String {
    let d = Source::new("", "").locate(p, Some(pat));
    let mut s = String::new();
    if let Some((n, name)) = &d.rule {
        s.push_str(&format!("rule {n} ({name}): "));
    } else if let Some(crate::error::Key::Field(f)) = p.path.first() {
        s.push_str(&format!("{f}: "));
    }
    s.push_str(&d.message);
    if let Some(h) = &d.help {
        s.push_str(&format!(" — {h}"));
    }
    s
}
