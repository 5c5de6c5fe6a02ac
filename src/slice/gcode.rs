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

use glam::{DVec2, DVec3};

use super::Settings;
use super::flow::Flow;
use super::plan::{Frame, Plan, plan};
use crate::error::Problem;
use crate::mesh::Mesh;
use crate::profile::{Material, Printer};

/// The most steps (paths) of a layer written as one part: a layer of a
/// garment panel (10⁵ paths) is written in parallel parts, a swatch's
/// layer (10³) whole.
const PART_STEPS: usize = 4096;

/// Safe travel height change speed, mm/s.
const Z_SPEED: f64 = 10.0;
/// How far the nozzle rises over the print at the end, mm ({end_z}).
const END_LIFT: f64 = 10.0;
/// Filament primed after a pause, mm (beyond undoing the retraction).
const PRIME: f64 = 3.0;
/// An absolute E is set to 0 again before a path once it is this far
/// (mm of filament), so that it keeps few digits.
const E_RESET: f64 = 10.0;

/// Decimals of E, mm of filament: a ten-thousandth of a millimetre is
/// a small part of an extruder's step (a geared extruder's 415 steps/mm
/// make 0.0024 mm each), and a fifth decimal would cost a byte on almost
/// every move.
const E_PLACES: usize = 4;

/// `e` rounded to [`E_PLACES`] decimals.
fn round_e(e: f64) -> f64 {
    let k = 10f64.powi(E_PLACES as i32);
    (e * k).round() / k
}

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

struct Writer<'a> {
    s: &'a Settings,
    m: &'a Material,
    p: &'a Printer,
    out: String,
    pos: DVec3,
    e: f64,
    retracted: bool,
    filament: f64,
    /// Keep the state, write no text (the first pass of
    /// [`write`]).
    dry: bool,
    /// A number that is not finite was to be written.
    bad: bool,
    /// The time estimate of the moves written (a layer's stretch of it).
    planner: Option<super::estimate::Planner>,
    /// The feed rate last set, mm/min as written (NaN where unknown, as
    /// after the printer's own G-code): F is modal, so a move at the same
    /// feed leaves it out.
    feed: f64,
}

/// The machine's state where a layer starts: where the head is, the E
/// count, whether the filament is retracted, the feed last set.
#[derive(Clone, Copy, Debug)]
struct State {
    pos: DVec3,
    e: f64,
    retracted: bool,
    feed: f64,
}

/// What a layer's text carries from one step to the next: the type last
/// marked and the object open.
#[derive(Clone, Copy, Debug, Default)]
struct Marks {
    role: Option<super::toolpath::Role>,
    open: Option<u32>,
}

impl State {
    /// At the origin, nothing extruded, the feed unknown.
    const START: State = State {
        pos: DVec3::ZERO,
        e: 0.0,
        retracted: false,
        feed: f64::NAN,
    };
}

/// Append `v` to `places` decimals as [`push_fixed`] does, without the
/// zeros that end its decimals (and without a point that would end it)
/// or the zero before the point: `12.5`, not `12.500`, and `.02`, not
/// `0.02` (as PrusaSlicer writes them; every firmware reads both). A
/// G-code file is mostly these numbers.
fn push_num(out: &mut String, v: f64, places: usize) {
    match Digits::of(v, places) {
        Some(d) => d.push_trimmed(out),
        None => {
            let from = out.len();
            let _ = write!(out, "{v:.places$}");
            trim_number(out, from);
        }
    }
}

/// The zeros that end the decimals of the number written from `from`
/// (and a point that would end it) and the zero before its point,
/// taken off.
fn trim_number(out: &mut String, from: usize) {
    if out[from..].contains('.') {
        let kept = out.trim_end_matches('0').trim_end_matches('.').len();
        out.truncate(kept);
    }
    let digits = from + usize::from(out[from..].starts_with('-'));
    if out[digits..].starts_with("0.") {
        out.remove(digits);
    }
}

/// Append `v` with `places` decimals (at most 6), as `{:.N}` would (but
/// never `-0.000`), without the float formatter: this is the G-code
/// writer's inner loop. Halves round away from zero.
fn push_fixed(out: &mut String, v: f64, places: usize) {
    match Digits::of(v, places) {
        Some(d) => d.push_fixed(out),
        None => {
            let places = places.min(6);
            let _ = write!(out, "{v:.places$}");
        }
    }
}

/// A number rounded to a few decimal places as a whole number of them:
/// what [`push_num`] and [`push_fixed`] write.
struct Digits {
    /// |v| in units of the last place, rounded (halves away from zero).
    units: u64,
    negative: bool,
    places: usize,
}

