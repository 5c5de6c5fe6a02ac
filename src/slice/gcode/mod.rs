//! G-code: paths in order, travels, extrusion amounts, the textile pauses
//! and the estimates.
//!
//! - Extrusion: a bead of height h and width w has the cross-section of
//!   Slic3r's rounded rectangle, h·(w − h·(1 − π/4)); E per mm of path is
//!   that over the filament's cross-section, times the flow multiplier.
//! - Travel: as the plan says ([`super::plan::Travel`]): inside an island
//!   straight or around inside it, retracted when it leaves the island,
//!   hopped only where it would cross printed beads.
//! - Pauses (section 2.5 of the paper): after the last layer at or below
//!   each pause height, finish, retract, lift by the printer's
//!   `pause_lift`, park at its `park` X/Y, drop the nozzle to the
//!   material's standby temperature if it has one (the bed stays hot),
//!   show a message and send the flavour's pause command. On resume:
//!   reheat and wait, prime at the park position (away from the fabric),
//!   retract, move XY to the next start at the safe height and only then
//!   lower Z to the next layer plus the fabric thickness. Every layer
//!   after a pause is raised by the fabric thickness, and the first layer
//!   on the fabric prints at the material's fabric speed and flow.
//! - Estimates: every move as a trapezoid from rest to rest at the
//!   printer's acceleration; filament length and mass from E.

use std::fmt::Write as _;

use glam::DVec2;

use super::Settings;
use super::plan::{Frame, Plan, plan};
use crate::error::Problem;
use crate::mesh::Mesh;
use crate::profile::{Material, Printer};

mod header;
mod layer;
mod number;
mod writer;

pub use header::{duration, made_at};
use header::{
    filament_cm3, fill_template, header_rest, header_top, reserved_totals, summary, totals,
};
use layer::Marks;
use writer::{State, Writer};

/// The most steps (paths) of a layer written as one part: a layer of a
/// garment panel (10⁵ paths) is written in parallel parts, a swatch's
/// layer (10³) whole.
const PART_STEPS: usize = 4096;
/// How far the nozzle rises over the print at the end, mm ({end_z}).
const END_LIFT: f64 = 10.0;

/// What was made, with the numbers for the header and the terminal.
#[derive(Clone, Debug)]
pub struct Output {
    /// The G-code text in pieces, in order: the header, then each layer's
    /// text as it was written in parallel, then the end ([`Output::gcode`]
    /// joins them; a file is written from the pieces).
    pub parts: Vec<String>,
    pub layers: usize,
    /// (layer index after which the print pauses, pause height asked for).
    pub pauses: Vec<(usize, f64)>,
    /// Seconds.
    pub time: f64,
    /// mm of filament and grams.
    pub filament: f64,
    pub mass: f64,
    /// Where the model was moved to sit centred on the bed, mm.
    pub offset: DVec2,
}
/// Slice `mesh` and write G-code: [`plan`] then [`write()`]. `tick(done,
/// total)` reports layers.
pub fn slice(
    mesh: &Mesh,
    s: &Settings,
    m: &Material,
    p: &Printer,
    title: &str,
    tick: &(dyn Fn(usize, usize) + Sync),
) -> Result<Output, Problem> {
    let plan = plan(mesh, s, m, p, tick)?;
    write(&plan, s, m, p, title)
}

/// The G-code of a plan, with its estimates, held in memory: the
/// [`Stream`] written into a buffer.
pub fn write(
    plan: &Plan,
    s: &Settings,
    m: &Material,
    p: &Printer,
    title: &str,
) -> Result<Output, Problem> {
    let mut st = Stream::start(
        plan.frame(),
        s,
        m,
        p,
        title,
        std::io::Cursor::new(Vec::new()),
    )
    .map_err(io_problem)?;
    st.layers(&plan.layers).map_err(io_problem)?;
    let (out, buf) = st.finish().map_err(|e| match e {
        Failure::Io(e) => io_problem(e),
        Failure::Problem(p) => p,
        // (nothing asks a plan written whole to stop)
        Failure::Stopped => io_problem(std::io::Error::other("stopped")),
    })?;
    // (the writer writes only text)
    let text = String::from_utf8(buf.into_inner()).unwrap_or_default();
    Ok(Output {
        parts: vec![text],
        ..out
    })
}

/// About as many bytes as the text of `steps` takes, a little more for
/// most: an extrusion is about 29 bytes, a step's travel, marks and
/// retractions about 100. (A part's text grown by doubling was copied
/// as many times, and held twice at its last.)
fn text_room(steps: &[super::plan::Step]) -> usize {
    steps.iter().map(|st| st.path.pts.len() * 32 + 128).sum()
}

/// An I/O error where there is no file (a buffer cannot fail).
fn io_problem(e: std::io::Error) -> Problem {
    Problem::new(
        vec![crate::error::Key::Field("print".into())],
        format!("the G-code could not be written: {e}"),
    )
}

