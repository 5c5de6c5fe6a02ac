//! The editor's state besides the pattern: the focus and mode, the
//! preview's view, the check's, the metrics' and the slice's results, the
//! undo snapshots and the status's level.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use glam::DVec2;

use super::send;
use crate::check::Report;
use crate::error::Problem;
use crate::pattern::Pattern;
use crate::pipeline::Session;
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
    /// The printer host to send the written G-code to.
    Host,
}

/// The editor's modes; all but `Normal` take the keys first.
#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    Normal,
    Help,
    /// The metrics of the design: its texture and how much it stiffens
    /// the fabric ([`App::metrics`](super::App::metrics)).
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
    /// ([`App::neighbours`](super::App::neighbours)).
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
    pub(in crate::edit) kept: Option<Session>,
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
    pub(super) rx: mpsc::Receiver<SliceMsg>,
    /// Set to stop the slice (Esc): it ends after the batch of layers
    /// being laid, and its G-code file goes.
    pub(super) stop: Arc<AtomicBool>,
}

/// What a slice's thread sends: the slice as soon as its G-code is
/// planned and written, then the fill measure of its layers.
pub(in crate::edit) enum SliceMsg {
    Sliced(Result<Box<Sliced>, Problem>),
    Fit(crate::slice::report::Fit),
}

/// The slicing screen.
#[derive(Default)]
pub struct SliceState {
    pub running: Option<Running>,
    pub result: Option<Sliced>,
    /// The fill measure of the slice shown, while it is worked out.
    pub(in crate::edit) measuring: Option<mpsc::Receiver<SliceMsg>>,
    /// Why the last slice failed, drawn as [`describe`](super::describe) words it.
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
pub(super) struct Snapshot {
    pub(super) pattern: Pattern,
    pub(super) sel: usize,
    pub(super) field: usize,
    pub(super) what: String,
}

/// Severity of the status message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Info,
    Error,
}