impl Digits {
    const POW: [u64; 7] = [1, 10, 100, 1_000, 10_000, 100_000, 1_000_000];

    /// None for a number that is not finite or too large for the
    /// units to hold exactly.
    fn of(v: f64, places: usize) -> Option<Digits> {
        let places = places.min(6);
        let scaled = v * Self::POW[places] as f64;
        if !scaled.is_finite() || scaled.abs() >= 9e15 {
            return None;
        }
        // (adding a half and truncating rounds as `round` does, but for a
        // value within a rounding of a half, without the library call)
        let units = (scaled.abs() + 0.5) as u64;
        Some(Digits {
            units,
            negative: scaled < 0.0 && units > 0,
            places,
        })
    }

    /// With `decimals` of the places kept (the fraction `frac` of them),
    /// and the whole part, unless it is a 0 before decimals and not
    /// `lead`.
    fn push(&self, out: &mut String, decimals: usize, mut frac: u64, lead: bool) {
        let mut buf = [b'0'; 32];
        let mut k = buf.len();
        for _ in 0..decimals {
            k -= 1;
            buf[k] = b'0' + (frac % 10) as u8;
            frac /= 10;
        }
        if decimals > 0 {
            k -= 1;
            buf[k] = b'.';
        }
        let mut whole = self.units / Self::POW[self.places];
        if whole > 0 || decimals == 0 || lead {
            loop {
                k -= 1;
                buf[k] = b'0' + (whole % 10) as u8;
                whole /= 10;
                if whole == 0 {
                    break;
                }
            }
        }
        if self.negative {
            k -= 1;
            buf[k] = b'-';
        }
        // (ASCII digits, a point and a sign)
        out.push_str(std::str::from_utf8(&buf[k..]).unwrap_or_default());
    }

    /// Every place: `0.020`.
    fn push_fixed(&self, out: &mut String) {
        self.push(out, self.places, self.units % Self::POW[self.places], true);
    }

    /// Without the zeros that end the decimals or lead them: `.02`.
    fn push_trimmed(&self, out: &mut String) {
        let mut frac = self.units % Self::POW[self.places];
        let mut decimals = self.places;
        while decimals > 0 && frac.is_multiple_of(10) {
            frac /= 10;
            decimals -= 1;
        }
        self.push(out, decimals, frac, false);
    }
}

