//! The writer of moves: each move's text, its E and feed, and its time
//! planned beside it.

use std::fmt::Write as _;

use glam::{DVec2, DVec3};

use super::number::{push_fixed, push_num, round};
use crate::profile::{Material, Printer};
use crate::slice::Settings;
use crate::slice::plan::Frame;

/// Safe travel height change speed, mm/s.
pub(super) const Z_SPEED: f64 = 10.0;

/// Decimals of E, mm of filament: a ten-thousandth of a millimetre is
/// a small part of an extruder's step (a geared extruder's 415 steps/mm
/// make 0.0024 mm each), and a fifth decimal would cost a byte on almost
/// every move.
pub(super) const E_PLACES: usize = 4;

/// `e` rounded to [`E_PLACES`] decimals.
pub(super) fn round_e(e: f64) -> f64 {
    let k = 10f64.powi(E_PLACES as i32);
    round(e * k) / k
}
/// Writes moves as G-code text from a machine state, keeping the state
/// (position, E, retraction, feed) and, when given one, the time planned.
pub(super) struct Writer<'a> {
    pub(super) s: &'a Settings,
    pub(super) m: &'a Material,
    pub(super) p: &'a Printer,
    pub(super) out: String,
    pub(super) pos: DVec3,
    pub(super) e: f64,
    pub(super) retracted: bool,
    pub(super) filament: f64,
    /// Keep the state, write no text (the first pass of
    /// [`write`]).
    pub(super) dry: bool,
    /// A number that is not finite was to be written.
    pub(super) bad: bool,
    /// The time estimate of the moves written (a layer's stretch of it).
    pub(super) planner: Option<crate::slice::estimate::Planner>,
    /// The feed rate last set, mm/min as written (NaN where unknown, as
    /// after the printer's own G-code): F is modal, so a move at the same
    /// feed leaves it out.
    pub(super) feed: f64,
    /// The last speed (mm/s) given to [`Writer::push_feed`] and its feed:
    /// most moves keep their speed.
    speed_feed: (f64, f64),
    /// The last E total rounded by [`Writer::push_e`], and its rounding:
    /// each move's total before is the last one's after.
    e_rounded: (f64, f64),
}

/// The machine's state where a layer starts: where the head is, the E
/// count, whether the filament is retracted, the feed last set.
#[derive(Clone, Copy, Debug)]
pub(super) struct State {
    pub(super) pos: DVec3,
    pub(super) e: f64,
    pub(super) retracted: bool,
    pub(super) feed: f64,
}

impl State {
    /// At the origin, nothing extruded, the feed unknown.
    pub(super) const START: State = State {
        pos: DVec3::ZERO,
        e: 0.0,
        retracted: false,
        feed: f64::NAN,
    };
}
impl<'a> Writer<'a> {
    /// A writer of text from `at`, planning the time when given a planner.
    pub(super) fn new(
        s: &'a Settings,
        m: &'a Material,
        p: &'a Printer,
        at: State,
        planner: Option<crate::slice::estimate::Planner>,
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
            speed_feed: (f64::NAN, f64::NAN),
            e_rounded: (f64::NAN, f64::NAN),
        }
    }

    pub(super) fn state(&self) -> State {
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
    pub(super) fn zero_e(&mut self, from: f64) {
        if !self.s.relative_e && self.e >= from {
            self.line("G92 E0");
            self.e = 0.0;
        }
    }

    pub(super) fn line(&mut self, s: &str) {
        if !self.dry {
            self.out.push_str(s);
            self.out.push('\n');
        }
    }

    /// `EXCLUDE_OBJECT_START` or `_END` (`what`) of the plan's object `k`.
    pub(super) fn object_line(&mut self, what: &str, f: &Frame, k: u32) {
        if !self.dry {
            let _ = writeln!(
                self.out,
                "EXCLUDE_OBJECT_{what} NAME={}",
                f.objects[k as usize].name
            );
        }
    }

    /// A move of the head to `to` at `speed`, for the estimate.
    pub(super) fn plan(&mut self, to: DVec3, speed: f64, e_ratio: f64) {
        if let Some(pl) = &mut self.planner {
            pl.line(self.pos, to, speed, e_ratio);
        }
    }

    /// The extruder alone moves `de` mm at `speed` (a retraction, a
    /// prime): the head stops, and the estimate's look-ahead ends here.
    pub(super) fn extrude_only(&mut self, de: f64, speed: f64) {
        if let Some(pl) = &mut self.planner {
            pl.extrude_only(de, speed);
        }
    }

    /// ` F…` for `speed` (mm/s) where the feed changes.
    pub(super) fn push_feed(&mut self, speed: f64) {
        if speed != self.speed_feed.0 {
            self.speed_feed = (speed, round(speed * 60.0));
        }
        let f = self.speed_feed.1;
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
    pub(super) fn push_e(&mut self, out: &mut String, de: f64) {
        let before = self.e;
        self.e += de;
        self.bad |= !self.e.is_finite();
        if !self.dry {
            out.push('E');
            let v = if self.s.relative_e {
                let from = match self.e_rounded {
                    (e, r) if e == before => r,
                    _ => round_e(before),
                };
                let to = round_e(self.e);
                self.e_rounded = (self.e, to);
                to - from
            } else {
                self.e
            };
            push_num(out, v, E_PLACES);
        }
    }

    /// A move of the extruder alone, `de` mm at `speed` mm/s, with its
    /// comment: a retraction, its undoing, a prime.
    pub(super) fn e_move(&mut self, de: f64, speed: f64, note: &str) {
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

    pub(super) fn retract(&mut self) {
        if self.retracted || self.m.retract_length <= 0.0 {
            self.retracted = true;
            return;
        }
        self.e_move(-self.m.retract_length, self.m.retract_speed, "retract");
        self.retracted = true;
    }

    pub(super) fn unretract(&mut self) {
        if !self.retracted {
            return;
        }
        self.retracted = false;
        if self.m.retract_length <= 0.0 {
            return;
        }
        self.e_move(self.m.retract_length, self.m.retract_speed, "unretract");
    }

    pub(super) fn z_to(&mut self, z: f64) {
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

    pub(super) fn xy_to(&mut self, q: DVec2, speed: f64) {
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
    pub(super) fn travel(
        &mut self,
        q: DVec2,
        z: f64,
        t: &crate::slice::plan::Travel,
        offset: DVec2,
    ) {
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
    pub(super) fn extrude(&mut self, q: DVec2, e_per_mm: f64, speed: f64) {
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
    pub(super) fn extrusion_line(
        &mut self,
        g: &str,
        q: DVec2,
        ij: Option<DVec2>,
        de: f64,
        speed: f64,
    ) {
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
    pub(super) fn extrude_arc(
        &mut self,
        q: DVec2,
        centre: DVec2,
        ccw: bool,
        e_per_mm: f64,
        speed: f64,
    ) {
        let from = self.pos.truncate();
        self.bad |= !(q.is_finite() && centre.is_finite() && e_per_mm.is_finite());
        let mv = crate::slice::arcs::Move::Arc {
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
        let turn = crate::slice::arcs::sweep(from - centre, q - centre, ccw);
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
pub(super) const ARC_SEGMENT: f64 = 0.1;