/// Why a [`Stream`] did not finish.
#[derive(Debug)]
pub enum Failure {
    /// Writing failed.
    Io(std::io::Error),
    /// The settings gave a number that is not one (the text written so
    /// far must not be kept).
    Problem(Problem),
    /// Stopped when asked ([`Stream::planned`]): the text is not whole.
    Stopped,
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Failure::Io(e)
    }
}

/// G-code written as the layers come, a batch at a time, so that no more
/// than a batch of layers' text is ever held: the header first, with the
/// totals (time, filament) in a region reserved for them and rewritten
/// in place at the end, when they are known; each batch's layers written
/// in parallel from the machine's state where each starts (a first pass
/// over the batch keeps only that state) and joined in order; then the
/// end, and a footer with the totals again, where printer hosts that
/// read PrusaSlicer's files look for them (Moonraker reads the last
/// megabyte). The time is planned beside the text, a layer at a time,
/// and the layers' plans are joined as the firmware's look-ahead would
/// run across them.
pub struct Stream<'a, W: std::io::Write + std::io::Seek> {
    frame: Frame<'a>,
    /// The first pass's writer: it keeps the machine's state from layer
    /// to layer and writes no text but the start and the end.
    w: Writer<'a>,
    planner: super::estimate::Planner,
    out: W,
    /// Where the reserved totals start, bytes into the text.
    totals_at: u64,
    /// The next layer's index.
    next: usize,
    bad: bool,
}

impl<'a, W: std::io::Write + std::io::Seek> Stream<'a, W> {
    /// The header and the start of the print, written to `out`.
    pub fn start(
        frame: Frame<'a>,
        s: &'a Settings,
        m: &'a Material,
        p: &'a Printer,
        title: &str,
        mut out: W,
    ) -> std::io::Result<Self> {
        use super::estimate::{Limits, Planner};
        let top = header_top(&frame, title, made_at()?);
        out.write_all(top.as_bytes())?;
        let totals_at = top.len() as u64;
        out.write_all(reserved_totals(None, p).as_bytes())?;
        out.write_all(header_rest(&frame, s, m, p).as_bytes())?;
        let mut w = Writer::new(s, m, p, State::START, None);
        // the objects a host may skip, before anything prints
        for o in frame.objects {
            let c = o.centre + frame.offset;
            let mut line = format!(
                "EXCLUDE_OBJECT_DEFINE NAME={} CENTER={:.3},{:.3} POLYGON=[",
                o.name, c.x, c.y
            );
            for (k, q) in o.outline.iter().enumerate() {
                let q = *q + frame.offset;
                let _ = write!(
                    line,
                    "{}[{:.3},{:.3}]",
                    if k > 0 { "," } else { "" },
                    q.x,
                    q.y
                );
            }
            line.push(']');
            w.line(&line);
        }
        w.line(fill_template(&p.start_gcode, m, p, 0.0).trim_end());
        w.line("G21 ; millimetres");
        w.line("G90 ; absolute XYZ");
        w.line(if s.relative_e {
            "M83 ; relative E"
        } else {
            "M82 ; absolute E"
        });
        w.line("G92 E0");
        out.write_all(std::mem::take(&mut w.out).as_bytes())?;
        w.dry = true;
        Ok(Stream {
            frame,
            w,
            planner: Planner::new(Limits::of(p)),
            out,
            totals_at,
            next: 0,
            bad: false,
        })
    }

