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

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use glam::DVec2;

use super::fields::{self, Change, Entry, Field};

mod keys;
use super::recovery;
use crate::check::{self, Report};
use crate::design::{self, Built, Stage};
use crate::files::write_atomic;
use crate::pattern::keep;
use crate::pattern::load::{Source, to_toml};
use crate::pattern::rule::{self as r, Rule};
use crate::pattern::{Pattern, Primitive, ShapeKind};
use crate::profile::Profiles;
use crate::slice::read::Toolpaths;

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
}

/// The editor's modes; all but `Normal` take the keys first.
#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    Normal,
    Help,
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
}

/// How the preview looks at the design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// One motif instead of the tiled layout.
    pub motif: bool,
    /// 1 = the whole design; 2 = twice as close.
    pub zoom: f64,
    /// Centre offset, as a fraction of the whole view's size.
    pub pan: DVec2,
    /// Mark check violations.
    pub marks: bool,
}

impl Default for View {
    fn default() -> Self {
        View {
            motif: false,
            zoom: 1.0,
            pan: DVec2::ZERO,
            marks: false,
        }
    }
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
    pub report: Option<Result<Report, String>>,
}

/// A finished slice.
#[derive(Clone, Debug)]
pub struct Sliced {
    pub output: crate::slice::gcode::Output,
    pub paths: Toolpaths,
    /// The bounds of every layer's toolpaths, mm: the layer view's frame,
    /// so layers line up as they are browsed.
    pub bounds: crate::geom::poly::BBox,
    pub material: String,
    pub printer: String,
    /// The nominal extrusion width, mm (the layer view draws thinner and
    /// thicker beads apart).
    pub width: f64,
    /// How well the beads fill the layers above the fabric.
    pub fit: crate::slice::report::Fit,
    /// The design it was sliced from (to tell when it is out of date).
    pub generation: u64,
    pub seconds: f64,
}

/// A slice in progress.
pub struct Running {
    pub done: Arc<AtomicUsize>,
    pub total: Arc<AtomicUsize>,
    pub started: Instant,
    rx: mpsc::Receiver<Result<Sliced, String>>,
}

/// The slicing screen.
#[derive(Default)]
pub struct SliceState {
    pub running: Option<Running>,
    pub result: Option<Sliced>,
    pub error: Option<String>,
    /// The layer shown.
    pub layer: usize,
}

/// A state to return to with undo.
#[derive(Clone, Debug)]
struct Snapshot {
    pattern: Pattern,
    sel: usize,
    field: usize,
    what: String,
}

struct CheckJob {
    generation: u64,
    pattern: Pattern,
    built: Arc<Built>,
}

/// The check worker: one thread, always the newest job.
struct Worker {
    jobs: mpsc::Sender<CheckJob>,
    done: mpsc::Receiver<(u64, Result<Report, String>)>,
}

impl Worker {
    fn start() -> Worker {
        let (jobs, rx) = mpsc::channel::<CheckJob>();
        let (tx, done) = mpsc::channel();
        std::thread::spawn(move || {
            // one thread for the checks, so the keys keep the other cores
            let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().ok();
            while let Ok(mut job) = rx.recv() {
                while let Ok(newer) = rx.try_recv() {
                    job = newer;
                }
                let run = || {
                    check::against_pattern(&job.pattern, &job.built, None, None)
                        .map_err(|p| p.message)
                };
                let r = match &pool {
                    Some(p) => p.install(run),
                    None => run(),
                };
                if tx.send((job.generation, r)).is_err() {
                    break;
                }
            }
        });
        Worker { jobs, done }
    }
}

/// Severity of the status message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Info,
    Error,
}