impl<'a> Writer<'a> {
    /// A writer of text from `at`, planning the time when given a planner.
    fn new(
        s: &'a Settings,
        m: &'a Material,
        p: &'a Printer,
        at: State,
        planner: Option<super::estimate::Planner>,
    ) -> Writer<'a> {
        Writer {
            s,
            m,
            p,
            out: String::new(),
            pos: at.pos,
            e: at.e,
            retracted: at.retracted,
            filament: 0.0,
            dry: false,
            bad: false,
            planner,
            feed: at.feed,
        }
    }

    fn state(&self) -> State {
        State {
            pos: self.pos,
            e: self.e,
            retracted: self.retracted,
            feed: self.feed,
        }
    }

    /// An absolute E set to 0 again (`G92 E0`) where it is `from` mm or
    /// more (`f64::NEG_INFINITY`: whatever it is); a relative E needs
    /// none.
    fn zero_e(&mut self, from: f64) {
        if !self.s.relative_e && self.e >= from {
            self.line("G92 E0");
            self.e = 0.0;
        }
    }

    fn line(&mut self, s: &str) {
        if !self.dry {
            self.out.push_str(s);
            self.out.push('\n');
        }
    }

    /// `EXCLUDE_OBJECT_START` or `_END` (`what`) of the plan's object `k`.
    fn object_line(&mut self, what: &str, f: &Frame, k: u32) {
        if !self.dry {
            let _ = writeln!(
                self.out,
                "EXCLUDE_OBJECT_{what} NAME={}",
                f.objects[k as usize].name
            );
        }
    }

    /// A move of the head to `to` at `speed`, for the estimate.
    fn plan(&mut self, to: DVec3, speed: f64, e_ratio: f64) {
        if let Some(pl) = &mut self.planner {
            pl.line(self.pos, to, speed, e_ratio);
        }
    }

    /// The extruder alone moves `de` mm at `speed` (a retraction, a
    /// prime): the head stops, and the estimate's look-ahead ends here.
    fn extrude_only(&mut self, de: f64, speed: f64) {
        if let Some(pl) = &mut self.planner {
            pl.extrude_only(de, speed);
        }
    }

    /// ` F…` for `speed` (mm/s) where the feed changes.
    fn push_feed(&mut self, speed: f64) {
        let f = (speed * 60.0).round();
        if f != self.feed {
            if !self.dry {
                self.out.push_str(" F");
                push_fixed(&mut self.out, f, 0);
            }
            self.feed = f;
        }
    }

    /// Append ` E…` for `de` more filament to `out`, counting it. A
    /// relative E is the step between the totals before and after, each
    /// rounded to [`E_PLACES`], so that the rounding never adds up: the
    /// filament the firmware counts stays within half a last place of
    /// the total, however many moves there are.
    fn push_e(&mut self, out: &mut String, de: f64) {
        let before = self.e;
        self.e += de;
        self.bad |= !self.e.is_finite();
        if !self.dry {
            out.push('E');
            let v = if self.s.relative_e {
                round_e(self.e) - round_e(before)
            } else {
                self.e
            };
            push_num(out, v, E_PLACES);
        }
    }

    /// A move of the extruder alone, `de` mm at `speed` mm/s, with its
    /// comment: a retraction, its undoing, a prime.
    fn e_move(&mut self, de: f64, speed: f64, note: &str) {
        let f = speed * 60.0;
        let mut o = std::mem::take(&mut self.out);
        if !self.dry {
            o.push_str("G1 ");
        }
        self.push_e(&mut o, de);
        if !self.dry {
            o.push_str(" F");
            push_fixed(&mut o, f, 0);
            o.push_str(" ; ");
            o.push_str(note);
            o.push('\n');
        }
        self.out = o;
        self.feed = f.round();
        self.extrude_only(de.abs(), speed);
    }

    fn retract(&mut self) {
        if self.retracted || self.m.retract_length <= 0.0 {
            self.retracted = true;
            return;
        }
        self.e_move(-self.m.retract_length, self.m.retract_speed, "retract");
        self.retracted = true;
    }

    fn unretract(&mut self) {
        if !self.retracted {
            return;
        }
        self.retracted = false;
        if self.m.retract_length <= 0.0 {
            return;
        }
        self.e_move(self.m.retract_length, self.m.retract_speed, "unretract");
    }

    fn z_to(&mut self, z: f64) {
        self.bad |= !z.is_finite();
        if (z - self.pos.z).abs() > crate::geom::tol::SAME_MM {
            if !self.dry {
                self.out.push_str("G1 Z");
                push_num(&mut self.out, z, 3);
                self.out.push_str(" F");
                push_fixed(&mut self.out, Z_SPEED * 60.0, 0);
                self.out.push('\n');
            }
            self.feed = (Z_SPEED * 60.0).round();
            let to = DVec3::new(self.pos.x, self.pos.y, z);
            self.plan(to, Z_SPEED, 0.0);
            self.pos.z = z;
        }
    }

    fn xy_to(&mut self, q: DVec2, speed: f64) {
        let d = q.distance(self.pos.truncate());
        self.bad |= !(q.is_finite() && speed.is_finite());
        if d > crate::geom::tol::SAME_MM {
            if !self.dry {
                let o = &mut self.out;
                o.push_str("G0 X");
                push_num(o, q.x, 3);
                o.push_str(" Y");
                push_num(o, q.y, 3);
            }
            self.push_feed(speed);
            if !self.dry {
                self.out.push('\n');
            }
            self.plan(DVec3::new(q.x, q.y, self.pos.z), speed, 0.0);
            self.pos.x = q.x;
            self.pos.y = q.y;
        }
    }

    /// Travel to `q` on the current layer at height `z`, through the
    /// plan's points on the way (`offset` moves them onto the bed),
    /// retracted and hopped as the plan says. The nozzle never goes down
    /// before the XY move: after a pause it is high above the fabric and
    /// comes down only over the start.
    fn travel(&mut self, q: DVec2, z: f64, t: &super::plan::Travel, offset: DVec2) {
        let d = self.pos.truncate().distance(q);
        if d < crate::geom::tol::NO_LENGTH_MM {
            return;
        }
        if t.retract {
            self.retract();
        }
        if t.hop {
            let hop = (z + self.m.z_hop).min(self.p.max_height).max(self.pos.z);
            self.z_to(hop);
        }
        for w in &t.via {
            self.xy_to(*w + offset, self.m.travel_speed);
        }
        self.xy_to(q, self.m.travel_speed);
        if t.hop {
            self.z_to(z);
        }
    }

    /// One extrusion move (in the first pass only counted).
    fn extrude(&mut self, q: DVec2, e_per_mm: f64, speed: f64) {
        let d = q.distance(self.pos.truncate());
        self.bad |= !(q.is_finite() && e_per_mm.is_finite() && speed.is_finite());
        if d < crate::geom::tol::NO_LENGTH_MM {
            return;
        }
        self.extrusion_line("G1", q, None, d * e_per_mm, speed);
        self.plan(DVec3::new(q.x, q.y, self.pos.z), speed, e_per_mm);
        self.pos.x = q.x;
        self.pos.y = q.y;
    }

    /// The text of one extruding move `g` (`G1`, `G2`, `G3`) to `q`, with
    /// an arc's centre `ij` from the start, pushing `de`, counted.
    fn extrusion_line(&mut self, g: &str, q: DVec2, ij: Option<DVec2>, de: f64, speed: f64) {
        self.filament += de;
        let mut o = std::mem::take(&mut self.out);
        if !self.dry {
            o.push_str(g);
            o.push_str(" X");
            push_num(&mut o, q.x, 3);
            o.push_str(" Y");
            push_num(&mut o, q.y, 3);
            if let Some(c) = ij {
                o.push_str(" I");
                push_num(&mut o, c.x, 3);
                o.push_str(" J");
                push_num(&mut o, c.y, 3);
            }
            o.push(' ');
        }
        self.push_e(&mut o, de);
        self.out = o;
        self.push_feed(speed);
        if !self.dry {
            self.out.push('\n');
        }
    }

    /// One arc to `q` about `centre` (`G3` counter-clockwise, `G2` not),
    /// its E for its length along the circle. The estimate plans it as
    /// the firmware runs it: chords of [`ARC_SEGMENT`].
    fn extrude_arc(&mut self, q: DVec2, centre: DVec2, ccw: bool, e_per_mm: f64, speed: f64) {
        let from = self.pos.truncate();
        self.bad |= !(q.is_finite() && centre.is_finite() && e_per_mm.is_finite());
        let mv = super::arcs::Move::Arc {
            to: q,
            centre,
            ccw,
            width: 0.0,
        };
        let d = mv.length(from);
        if d < crate::geom::tol::NO_LENGTH_MM {
            return;
        }
        let g = if ccw { "G3" } else { "G2" };
        self.extrusion_line(g, q, Some(centre - from), d * e_per_mm, speed);
        let turn = super::arcs::sweep(from - centre, q - centre, ccw);
        let n = (d / ARC_SEGMENT).floor().max(1.0) as usize;
        let z = self.pos.z;
        for k in 1..=n {
            let p = if k == n {
                q
            } else {
                centre + DVec2::from_angle(turn * k as f64 / n as f64).rotate(from - centre)
            };
            self.plan(p.extend(z), speed, e_per_mm);
            self.pos.x = p.x;
            self.pos.y = p.y;
        }
    }
}