    /// The next layers, in order: their text, written.
    ///
    /// Each layer is cut into parts of up to `PART_STEPS` steps. A first
    /// pass, which keeps the machine's state and writes nothing, finds
    /// where each part starts; the parts are then written in parallel
    /// from there, a few for each thread at a time, so that only their
    /// text is held before it is written, while the first pass goes on
    /// through the next few.
    pub fn layers(&mut self, batch: &[super::plan::PlannedLayer]) -> std::io::Result<()> {
        use super::estimate::{Limits, Planner};
        use rayon::prelude::*;
        let (f, first) = (self.frame, self.next);
        // each layer's parts, as (layer in the batch, its steps)
        let mut parts = Vec::new();
        for (k, l) in batch.iter().enumerate() {
            let n = l.steps.len();
            let mut a = 0;
            loop {
                let b = (a + PART_STEPS).min(n);
                parts.push((k, a..b));
                if b == n {
                    break;
                }
                a = b;
            }
        }
        let (s, m, p) = (self.w.s, self.w.m, self.w.p);
        let lim = Limits::of(p);
        let group = rayon::current_num_threads().max(1) * 4;
        // the first pass over some parts: where each starts
        let mut marks = Marks::default();
        let mut dry = |w: &mut Writer<'a>, parts: &[(usize, std::ops::Range<usize>)]| {
            let mut at = Vec::with_capacity(parts.len());
            for (k, range) in parts {
                if range.start == 0 {
                    marks = Marks::default();
                }
                at.push((w.state(), marks));
                w.layer_part(&f, first + k, &batch[*k], range.clone(), &mut marks);
            }
            at
        };
        let windows: Vec<_> = parts.chunks(group).collect();
        let mut at = windows
            .first()
            .map(|w| dry(&mut self.w, w))
            .unwrap_or_default();
        for (j, window) in windows.iter().enumerate() {
            let w = &mut self.w;
            let (chunks, next) = rayon::join(
                || -> Vec<(String, bool, super::estimate::Stretch)> {
                    window
                        .par_iter()
                        .zip(at.par_iter())
                        .map(|((k, range), (from, marks))| {
                            let mut lw = Writer::new(s, m, p, *from, Some(Planner::stretch(lim)));
                            lw.out.reserve(text_room(&batch[*k].steps[range.clone()]));
                            let mut marks = *marks;
                            lw.layer_part(&f, first + k, &batch[*k], range.clone(), &mut marks);
                            let st = lw.planner.take().map(Planner::into_stretch);
                            (lw.out, lw.bad, st.unwrap_or_default())
                        })
                        .collect()
                },
                || windows.get(j + 1).map(|nw| dry(w, nw)).unwrap_or_default(),
            );
            for (text, b, st) in chunks {
                self.planner.join(st);
                self.out.write_all(text.as_bytes())?;
                self.bad |= b;
            }
            at = next;
        }
        self.next += batch.len();
        Ok(())
    }

    /// Every layer `planning` lays, written as it comes: each batch is
    /// written (and handed to `each`) while the next is laid, then let
    /// go, unless `keep` asks for the layers, which are then returned in
    /// order. Without `keep`, neither the plan nor its text is ever held
    /// whole. `tick` counts the planning's shells and layers. Once `each`
    /// says no more (false), the batch being laid is the last, and the
    /// writing ends as [`Failure::Stopped`].
    pub fn planned(
        &mut self,
        planning: &mut super::plan::Planning,
        tick: &(dyn Fn(usize, usize) + Sync),
        keep: bool,
        mut each: impl FnMut(&[super::plan::PlannedLayer]) -> bool + Send,
    ) -> Result<Vec<super::plan::PlannedLayer>, Failure>
    where
        W: Send,
    {
        let mut kept = Vec::new();
        let mut next = planning.next_batch(tick);
        while let Some(batch) = next {
            let ((written, go_on, batch), laid) = rayon::join(
                || {
                    let (written, go_on) = rayon::join(|| self.layers(&batch), || each(&batch));
                    // (a batch not kept is let go here, beside the laying
                    // of the next)
                    (written, go_on, keep.then_some(batch))
                },
                || planning.next_batch(tick),
            );
            written?;
            if !go_on {
                return Err(Failure::Stopped);
            }
            kept.extend(batch.into_iter().flatten());
            next = laid;
        }
        Ok(kept)
    }

    /// The end of the print and the footer; the totals written into the
    /// header's reserved region. Returns the numbers and the sink.
    pub fn finish(mut self) -> Result<(Output, W), Failure> {
        use std::io::SeekFrom;
        let time = std::mem::replace(
            &mut self.planner,
            super::estimate::Planner::new(super::estimate::Limits::of(self.w.p)),
        )
        .finish();
        let w = &mut self.w;
        // the last line of defence: no G-code with a number that is not one
        if self.bad || w.bad || !(time.is_finite() && w.filament.is_finite()) {
            return Err(Failure::Problem(
                Problem::new(
                    vec![crate::error::Key::Field("print".into())],
                    "the settings and profiles give a move or an amount that is not a finite number",
                )
                .help("check the material and printer profiles for zero, negative or non-numeric values"),
            ));
        }
        let (m, p) = (w.m, w.p);
        w.dry = false;
        w.retract();
        let top = self.frame.top;
        let end_z = (top + END_LIFT).min(p.max_height).max(top);
        w.line(fill_template(&p.end_gcode, m, p, end_z).trim_end());
        let mass = filament_cm3(w.filament, p) * m.density;
        let out = Output {
            parts: Vec::new(),
            layers: self.frame.layers,
            pauses: self
                .frame
                .pauses
                .iter()
                .map(|x| (x.after_layer, x.height))
                .collect(),
            time,
            filament: w.filament,
            mass,
            offset: self.frame.offset,
        };
        let totals = totals(&out, p);
        w.out.push_str(&totals);
        w.out.push_str(&summary(&self.frame, w.s, m, p));
        self.out.write_all(w.out.as_bytes())?;
        self.out.seek(SeekFrom::Start(self.totals_at))?;
        self.out
            .write_all(reserved_totals(Some(&out), p).as_bytes())?;
        self.out.seek(SeekFrom::End(0))?;
        self.out.flush()?;
        Ok((out, self.out))
    }
}

impl Output {
    /// The whole G-code text.
    pub fn gcode(&self) -> String {
        self.parts.concat()
    }

    /// The text's pieces as bytes, in order.
    pub fn bytes(&self) -> Vec<&[u8]> {
        self.parts.iter().map(|p| p.as_bytes()).collect()
    }
}