/// The whole editor.
pub struct App {
    pub pattern: Pattern,
    pub built: Arc<Built>,
    /// Bumped on every accepted change.
    pub generation: u64,
    /// The stage the last change reached.
    pub last_stage: Stage,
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
    pub checked: Checked,
    pub slice: SliceState,
    pub quit: bool,
    /// Where unsaved changes are kept; `None` turns recovery off (tests).
    pub recovery: Option<PathBuf>,
    /// A recovery file's pattern, offered in [`Mode::Recover`].
    pub recovered: Option<Pattern>,
    worker: Worker,
    /// When the pending check is to start.
    check_due: Option<Instant>,
    /// The last preview drawn, with what it was drawn from: a frame that
    /// changes none of that (moving through the stack, typing) reuses it.
    preview: std::cell::RefCell<Option<PreviewCache>>,
    /// How long an edit's build is waited for before it goes on in the
    /// background (`None`: to the end). Meanwhile the last good design
    /// stays on screen and Esc cancels the edit.
    pub build_wait: Option<Duration>,
    /// An edit whose build outlasted [`App::build_wait`].
    pub pending: Option<PendingBuild>,
}

/// The build of an edit, going on in the background.
pub struct PendingBuild {
    rx: mpsc::Receiver<Result<(Arc<Built>, Stage), crate::error::Problem>>,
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
    view: crate::geom::poly::BBox,
    marks: Vec<DVec2>,
    cols: usize,
    rows: usize,
    style: crate::export::preview::Style,
    lines: Vec<String>,
}