/// The chord firmware cuts an arc into, mm, for the estimate: Klipper's
/// `[gcode_arcs]` `resolution` as the README asks for it (Marlin's
/// `MIN_ARC_SEGMENT_MM` is about the same).
const ARC_SEGMENT: f64 = 0.1;

fn fill_template(t: &str, m: &Material, p: &Printer, end_z: f64) -> String {
    t.replace(
        "{first_layer_nozzle_temperature}",
        &format!("{}", m.first_layer_nozzle_temperature),
    )
    .replace("{nozzle_temperature}", &format!("{}", m.nozzle_temperature))
    .replace(
        "{first_layer_bed_temperature}",
        &format!("{}", m.first_layer_bed_temperature),
    )
    .replace("{bed_temperature}", &format!("{}", m.bed_temperature))
    .replace("{bed_x}", &format!("{}", p.bed[0]))
    .replace("{bed_y}", &format!("{}", p.bed[1]))
    .replace("{max_height}", &format!("{}", p.max_height))
    .replace("{park_x}", &format!("{}", p.park[0]))
    .replace("{park_y}", &format!("{}", p.park[1]))
    .replace("{end_z}", &format!("{:.3}", end_z))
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
    pub fn layers(&mut self, batch: &[super::plan::PlannedLayer]) -> std::io::Result<()> {
        use super::estimate::{Limits, Planner};
        use rayon::prelude::*;
        let (f, first) = (self.frame, self.next);
        // each layer cut into parts of up to PART_STEPS steps, and where
        // each part starts
        let mut parts = Vec::new();
        for (k, l) in batch.iter().enumerate() {
            let n = l.steps.len();
            let mut marks = Marks::default();
            let mut a = 0;
            loop {
                let b = (a + PART_STEPS).min(n);
                parts.push((k, a..b, self.w.state(), marks));
                self.w.layer_part(&f, first + k, l, a..b, &mut marks);
                if b == n {
                    break;
                }
                a = b;
            }
        }
        let (s, m, p) = (self.w.s, self.w.m, self.w.p);
        let lim = Limits::of(p);
        // a few parts for each thread at a time, so that only their text
        // is held before it is written
        let group = rayon::current_num_threads().max(1) * 4;
        for parts in parts.chunks(group) {
            let chunks: Vec<(String, bool, super::estimate::Stretch)> = parts
                .par_iter()
                .map(|(k, range, at, marks)| {
                    let mut lw = Writer::new(s, m, p, *at, Some(Planner::stretch(lim)));
                    lw.out.reserve(1 << 16);
                    let mut marks = *marks;
                    lw.layer_part(&f, first + k, &batch[*k], range.clone(), &mut marks);
                    let st = lw.planner.take().map(Planner::into_stretch);
                    (lw.out, lw.bad, st.unwrap_or_default())
                })
                .collect();
            for (text, b, st) in chunks {
                self.planner.join(st);
                self.out.write_all(text.as_bytes())?;
                self.bad |= b;
            }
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

impl Writer<'_> {
    /// A layer's start: its marks, the temperatures and fan where they
    /// change, and the move up to it.
    fn layer_start(&mut self, i: usize, layer: &super::plan::PlannedLayer) {
        let m = self.m;
        let z = layer.z;
        if !self.dry {
            // PrusaSlicer's mark and then Cura's: hosts take the print's
            // height from the highest `;BEFORE_LAYER_CHANGE` height, not
            // from the lift at the end
            let _ = writeln!(self.out, ";BEFORE_LAYER_CHANGE\n;{z:.3}");
            let _ = writeln!(self.out, ";LAYER:{i}");
            let _ = writeln!(self.out, ";Z:{z:.3}");
        }
        // an absolute E starts again from 0 on every layer, so that its
        // numbers stay short
        self.zero_e(f64::NEG_INFINITY);
        if i == 1 {
            if m.nozzle_temperature != m.first_layer_nozzle_temperature {
                self.line(&format!("M104 S{}", m.nozzle_temperature));
            }
            if m.bed_temperature != m.first_layer_bed_temperature {
                self.line(&format!("M140 S{}", m.bed_temperature));
            }
        }
        let fan = if i == 0 { m.first_layer_fan } else { m.fan };
        if i <= 1 {
            self.line(&format!("M106 S{:.0}", fan / 100.0 * 255.0));
        }
        // the layer's first move: up to z (never down onto the print)
        if z > self.pos.z {
            self.z_to(z);
        }
    }

    /// The steps `part` of layer `i`, from where `marks` left the last
    /// part: the layer's start with its first step, its end (and the
    /// pause after it, if there is one) with its last.
    fn layer_part(
        &mut self,
        f: &Frame,
        i: usize,
        layer: &super::plan::PlannedLayer,
        part: std::ops::Range<usize>,
        marks: &mut Marks,
    ) {
        let (m, p) = (self.m, self.p);
        let offset = f.offset;
        let z = layer.z;
        let (first, last) = (part.start == 0, part.end == layer.steps.len());
        if first {
            self.layer_start(i, layer);
        }
        let fil_area = filament_area(p);
        let (h, flow) = (layer.height, layer.flow);
        // E per mm for a bead `w` wide
        let e_per_mm = |w: f64| {
            Flow {
                width: w,
                height: h,
            }
            .area()
                / fil_area
                * flow
        };
        let Marks { mut role, mut open } = *marks;
        for step in &layer.steps[part] {
            let path = &step.path;
            if step.object != open {
                if let Some(k) = open {
                    self.object_line("END", f, k);
                }
                if let Some(k) = step.object {
                    self.object_line("START", f, k);
                    // a skipped object's last type is not the next one's
                    role = None;
                }
                open = step.object;
            }
            if role != Some(path.role) {
                if !self.dry {
                    let _ = writeln!(self.out, ";TYPE:{}", path.role.tag());
                }
                role = Some(path.role);
            }
            let speed = step.speed;
            let start = path.pts[0] + offset;
            // and again before it reaches ten millimetres, as PrusaSlicer
            // sets it again at every retraction: a layer of a garment
            // panel takes metres of filament
            self.zero_e(E_RESET);
            self.travel(start, z, &step.travel, offset);
            self.z_to(z);
            self.unretract();
            // each segment at the mean width of its ends, runs of them
            // on a circle as arcs where the printer takes them
            if self.s.arcs {
                let r = &self.s.resolution;
                for mv in super::arcs::fit(&path.pts, &path.widths, r.deviation, r.width) {
                    match mv {
                        super::arcs::Move::Line { to, width } => {
                            self.extrude(to + offset, e_per_mm(width), speed)
                        }
                        super::arcs::Move::Arc {
                            to,
                            centre,
                            ccw,
                            width,
                        } => self.extrude_arc(
                            to + offset,
                            centre + offset,
                            ccw,
                            e_per_mm(width),
                            speed,
                        ),
                    }
                }
            } else {
                for (k, q) in path.pts.iter().enumerate().skip(1) {
                    let width = (path.widths[k - 1] + path.widths[k]) * 0.5;
                    self.extrude(*q + offset, e_per_mm(width), speed);
                }
            }
        }
        *marks = Marks { role, open };
        if !last {
            return;
        }
        if let Some(k) = open {
            self.object_line("END", f, k);
        }
        if let Some(k) = f.pauses.iter().position(|x| x.after_layer == i) {
            let hz = f.pauses[k].height;
            if !self.dry {
                let _ = writeln!(
                    self.out,
                    ";PAUSE {} of {}: the adhesion layer is done at {hz} mm; lay the fabric ({} mm)",
                    k + 1,
                    f.pauses.len(),
                    f.pauses[k].fabric_offset
                );
            }
            self.retract();
            // lifted by pause_lift, but never past the build height
            let safe = (z + p.pause_lift).min(p.max_height).max(z);
            self.z_to(safe);
            self.xy_to(DVec2::from(p.park), m.travel_speed);
            // the firmware's idle timers must not turn the heaters off or
            // release the motors while the fabric goes down
            let keep = p.idle_timeout_line(p.pause_idle_timeout);
            self.line(&format!(
                "{keep} ; keep the heaters and motors on through the pause"
            ));
            if let Some(t) = m.standby_temperature {
                self.line(&format!("M104 S{t} ; standby while the fabric goes down"));
            }
            self.line("M117 Lay the fabric, then resume");
            let cmd = p.pause_command();
            if cmd == "M0" {
                self.line("M0 Lay the fabric and press to resume");
            } else {
                self.line(cmd);
            }
            self.line(";RESUME");
            // the printer's pause may move the head at its own feed
            self.feed = f64::NAN;
            if m.standby_temperature.is_some() {
                self.line(&format!("M109 S{} ; reheat and wait", m.nozzle_temperature));
            }
            self.line(&format!(
                "{} ; the idle timeout as it was",
                p.idle_timeout_line(p.idle_timeout())
            ));
            // prime at the park position, away from the fabric
            self.unretract();
            self.filament += PRIME;
            self.e_move(
                PRIME,
                m.retract_speed.min(5.0),
                "prime away from the fabric",
            );
            self.retract();
            // the next layer's first point: XY first at the safe height, then Z
            self.pos.z = safe;
        }
    }
}

/// "1 h 02 m 03 s".
pub fn duration(t: f64) -> String {
    let t = t.round() as u64;
    let (h, m, s) = (t / 3600, (t / 60) % 60, t % 60);
    if h > 0 {
        format!("{h} h {m:02} m {s:02} s")
    } else {
        format!("{m} m {s:02} s")
    }
}

/// A duration as PrusaSlicer writes it in its header ("4h 29m 3s"),
/// which printer hosts read.
fn duration_dhms(t: f64) -> String {
    let t = t.round() as u64;
    let (d, h, m, s) = (t / 86_400, (t / 3600) % 24, (t / 60) % 60, t % 60);
    let mut out = String::new();
    for (v, unit) in [(d, "d"), (h, "h"), (m, "m")] {
        if v > 0 || !out.is_empty() {
            let _ = write!(out, "{v}{unit} ");
        }
    }
    let _ = write!(out, "{s}s");
    out
}

/// The filament's cross-section, mm².
fn filament_area(p: &Printer) -> f64 {
    super::flow::filament_area(p.filament_diameter)
}

/// The volume, cm³, of `mm` of filament.
fn filament_cm3(mm: f64, p: &Printer) -> f64 {
    mm * filament_area(p) / 1000.0
}

/// The header's start: what made the file and when, in the line
/// PrusaSlicer writes (printer hosts such as Moonraker name the slicer
/// and its version from it), the pattern's file name (not its folder:
/// the file goes to a shared host) on a line of its own, and the
/// pictures. The totals follow ([`reserved_totals`]), then the rest
/// ([`header_rest`]): the main settings under the names PrusaSlicer and
/// Cura give them, so printer hosts and screens find them without
/// knowing tessera.
fn header_top(f: &Frame, title: &str, at: u64) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "; generated by tessera {} on {}",
        env!("CARGO_PKG_VERSION"),
        utc_stamp(at)
    );
    let name = std::path::Path::new(title)
        .file_name()
        .map_or_else(|| title.into(), |n| n.to_string_lossy());
    let _ = writeln!(h, "; pattern: {name}");
    for (w, ht, png) in f.thumbnails {
        h.push_str(&crate::render::thumbnail::block(png, *w, *ht));
    }
    h
}

/// When the file is made, seconds since 1970 (UTC): `SOURCE_DATE_EPOCH`
/// when it is set, so that the same inputs give the same bytes
/// (reproducible-builds.org's convention), else the clock.
pub fn made_at() -> std::io::Result<u64> {
    match std::env::var("SOURCE_DATE_EPOCH") {
        Ok(v) => v.trim().parse::<u64>().map_err(|_| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("SOURCE_DATE_EPOCH is {v:?}, not a whole number of seconds since 1970"),
            )
        }),
        Err(_) => Ok(std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs())),
    }
}

/// `2026-12-17 at 23:50:01 UTC` for `t` seconds since 1970, as
/// PrusaSlicer stamps its files (the civil calendar from the day count,
/// after Howard Hinnant's `civil_from_days`).
fn utc_stamp(t: u64) -> String {
    let (days, secs) = ((t / 86_400) as i64, t % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} at {:02}:{:02}:{:02} UTC",
        secs / 3600,
        secs / 60 % 60,
        secs % 60
    )
}

/// The totals as printer hosts and screens read them: the time, the
/// filament.
fn totals(o: &Output, p: &Printer) -> String {
    let mut h = String::new();
    let volume = filament_cm3(o.filament, p);
    let _ = writeln!(
        h,
        "; estimated printing time (normal mode) = {}",
        duration_dhms(o.time)
    );
    let _ = writeln!(h, "; estimated printing time (s) = {:.0}", o.time);
    let _ = writeln!(h, ";TIME:{:.0}", o.time);
    let _ = writeln!(h, "; filament used [mm] = {:.1}", o.filament);
    let _ = writeln!(h, "; filament used [cm3] = {volume:.2}");
    let _ = writeln!(h, "; filament used [g] = {:.2}", o.mass);
    let _ = writeln!(h, "; total filament used [g] = {:.2}", o.mass);
    let _ = writeln!(h, ";Filament used: {:.5}m", o.filament / 1000.0);
    h
}