impl App {
    /// The braille preview of the current design through `view`, drawn
    /// again only when the design, the view, the marks or the size changed.
    pub fn preview_lines(
        &self,
        motif: bool,
        view: crate::geom::poly::BBox,
        marks: &[DVec2],
        o: crate::export::preview::Options,
    ) -> Vec<String> {
        let mut cache = self.preview.borrow_mut();
        if let Some(c) = cache.as_ref()
            && Arc::ptr_eq(&c.built, &self.built)
            && c.motif == motif
            && c.view == view
            && c.marks == marks
            && (c.cols, c.rows, c.style) == (o.cols, o.rows, o.style)
        {
            return c.lines.clone();
        }
        let lines = crate::export::preview::of_built(&self.built, motif, Some(view), marks, o);
        *cache = Some(PreviewCache {
            built: self.built.clone(),
            motif,
            view,
            marks: marks.to_vec(),
            cols: o.cols,
            rows: o.rows,
            style: o.style,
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
    ) -> Result<App, String> {
        let built = Arc::new(design::build_pattern(&pattern).map_err(|p| p.message)?);
        let mut app = App {
            saved: pattern.clone(),
            saved_text: None,
            pattern,
            built,
            generation: 0,
            last_stage: Stage::Grammar,
            path,
            undo: Vec::new(),
            redo: Vec::new(),
            sel: 0,
            field: 0,
            focus: Focus::Stack,
            mode: Mode::Normal,
            view: View::default(),
            status: None,
            checked: Checked::default(),
            slice: SliceState::default(),
            quit: false,
            recovery,
            recovered: None,
            worker: Worker::start(),
            check_due: None,
            preview: Default::default(),
            build_wait: None,
            pending: None,
        };
        if let Some(rp) = app.recovery.clone() {
            // a recovery file is only removed when it holds nothing new
            match recovery::read(&rp) {
                Some(Ok(p)) if p == app.pattern => recovery::remove(&rp),
                Some(Ok(p)) => match design::build_pattern(&p) {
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
        self.pattern != self.saved
    }

    pub fn entries(&self) -> Vec<Entry> {
        Entry::all(&self.pattern)
    }

    pub fn entry(&self) -> Entry {
        let e = self.entries();
        e[self.sel.min(e.len() - 1)]
    }

    pub fn fields(&self) -> Vec<Field> {
        fields::fields(self.entry(), &self.pattern)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    fn say(&mut self, s: impl Into<String>) {
        self.status = Some((s.into(), Level::Info));
    }

    fn say_error(&mut self, s: impl Into<String>) {
        self.status = Some((s.into(), Level::Error));
    }

    /// Take finished background work. True when something changed.
    pub fn poll(&mut self) -> bool {
        let mut changed = self.finish_pending();
        if self.check_due.is_some_and(|t| Instant::now() >= t) {
            self.send_check();
        }
        while let Ok((generation, r)) = self.worker.done.try_recv() {
            if generation == self.generation {
                self.checked = Checked {
                    generation,
                    report: Some(r),
                };
                changed = true;
            }
        }
        if let Some(run) = &self.slice.running {
            match run.rx.try_recv() {
                Ok(r) => {
                    self.slice.running = None;
                    match r {
                        Ok(s) => {
                            self.slice.layer = s.paths.pauses_after.first().copied().unwrap_or(0);
                            self.say(format!(
                                "sliced: {} layers, {} , {:.2} m of filament, in {:.1} s",
                                s.output.layers,
                                crate::slice::gcode::duration(s.output.time),
                                s.output.filament / 1000.0,
                                s.seconds
                            ));
                            self.slice.result = Some(s);
                            self.slice.error = None;
                        }
                        Err(e) => {
                            self.slice.error = Some(e.clone());
                            self.say_error(e);
                        }
                    }
                    changed = true;
                }
                Err(mpsc::TryRecvError::Empty) => changed = true, // progress moves
                Err(mpsc::TryRecvError::Disconnected) => {
                    self.slice.running = None;
                    self.say_error("slicing stopped unexpectedly");
                    changed = true;
                }
            }
        }
        changed
    }

    /// Wait (up to `timeout`) until the check of the current design and any
    /// running slice have finished. For tests and scripts.
    pub fn settle(&mut self, timeout: Duration) -> bool {
        let end = Instant::now() + timeout;
        loop {
            self.poll();
            let checked =
                self.checked.generation == self.generation && self.checked.report.is_some();
            if checked && self.slice.running.is_none() {
                return true;
            }
            if Instant::now() > end {
                return false;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    /// Ask for the current design's check. It starts once the keys have
    /// paused for [`CHECK_DELAY`], so a run of nudges is not slowed by
    /// checks of designs that are already gone.
    fn request_check(&mut self) {
        self.check_due = Some(Instant::now() + CHECK_DELAY);
    }

    fn send_check(&mut self) {
        self.check_due = None;
        let _ = self.worker.jobs.send(CheckJob {
            generation: self.generation,
            pattern: self.pattern.clone(),
            built: self.built.clone(),
        });
    }

    /// The check results for the current design, if they are in.
    pub fn report(&self) -> Option<&Result<Report, String>> {
        (self.checked.generation == self.generation)
            .then_some(self.checked.report.as_ref())
            .flatten()
    }

    /// Install a new pattern: validate it, rebuild the stages it
    /// reaches, write the recovery file and start its check. Returns the
    /// pattern it replaced.
    fn accept(&mut self, new: Pattern, sel: usize) -> Result<Pattern, String> {
        self.validate_new(&new)?;
        let r = design::rebuild(&self.pattern, &new, &self.built);
        self.install(new, sel, r)
    }

    fn validate_new(&self, new: &Pattern) -> Result<(), String> {
        match crate::pattern::validate::validate(new).first() {
            Some(p) => Err(describe(p, new)),
            None => Ok(()),
        }
    }

    /// Install `new` with its build (or say why its build failed).
    fn install(
        &mut self,
        new: Pattern,
        sel: usize,
        r: Result<(Arc<Built>, Stage), crate::error::Problem>,
    ) -> Result<Pattern, String> {
        let (built, stage) = r.map_err(|p| describe(&p, &new))?;
        // the relief's own checks, without building the mesh
        crate::relief::check_settings(&built.layout, &new.relief)
            .map_err(|p| describe(&p, &new))?;
        let old = std::mem::replace(&mut self.pattern, new);
        self.built = built;
        self.last_stage = stage;
        self.generation += 1;
        self.sel = sel.min(self.entries().len() - 1);
        self.field = self.field.min(self.fields().len().saturating_sub(1));
        self.write_recovery();
        self.request_check();
        Ok(old)
    }

    /// Build `new` on a thread, waiting for it up to [`App::build_wait`]:
    /// the build, or its receiver when it goes on in the background.
    #[allow(clippy::type_complexity)]
    fn build_bounded(
        &self,
        new: &Pattern,
    ) -> Result<
        Result<(Arc<Built>, Stage), crate::error::Problem>,
        mpsc::Receiver<Result<(Arc<Built>, Stage), crate::error::Problem>>,
    > {
        let Some(wait) = self.build_wait else {
            return Ok(design::rebuild(&self.pattern, new, &self.built));
        };
        let (tx, rx) = mpsc::channel();
        let (old, new, prev) = (self.pattern.clone(), new.clone(), self.built.clone());
        std::thread::spawn(move || {
            let _ = tx.send(design::rebuild(&old, &new, &prev));
        });
        if wait.is_zero() {
            return Err(rx);
        }
        match rx.recv_timeout(wait) {
            Ok(r) => Ok(r),
            Err(_) => Err(rx),
        }
    }

    /// The background build, if it is done: installed, or its error said
    /// (and a typed line it came from reopened). True when it ended.
    fn finish_pending(&mut self) -> bool {
        let Some(pb) = &self.pending else {
            return false;
        };
        let r = match pb.rx.try_recv() {
            Ok(r) => r,
            Err(mpsc::TryRecvError::Empty) => return false,
            Err(mpsc::TryRecvError::Disconnected) => Err(crate::error::Problem::new(
                Vec::new(),
                "the build stopped unexpectedly",
            )),
        };
        let Some(pb) = self.pending.take() else {
            return false;
        };
        let seconds = pb.started.elapsed().as_secs_f64();
        match self.install(pb.new, pb.sel, r) {
            Ok(old) => {
                self.push_undo(old, pb.from, &pb.what);
                self.say(format!("{} (built in {seconds:.1} s)", pb.what));
            }
            Err(e) => {
                self.say_error(e.clone());
                if let Some(Mode::Input { purpose, buf, .. }) = pb.retry {
                    self.mode = Mode::Input {
                        purpose,
                        buf,
                        error: Some(e),
                    };
                }
            }
        }
        true
    }

    /// Drop the edit whose build goes on in the background.
    pub fn cancel_pending(&mut self) {
        if let Some(pb) = self.pending.take() {
            self.say(format!("cancelled: {} (the design is as it was)", pb.what));
        }
    }

    fn push_undo(&mut self, old: Pattern, (sel, field): (usize, usize), what: &str) {
        self.undo.push(Snapshot {
            pattern: old,
            sel,
            field,
            what: what.to_string(),
        });
        self.redo.clear();
    }

    fn write_recovery(&mut self) {
        let Some(rp) = self.recovery.clone() else {
            return;
        };
        if !self.dirty() {
            recovery::remove(&rp);
        } else if let Err(e) = recovery::write(&rp, &self.pattern) {
            self.say_error(format!("cannot write the recovery file: {e}"));
        }
    }

    /// Try a new pattern and keep it undoably, or say why not. A build
    /// that outlasts [`App::build_wait`] goes on in the background (see
    /// [`App::pending`]); that counts as taken.
    fn commit(&mut self, new: Pattern, what: &str, sel: usize) -> bool {
        if new == self.pattern {
            return false;
        }
        let from = (self.sel, self.field);
        let r = self.validate_new(&new).map(|()| self.build_bounded(&new));
        match r {
            Ok(Ok(built)) => match self.install(new, sel, built) {
                Ok(old) => {
                    self.push_undo(old, from, what);
                    if !matches!(self.status, Some((_, Level::Error))) {
                        self.say(what.to_string());
                    }
                    true
                }
                Err(e) => {
                    self.say_error(e);
                    false
                }
            },
            Ok(Err(rx)) => {
                self.pending = Some(PendingBuild {
                    rx,
                    new,
                    sel,
                    from,
                    what: what.to_string(),
                    retry: matches!(self.mode, Mode::Input { .. }).then(|| self.mode.clone()),
                    started: Instant::now(),
                });
                self.say(format!(
                    "building: {what} (the last design stays on screen; Esc cancels)"
                ));
                true
            }
            Err(e) => {
                self.say_error(e);
                false
            }
        }
    }

    pub fn undo(&mut self) {
        self.step_history(true);
    }

    pub fn redo(&mut self) {
        self.step_history(false);
    }

    fn step_history(&mut self, back: bool) {
        let from = if back { &mut self.undo } else { &mut self.redo };
        let Some(snap) = from.pop() else {
            self.say(if back {
                "nothing to undo"
            } else {
                "nothing to redo"
            });
            return;
        };
        let (s, f) = (self.sel, self.field);
        let what = snap.what.clone();
        match self.accept(snap.pattern, snap.sel) {
            Ok(old) => {
                self.field = snap.field.min(self.fields().len().saturating_sub(1));
                let back_snap = Snapshot {
                    pattern: old,
                    sel: s,
                    field: f,
                    what: what.clone(),
                };
                if back {
                    self.redo.push(back_snap);
                    self.say(format!("undid: {what}"));
                } else {
                    self.undo.push(back_snap);
                    self.say(format!("redid: {what}"));
                }
            }
            Err(e) => self.say_error(e),
        }
    }

    // ---- actions ----------------------------------------------------

    /// The rule index at or after which a new rule goes.
    fn insert_at(&self) -> usize {
        match self.entry() {
            Entry::Primitive => 0,
            Entry::Rule(i) => i + 1,
            _ => self.pattern.rules.len(),
        }
    }

    /// Add a rule of Table 1 (by its index in [`r::RULE_NAMES`]) below the
    /// selected entry.
    pub fn add_rule(&mut self, which: usize) {
        let rule = new_rule(which, &self.pattern);
        let at = self.insert_at();
        let mut p = self.pattern.clone();
        let name = rule.name();
        p.rules.insert(at, rule);
        self.field = 0;
        self.commit(p, &format!("added rule {} ({name})", at + 1), at + 1);
    }

    pub fn delete_rule(&mut self) {
        let Entry::Rule(i) = self.entry() else {
            self.say_error(
                "only rules can be deleted (the primitive, tiling, relief and print stay)",
            );
            return;
        };
        let mut p = self.pattern.clone();
        let rule = p.rules.remove(i);
        // the next rule takes its place, or the one above when it was last
        let sel = self.sel.min(p.rules.len()).max(1.min(p.rules.len()));
        self.commit(p, &format!("deleted rule {} ({})", i + 1, rule.name()), sel);
    }

    pub fn duplicate_rule(&mut self) {
        let Entry::Rule(i) = self.entry() else {
            self.say_error("select a rule to duplicate");
            return;
        };
        let mut p = self.pattern.clone();
        let rule = p.rules[i].clone();
        let name = rule.name();
        p.rules.insert(i + 1, rule);
        self.commit(
            p,
            &format!("duplicated rule {} ({name})", i + 1),
            self.sel + 1,
        );
    }

    /// Move the selected rule up (`-1`) or down (`1`).
    pub fn move_rule(&mut self, d: i32) {
        let Entry::Rule(i) = self.entry() else {
            self.say_error("select a rule to move");
            return;
        };
        let j = i as i64 + d as i64;
        if j < 0 || j >= self.pattern.rules.len() as i64 {
            self.say("the rule is already at that end of the stack");
            return;
        }
        let j = j as usize;
        let mut p = self.pattern.clone();
        p.rules.swap(i, j);
        let name = p.rules[j].name();
        self.commit(p, &format!("moved rule {name} to {}", j + 1), j + 1);
    }

    pub fn toggle_rule(&mut self) {
        let Entry::Rule(i) = self.entry() else {
            self.say_error("only rules switch on and off");
            return;
        };
        let mut p = self.pattern.clone();
        let on = !p.rules[i].enabled();
        p.rules[i].set_enabled(on);
        let name = p.rules[i].name();
        let state = if on { "on" } else { "off" };
        self.commit(p, &format!("rule {} ({name}) {state}", i + 1), self.sel);
    }

    /// Change the selected field.
    pub fn change_field(&mut self, c: Change) -> Result<(), String> {
        let e = self.entry();
        let all = self.fields();
        let Some(f) = all.get(self.field).copied() else {
            return Err("this entry has no parameters".into());
        };
        let mut t = e.table(&self.pattern);
        fields::change(&mut t, &f, &all, &c)?;
        if f.path.ends_with("shape")
            && let Some(k) = fields::get(&t, f.path)
                .and_then(|v| v.as_str())
                .map(str::to_owned)
        {
            let prefix = f
                .path
                .strip_suffix("shape")
                .unwrap_or("")
                .trim_end_matches('.');
            fields::reshape(&mut t, prefix, &k);
        }
        let mut p = self.pattern.clone();
        e.store(&mut p, t)
            .map_err(|m| format!("{}: {m}", self.entry_title(e)))?;
        let shown = fields::current(&e.table(&p), &f)
            .map(|v| fields::show(&v))
            .unwrap_or("—".into());
        let what = format!("{}: {} = {shown}", self.entry_title(e), f.path);
        if p == self.pattern {
            return Ok(());
        }
        let sel = self.sel;
        if self.commit(p, &what, sel) {
            Ok(())
        } else {
            Err(self.status.clone().map(|s| s.0).unwrap_or_default())
        }
    }

    /// "rule 2 (repeat)", "primitive", "tiling" ...
    pub fn entry_title(&self, e: Entry) -> String {
        match e {
            Entry::Primitive => format!("primitive ({})", self.pattern.primitive.shape.name()),
            Entry::Rule(i) => format!("rule {} ({})", i + 1, self.pattern.rules[i].name()),
            Entry::Tiling => "tiling".into(),
            Entry::Relief => "relief".into(),
            Entry::Print => "print".into(),
        }
    }

    /// Save to the file (`Some` path saves as).
    pub fn save(&mut self, to: Option<PathBuf>) -> bool {
        let path = match to.or_else(|| self.path.clone()) {
            Some(p) => p,
            None => {
                self.mode = Mode::Input {
                    purpose: Purpose::SaveAs,
                    buf: "pattern.toml".into(),
                    error: None,
                };
                return false;
            }
        };
        // a pattern may replace a pattern, never a mesh or G-code
        let text =
            crate::output::guard(&path, &[], crate::output::Kind::Pattern, false).and_then(|()| {
                match &self.saved_text {
                    Some(t) => keep::save_text(t, &self.saved, &self.pattern),
                    None => to_toml(&self.pattern).map(keep::Saved::Kept),
                }
            });
        let mut note = String::new();
        let r = text.and_then(|t| {
            let t = match t {
                keep::Saved::Kept(t) => t,
                keep::Saved::Canonical(t, why) => {
                    // the file's comments stay in a copy beside it
                    if path.exists() {
                        match recovery::keep_copy(&path) {
                            Some(old) => {
                                note = format!(
                                    "; {why}: the file as it was, comments and all, is {}",
                                    old.display()
                                )
                            }
                            None => {
                                return Err(crate::error::Error::usage(
                                    path.display().to_string(),
                                    format!("{why}, and no copy of the file could be kept"),
                                    "save under another name (S)",
                                ));
                            }
                        }
                    }
                    t
                }
            };
            write_atomic(&path, t.as_bytes()).map(|()| t)
        });
        match r {
            Ok(text) => {
                if let Some(rp) = &self.recovery {
                    recovery::remove(rp);
                }
                if self.path.as_ref() != Some(&path) {
                    self.recovery = self
                        .recovery
                        .as_ref()
                        .map(|_| recovery::path_for(Some(&path)));
                    self.path = Some(path.clone());
                }
                self.saved = self.pattern.clone();
                self.saved_text = Some(text);
                self.say(format!("saved {}{note}", path.display()));
                true
            }
            Err(e) => {
                self.say_error(format!("not saved: {e}"));
                false
            }
        }
    }

    /// Start slicing the current design in the background.
    pub fn start_slice(&mut self) {
        if self.slice.running.is_some() {
            self.say("already slicing");
            return;
        }
        let done = Arc::new(AtomicUsize::new(0));
        let total = Arc::new(AtomicUsize::new(0));
        let (tx, rx) = mpsc::channel();
        let (pattern, built, generation) =
            (self.pattern.clone(), self.built.clone(), self.generation);
        let (d, t) = (done.clone(), total.clone());
        let file = self.file_name();
        std::thread::spawn(move || {
            let started = Instant::now();
            let r = slice_design(&pattern, &built, &file, &d, &t).map(
                |(output, paths, material, printer, width, fit)| Sliced {
                    width,
                    fit,
                    output,
                    bounds: paths.frame(),
                    paths,
                    material,
                    printer,
                    generation,
                    seconds: started.elapsed().as_secs_f64(),
                },
            );
            let _ = tx.send(r);
        });
        self.slice.running = Some(Running {
            done,
            total,
            started: Instant::now(),
            rx,
        });
        self.slice.error = None;
        self.say("slicing ...");
    }

    /// Write the sliced G-code.
    pub fn write_gcode(&mut self, path: &Path) -> bool {
        let Some(s) = &self.slice.result else {
            self.say_error("nothing sliced yet: press Enter to slice");
            return false;
        };
        let inputs: Vec<&Path> = self.path.as_deref().into_iter().collect();
        let r = crate::output::guard(path, &inputs, crate::output::Kind::Gcode, false)
            .and_then(|()| write_atomic(path, s.output.gcode.as_bytes()));
        match r {
            Ok(()) => {
                self.say(format!("wrote {}", path.display()));
                true
            }
            Err(e) => {
                self.say_error(format!("not written: {e}"));
                false
            }
        }
    }

    /// The G-code file name offered by default.
    pub fn gcode_name(&self) -> String {
        match &self.path {
            Some(p) => p.with_extension("gcode").display().to_string(),
            None => "pattern.gcode".into(),
        }
    }

    /// Cycle the print section's material or printer through the known
    /// profiles.
    pub fn cycle_profile(&mut self, printer: bool) {
        let prof = Profiles::cached();
        let names: Vec<String> = if printer {
            prof.printers
                .iter()
                .map(|x| x.profile.name.clone())
                .collect()
        } else {
            prof.materials
                .iter()
                .map(|x| x.profile.name.clone())
                .collect()
        };
        if names.is_empty() {
            return;
        }
        let mut p = self.pattern.clone();
        let slot = if printer {
            &mut p.print.printer
        } else {
            &mut p.print.material
        };
        let dflt = if printer {
            crate::profile::DEFAULT_PRINTER
        } else {
            crate::profile::DEFAULT_MATERIAL
        };
        let cur = slot.clone().unwrap_or_else(|| dflt.to_string());
        let i = names
            .iter()
            .position(|n| *n == cur)
            .map_or(0, |i| (i + 1) % names.len());
        *slot = Some(names[i].clone());
        let what = format!(
            "print: {} = {}",
            if printer { "printer" } else { "material" },
            names[i]
        );
        let sel = self.sel;
        self.commit(p, &what, sel);
    }

    /// Take a recovery file's pattern (true) or throw it away (false).
    pub fn resolve_recovery(&mut self, take: bool) {
        self.mode = Mode::Normal;
        let Some(p) = self.recovered.take() else {
            return;
        };
        if take {
            if self.commit(p, "recovered unsaved changes", 0) {
                self.say("recovered the unsaved changes (save with s)");
            }
        } else if let Some(rp) = &self.recovery {
            recovery::remove(rp);
            self.say("discarded the recovery file");
        }
    }

    /// Quit now, throwing away unsaved changes (and their recovery file).
    pub fn discard_and_quit(&mut self) {
        if let Some(rp) = &self.recovery {
            recovery::remove(rp);
        }
        self.quit = true;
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

/// A new rule of Table 1 with parameters that show at once what it does.
pub fn new_rule(which: usize, p: &Pattern) -> Rule {
    let target = p.primitive.label.clone();
    let size = p.primitive.size.unwrap_or(10.0);
    match which {
        0 => Rule::Replace(r::Replace {
            enabled: true,
            target,
            of_kind: None,
            with: Primitive::of(ShapeKind::Hexagon),
            scale: None,
            rotation: None,
        }),
        1 => Rule::Add(r::Add {
            enabled: true,
            target,
            of_kind: None,
            shape: Primitive {
                size: Some((size * 0.25).max(1.0)),
                ..Primitive::of(ShapeKind::Circle)
            },
            at: r::Anchor::Vertex,
            index: None,
            align: false,
        }),
        2 => Rule::Scale(r::Scale {
            enabled: true,
            target: None,
            of_kind: None,
            factor: Some(0.9),
            sx: None,
            sy: None,
            pivot: r::Pivot::Center,
        }),
        3 => Rule::Mirror(r::Mirror {
            enabled: true,
            target: None,
            of_kind: None,
            axis: Some(r::MirrorAxis::Y),
            line: None,
            keep: true,
            pivot: r::Pivot::Center,
        }),
        4 => Rule::Repeat(r::Repeat {
            enabled: true,
            target: None,
            of_kind: None,
            count: 4,
            offset: None,
            rotate: Some(15.0),
            scale: Some(0.9),
            pivot: r::Pivot::Center,
        }),
        5 => Rule::Rotate(r::Rotate {
            enabled: true,
            target: None,
            of_kind: None,
            angle: 15.0,
            pivot: r::Pivot::Center,
        }),
        6 => Rule::Skew(r::Skew {
            enabled: true,
            target: None,
            of_kind: None,
            hx: 0.2,
            hy: 0.0,
            pivot: r::Pivot::Center,
        }),
        7 => Rule::Screen(r::Screen {
            enabled: true,
            target: None,
            of_kind: None,
            region: r::Region {
                shape: r::RegionShape::Circle,
                origin: None,
                size: None,
                center: Some(p.primitive.center.unwrap_or([0.0, 0.0])),
                radius: Some(size * 0.5),
                vertices: None,
            },
            test: r::ScreenTest::Centroid,
            invert: false,
        }),
        _ => Rule::Bezier(r::Bezier {
            enabled: true,
            target,
            of_kind: None,
            mode: r::BezierMode::Bend,
            p0: None,
            p1: Some([0.33, 0.15]),
            p2: Some([0.67, -0.15]),
            p3: None,
            edges: None,
            label: None,
            stroke_width: None,
            join: None,
        }),
    }
}

/// What a slice in the editor gives: the G-code, the toolpaths drawn from
/// the plan, the material and printer names, the nominal width and the
/// fit of the layers above the fabric.
type Slice = (
    crate::slice::gcode::Output,
    Toolpaths,
    String,
    String,
    f64,
    crate::slice::report::Fit,
);

/// Relief, the slicing setup the command line uses (the pattern's print
/// section and its profiles), the plan, its G-code and its toolpaths.
fn slice_design(
    p: &Pattern,
    b: &Built,
    file: &str,
    done: &Arc<AtomicUsize>,
    total: &Arc<AtomicUsize>,
) -> Result<Slice, String> {
    let mesh = crate::relief::build(&b.layout, &p.relief).map_err(|e| describe(&e, p))?;
    let profiles = Profiles::discover().map_err(|e| e.to_string())?;
    let su = crate::slice::setup::setup(
        &profiles,
        Some(&p.print),
        &crate::slice::setup::Overrides::default(),
        file,
    )
    .map_err(|e| e.to_string())?;
    let tick = |k: usize, n: usize| {
        done.store(k, Ordering::Relaxed);
        total.store(n, Ordering::Relaxed);
    };
    let plan = crate::slice::plan::plan(&mesh, &su.settings, su.material, su.printer, &tick)
        .map_err(|e| describe(&e, p))?;
    let o = crate::slice::gcode::write(&plan, &su.settings, su.material, su.printer, file)
        .map_err(|e| describe(&e, p))?;
    let fit = crate::slice::report::above_fabric(&plan, &crate::slice::report::plan_fits(&plan));
    Ok((
        o,
        plan.toolpaths(),
        su.material.name.clone(),
        su.printer.name.clone(),
        su.settings.width,
        fit,
    ))
}