/// The most the totals can be: 10⁹ s (32 years), 10⁹ mm of filament.
const MOST: f64 = 999_999_999.0;

/// The header's region for the totals: [`totals`] (of `o`; before they
/// are known, of nothing) followed by a comment of spaces, so that the
/// region is as long as the totals can ever be, and they can be
/// written into it in place.
fn reserved_totals(o: Option<&Output>, p: &Printer) -> String {
    let most = Output {
        parts: Vec::new(),
        layers: 0,
        pauses: Vec::new(),
        time: MOST,
        filament: MOST,
        mass: MOST,
        offset: DVec2::ZERO,
    };
    let size = totals(&most, p).len() + 2;
    let none = Output {
        time: 0.0,
        filament: 0.0,
        mass: 0.0,
        ..most
    };
    let mut t = totals(o.unwrap_or(&none), p);
    // (a total past the most is not one a printer would start)
    if t.len() + 2 > size {
        t = totals(&none, p);
    }
    t.push(';');
    while t.len() < size - 1 {
        t.push(' ');
    }
    t.push('\n');
    t
}

/// The print's main numbers under PrusaSlicer's names, in the header
/// and again in the footer, where Moonraker reads a PrusaSlicer-style
/// file's settings (its last megabyte): the layers, the nozzle, the
/// filament and its temperatures, as whole degrees.
fn summary(f: &Frame, s: &Settings, m: &Material, p: &Printer) -> String {
    let mut h = String::new();
    let _ = writeln!(h, "; total layers count = {}", f.layers);
    let _ = writeln!(h, "; layer_height = {}", s.layer_height);
    let _ = writeln!(h, "; first_layer_height = {}", s.first_layer_height);
    let _ = writeln!(h, "; max_layer_z = {:.3}", f.top);
    let _ = writeln!(h, "; nozzle_diameter = {}", p.nozzle_diameter);
    let _ = writeln!(h, "; filament_type = {}", m.name.to_uppercase());
    let _ = writeln!(h, "; temperature = {:.0}", m.nozzle_temperature);
    let _ = writeln!(h, "; bed_temperature = {:.0}", m.bed_temperature);
    let _ = writeln!(
        h,
        "; first_layer_temperature = {}",
        m.first_layer_nozzle_temperature
    );
    let _ = writeln!(
        h,
        "; first_layer_bed_temperature = {}",
        m.first_layer_bed_temperature
    );
    h
}

/// The header after the totals: the layers, the main settings under the
/// names PrusaSlicer and Cura give them, and every setting.
fn header_rest(f: &Frame, s: &Settings, m: &Material, p: &Printer) -> String {
    let mut h = String::new();
    let _ = writeln!(h, ";LAYER_COUNT:{}", f.layers);
    h.push_str(&summary(f, s, m, p));
    for x in f.pauses {
        let _ = writeln!(
            h,
            "; pause after layer {} (adhesion/pause height {} mm)",
            x.after_layer, x.height
        );
    }
    let _ = writeln!(
        h,
        "; model offset on the bed = {:.3}, {:.3}",
        f.offset.x, f.offset.y
    );
    let _ = writeln!(h, "; --- settings ---");
    if let Ok(t) = toml::to_string(s) {
        for l in t.lines() {
            let _ = writeln!(h, "; {l}");
        }
    }
    let _ = writeln!(h, "; --- material ---");
    if let Ok(t) = toml::to_string(m) {
        for l in t.lines() {
            let _ = writeln!(h, "; {l}");
        }
    }
    let _ = writeln!(h, "; --- printer ---");
    if let Ok(t) = toml::to_string(&PrinterHeader(p)) {
        for l in t.lines() {
            let _ = writeln!(h, "; {l}");
        }
    }
    h
}

/// The printer without its multi-line templates, for the header.
struct PrinterHeader<'a>(&'a Printer);

impl serde::Serialize for PrinterHeader<'_> {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let p = self.0;
        let mut st = ser.serialize_struct("printer", 9)?;
        st.serialize_field("name", &p.name)?;
        st.serialize_field("flavour", &p.flavour)?;
        st.serialize_field("pause_command", p.pause_command())?;
        st.serialize_field("bed", &p.bed)?;
        st.serialize_field("max_height", &p.max_height)?;
        st.serialize_field("nozzle_diameter", &p.nozzle_diameter)?;
        st.serialize_field("filament_diameter", &p.filament_diameter)?;
        st.serialize_field("park", &p.park)?;
        st.serialize_field("pause_lift", &p.pause_lift)?;
        st.end()
    }
}

#[cfg(test)]
mod tests {
    use super::{push_fixed, push_num, trim_number};

    #[test]
    fn numbers_are_written_without_the_zeros_that_end_or_lead_them() {
        for (v, want) in [
            (12.5, "12.5"),
            (12.0, "12"),
            (0.0001, "0"),
            (-0.0001, "0"),
            (-2.25, "-2.25"),
            (100.0, "100"),
            (0.02345, ".023"),
            (-0.5, "-.5"),
            (0.9996, "1"),
            (10.02, "10.02"),
        ] {
            let mut s = String::from("X");
            push_num(&mut s, v, 3);
            assert_eq!(s, format!("X{want}"), "{v}");
        }
    }

    #[test]
    fn a_trimmed_number_is_the_fixed_one_with_its_end_and_lead_zeros_taken_off() {
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        for k in 0..20_000 {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            let v = ((rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi(k % 9 - 2);
            for places in [0, 1, 3, 5, 6] {
                let (mut fixed, mut trimmed) = (String::from("G1 X"), String::from("G1 X"));
                push_fixed(&mut fixed, v, places);
                trim_number(&mut fixed, 4);
                push_num(&mut trimmed, v, places);
                assert_eq!(trimmed, fixed, "{v} to {places} places");
            }
        }
    }

    #[test]
    fn fixed_point_numbers_read_as_the_float_formatter_writes_them() {
        let mut rng = 0x2545_f491_4f6c_dd1du64;
        for k in 0..20_000 {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            let v = ((rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi(k % 7);
            for places in [0, 3, 5] {
                let mut mine = String::new();
                push_fixed(&mut mine, v, places);
                let theirs = format!("{v:.places$}");
                // the same number to the last place (half-way cases may
                // round the other way), and never "-0"
                let (a, b): (f64, f64) = (mine.parse().unwrap(), theirs.parse().unwrap());
                assert!(
                    (a - b).abs() <= 1.01 * 10f64.powi(-(places as i32)),
                    "{v}: {mine} vs {theirs}"
                );
                assert_eq!(mine.matches('.').count(), usize::from(places > 0));
                assert_eq!(mine.split('.').nth(1).map_or(0, str::len), places, "{mine}");
                assert!(
                    !mine
                        .trim_start_matches('-')
                        .chars()
                        .all(|c| c == '0' || c == '.')
                        || !mine.starts_with('-'),
                    "{mine}"
                );
            }
        }
        let mut s = String::new();
        push_fixed(&mut s, -0.0001, 3);
        assert_eq!(s, "0.000");
        s.clear();
        push_fixed(&mut s, 0.02, 3);
        assert_eq!(s, "0.020");
        s.clear();
        push_fixed(&mut s, 123.4567, 3);
        assert_eq!(s, "123.457");
        s.clear();
        push_fixed(&mut s, -2.5, 0);
        assert_eq!(s, "-3");
    }
}
