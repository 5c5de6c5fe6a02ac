//! The print time as the firmware plans it: Klipper's motion model.
//! Every move is a trapezoid (accelerate, cruise, decelerate) whose
//! speeds at the joins come from a look-ahead over the moves in a row:
//!
//! - a corner is taken at the speed of the arc that deviates from it by
//!   the junction deviation, `square_corner_velocity² (√2 − 1) / accel`
//!   (so a right angle is taken at `square_corner_velocity`), and never
//!   faster than its two moves allow;
//! - a move with Z is limited to `max_z_velocity` and `max_z_accel` (in
//!   its own direction's share of them);
//! - where the filament per mm changes between two moves (a travel into a
//!   bead, a bead into a wider one), the join is slowed so the extruder's
//!   speed jumps by at most its instantaneous corner velocity (1 mm/s);
//! - a run of short moves reaches only the peak that accelerating at half
//!   the acceleration allows (Klipper's `minimum_cruise_ratio` of 0.5);
//! - a move of the extruder alone (a retraction) stops the head (the
//!   look-ahead ends there) and runs from rest to rest at the extruder's
//!   own limits, Klipper's defaults: the head's velocity and acceleration
//!   times the largest bead section (4 × nozzle²) over the filament's.
//!
//! Homing, heating and the pause itself are not counted.

use glam::DVec3;

use crate::profile::Printer;

/// The machine's motion limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// mm/s².
    pub accel: f64,
    /// mm/s.
    pub max_velocity: f64,
    pub square_corner_velocity: f64,
    pub max_z_velocity: f64,
    /// mm/s².
    pub max_z_accel: f64,
    /// The extruder alone: mm/s of filament and mm/s².
    pub max_extrude_only_velocity: f64,
    pub max_extrude_only_accel: f64,
}

impl Limits {
    /// The motion limits the time estimate plans with.
    pub fn of(p: &Printer) -> Limits {
        // Klipper's extruder defaults: the head's limits scaled by the
        // largest bead section (4 × nozzle²) over the filament's
        let ratio =
            4.0 * p.nozzle_diameter.powi(2) / super::flow::filament_area(p.filament_diameter);
        Limits {
            accel: p.max_acceleration,
            max_velocity: p.max_velocity,
            square_corner_velocity: p.square_corner_velocity,
            max_z_velocity: p.max_z_velocity,
            max_z_accel: p.max_z_accel,
            max_extrude_only_velocity: p.max_velocity * ratio,
            max_extrude_only_accel: p.max_acceleration * ratio,
        }
    }
}

/// Klipper's default jump of the extruder's speed at a join, mm/s.
const EXTRUDER_CORNER_VELOCITY: f64 = 1.0;

/// Klipper's default: half of each move's speed change may be spent
/// accelerating in a run of short moves.
const MINIMUM_CRUISE_RATIO: f64 = 0.5;

#[derive(Clone, Copy, Debug)]
struct Move {
    d: f64,
    /// Unit direction.
    dir: DVec3,
    /// Filament per mm of the move.
    e_ratio: f64,
    accel: f64,
    max_cruise_v2: f64,
    delta_v2: f64,
    smooth_delta_v2: f64,
    max_start_v2: f64,
    max_smoothed_v2: f64,
}

/// Moves in, time out.
#[derive(Clone, Debug)]
pub struct Planner {
    lim: Limits,
    junction_deviation: f64,
    queue: Vec<Move>,
    time: f64,
    /// Planning a stretch of the moves alone ([`Planner::stretch`]): what
    /// came before it is not known yet.
    part: Option<Stretch>,
    /// The look-ahead's room, kept from one flush to the next: each
    /// move's (start, cruise, end) speeds squared, and the moves whose
    /// speeds wait for a peak before them.
    plan: Vec<(f64, f64, f64)>,
    delayed: Vec<(usize, f64, f64)>,
}

/// A head move as given to [`Planner::line`]: from, to, mm/s, E per mm.
type Line = (DVec3, DVec3, f64, f64);

/// A stretch of the moves planned alone, to be joined to the stretches
/// before and after it ([`Planner::join`]). A look-ahead runs from one
/// stop of the head to the next, so all between the stretch's first stop
/// and its last is planned within it; the moves before its first stop
/// and after its last run on into the neighbouring stretches, and wait.
#[derive(Clone, Debug, Default)]
pub struct Stretch {
    /// The moves before the first stop (all of them, if none).
    head: Vec<Line>,
    /// Whether the head stops in the stretch.
    stops: bool,
    /// Seconds from the first stop to the end of the last.
    between: f64,
    /// The moves after the last stop, as planned from it: the queue
    /// they leave is the one they would leave after any stop, so it is
    /// taken as it is.
    tail: Vec<Move>,
}

impl Planner {
    pub fn new(lim: Limits) -> Planner {
        Planner {
            lim,
            junction_deviation: lim.square_corner_velocity.powi(2) * (2f64.sqrt() - 1.0)
                / lim.accel,
            queue: Vec::new(),
            time: 0.0,
            part: None,
            plan: Vec::new(),
            delayed: Vec::new(),
        }
    }

    /// A planner of a stretch of moves whose start is not known yet (a
    /// layer, planned beside the others): [`Planner::into_stretch`] gives
    /// what [`Planner::join`] needs to carry the look-ahead across.
    pub fn stretch(lim: Limits) -> Planner {
        Planner {
            part: Some(Stretch::default()),
            ..Planner::new(lim)
        }
    }

    /// What a [`Planner::stretch`] planned, and what it could not.
    pub fn into_stretch(mut self) -> Stretch {
        let mut st = self.part.take().unwrap_or_default();
        st.between = self.time;
        if st.stops {
            st.tail = std::mem::take(&mut self.queue);
        }
        st
    }

    /// The moves of `st` after these, as if given one by one.
    pub fn join(&mut self, st: Stretch) {
        for &(a, b, v, e) in &st.head {
            self.line(a, b, v, e);
        }
        if st.stops {
            self.flush();
            self.time += st.between;
            self.queue = st.tail;
        }
    }

    /// A move of the head from `a` to `b` at `speed` mm/s, feeding
    /// `e_ratio` mm of filament per mm.
    pub fn line(&mut self, a: DVec3, b: DVec3, speed: f64, e_ratio: f64) {
        if let Some(st) = self.part.as_mut().filter(|st| !st.stops) {
            st.head.push((a, b, speed, e_ratio));
        }
        let delta = b - a;
        let d = delta.length();
        // (NaN fails these too)
        if d.is_nan() || d <= crate::geom::tol::SAME_MM || speed.is_nan() || speed <= 0.0 {
            return;
        }
        let dir = delta / d;
        let v = speed.min(self.lim.max_velocity);
        let mut m = Move {
            d,
            dir,
            e_ratio,
            accel: self.lim.accel,
            max_cruise_v2: v * v,
            delta_v2: 2.0 * d * self.lim.accel,
            smooth_delta_v2: 2.0 * d * self.lim.accel * (1.0 - MINIMUM_CRUISE_RATIO),
            max_start_v2: 0.0,
            max_smoothed_v2: 0.0,
        };
        if delta.z.abs() > crate::geom::tol::DEGENERATE {
            // the Z axis's share of the move
            let ratio = d / delta.z.abs();
            let (zv, za) = (
                self.lim.max_z_velocity * ratio,
                self.lim.max_z_accel * ratio,
            );
            m.max_cruise_v2 = m.max_cruise_v2.min(zv * zv);
            m.accel = m.accel.min(za);
            m.delta_v2 = 2.0 * d * m.accel;
            m.smooth_delta_v2 = m.smooth_delta_v2.min(m.delta_v2);
        }
        if let Some(p) = self.queue.last() {
            self.junction(&mut m, *p);
        }
        self.queue.push(m);
    }

    /// The speed the head may carry from the previous move into `m`.
    fn junction(&self, m: &mut Move, p: Move) {
        let cos_theta = -p.dir.dot(m.dir);
        let sin_d2 = (0.5 * (1.0 - cos_theta)).max(0.0).sqrt();
        let cos_d2 = (0.5 * (1.0 + cos_theta)).max(0.0).sqrt();
        let mut v2 = m.max_cruise_v2.min(p.max_cruise_v2);
        let one_minus = 1.0 - sin_d2;
        if one_minus > 0.0 && cos_d2 > 0.0 {
            let r = sin_d2 / one_minus;
            let quarter_tan = 0.25 * sin_d2 / cos_d2;
            v2 = v2
                .min(r * self.junction_deviation * m.accel)
                .min(r * self.junction_deviation * p.accel)
                .min(m.delta_v2 * quarter_tan)
                .min(p.delta_v2 * quarter_tan);
        }
        let dr = (m.e_ratio - p.e_ratio).abs();
        if dr > 0.0 {
            v2 = v2.min((EXTRUDER_CORNER_VELOCITY / dr).powi(2));
        }
        m.max_start_v2 = v2.min(p.max_start_v2 + p.delta_v2);
        m.max_smoothed_v2 = m.max_start_v2.min(p.max_smoothed_v2 + p.smooth_delta_v2);
    }

    /// The extruder alone moves `de` mm of filament at `speed`: the head
    /// stops for it.
    pub fn extrude_only(&mut self, de: f64, speed: f64) {
        let (d, v, a) = (
            de.abs(),
            speed.min(self.lim.max_extrude_only_velocity),
            self.lim.max_extrude_only_accel,
        );
        if [d, v, a].iter().any(|x| x.is_nan() || *x <= 0.0) {
            return;
        }
        // from rest to rest: a triangle when v is not reached
        let t = if d >= v * v / a {
            d / v + v / a
        } else {
            2.0 * (d / a).sqrt()
        };
        self.stop(t);
    }

    /// The head stops here (a retraction, a pause, a wait); `seconds` more
    /// pass while it stands.
    pub fn stop(&mut self, seconds: f64) {
        match &mut self.part {
            // before a stretch's first stop, the moves wait for the
            // stretch before it
            Some(st) if !st.stops => {
                st.stops = true;
                self.queue.clear();
            }
            Some(_) | None => self.flush(),
        }
        self.time += seconds.max(0.0);
    }

    /// The time so far, the moves still queued run to a stop.
    pub fn finish(mut self) -> f64 {
        self.flush();
        self.time
    }

    /// Plan the queue to a stop at its end and count its time (Klipper's
    /// look-ahead, flushing every move).
    fn flush(&mut self) {
        let n = self.queue.len();
        if n == 0 {
            return;
        }
        let (q, mut plan, mut delayed) = (
            std::mem::take(&mut self.queue),
            std::mem::take(&mut self.plan),
            std::mem::take(&mut self.delayed),
        );
        plan.clear();
        plan.resize(n, (0.0, 0.0, 0.0));
        delayed.clear();
        let (mut next_end_v2, mut next_smoothed_v2, mut peak_cruise_v2) = (0.0f64, 0.0f64, 0.0f64);
        for i in (0..n).rev() {
            let m = &q[i];
            let reachable_start_v2 = next_end_v2 + m.delta_v2;
            let start_v2 = m.max_start_v2.min(reachable_start_v2);
            let reachable_smoothed_v2 = next_smoothed_v2 + m.smooth_delta_v2;
            let smoothed_v2 = m.max_smoothed_v2.min(reachable_smoothed_v2);
            if smoothed_v2 < reachable_smoothed_v2 {
                // this move can accelerate
                if smoothed_v2 + m.smooth_delta_v2 > next_smoothed_v2 || !delayed.is_empty() {
                    peak_cruise_v2 = m
                        .max_cruise_v2
                        .min((smoothed_v2 + reachable_smoothed_v2) * 0.5);
                    let mut mc_v2 = peak_cruise_v2;
                    for &(k, ms_v2, me_v2) in delayed.iter().rev() {
                        mc_v2 = mc_v2.min(ms_v2);
                        plan[k] = (ms_v2.min(mc_v2), mc_v2, me_v2.min(mc_v2));
                    }
                    delayed.clear();
                }
                let cruise_v2 = ((start_v2 + reachable_start_v2) * 0.5)
                    .min(m.max_cruise_v2)
                    .min(peak_cruise_v2);
                plan[i] = (
                    start_v2.min(cruise_v2),
                    cruise_v2,
                    next_end_v2.min(cruise_v2),
                );
            } else {
                // its speeds wait for the peak of the moves before it
                delayed.push((i, start_v2, next_end_v2));
            }
            next_end_v2 = start_v2;
            next_smoothed_v2 = smoothed_v2;
        }
        for (m, &(s2, c2, e2)) in q.iter().zip(&plan) {
            self.time += trapezoid(m.d, m.accel, s2, c2, e2);
        }
        self.queue = q;
        self.queue.clear();
        (self.plan, self.delayed) = (plan, delayed);
    }
}

/// The time of a move `d` long from speed² `s2` up to `c2` and down to
/// `e2` at `accel`, cruising between.
fn trapezoid(d: f64, accel: f64, s2: f64, c2: f64, e2: f64) -> f64 {
    let (s, c, e) = (s2.sqrt(), c2.sqrt(), e2.sqrt());
    if c.is_nan() || c <= 0.0 {
        return 0.0;
    }
    let accel_t = (c - s) / accel;
    let decel_t = (c - e) / accel;
    let accel_d = (s + c) * 0.5 * accel_t;
    let decel_d = (e + c) * 0.5 * decel_t;
    let cruise_d = (d - accel_d - decel_d).max(0.0);
    accel_t + decel_t + cruise_d / c
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A move whose cruise speed is zero, or no number, takes no time (it
    /// never moves) rather than an infinite or undefined one.
    #[test]
    fn a_move_with_no_speed_takes_no_time() {
        assert_eq!(trapezoid(5.0, 1000.0, 0.0, 0.0, 0.0), 0.0);
        assert_eq!(trapezoid(5.0, 1000.0, 0.0, -1.0, 0.0), 0.0);
        assert_eq!(trapezoid(5.0, 1000.0, 0.0, f64::NAN, 0.0), 0.0);
        // and one with speed its trapezoid: 5 mm from rest to 50 mm/s at
        // 1000 mm/s² and back to rest: 0.05 s each way over 1.25 mm, the
        // 2.5 mm between at 50 mm/s in 0.05 s
        assert!((trapezoid(5.0, 1000.0, 0.0, 2500.0, 0.0) - 0.15).abs() < 1e-12);
    }

    fn planner() -> Planner {
        Planner::new(Limits {
            accel: 1000.0,
            max_velocity: 300.0,
            square_corner_velocity: 5.0,
            max_z_velocity: 10.0,
            max_z_accel: 100.0,
            max_extrude_only_velocity: 80.0,
            max_extrude_only_accel: 800.0,
        })
    }

    #[test]
    fn the_limits_are_the_printers_and_klippers_extruder_defaults() {
        // generic-marlin: 0.4 mm nozzle, 1.75 mm filament, 1000 mm/s²,
        // and the defaults 300 mm/s, 5 mm/s, 10 mm/s, 100 mm/s². The
        // extruder alone: the head's limits × 4 × 0.4² / (π × 0.875²) =
        // 0.64 / 2.405282 = 0.266081, so 79.8243 mm/s and 266.081 mm/s²
        let p = crate::profile::Profiles::load(&[]).unwrap();
        let l = Limits::of(p.printer("generic-marlin", "t").unwrap());
        let near = |a: f64, b: f64| (a - b).abs() < 1e-3;
        assert_eq!(
            (l.accel, l.max_velocity, l.square_corner_velocity),
            (1000.0, 300.0, 5.0)
        );
        assert_eq!((l.max_z_velocity, l.max_z_accel), (10.0, 100.0));
        assert!(near(l.max_extrude_only_velocity, 79.8243), "{l:?}");
        assert!(near(l.max_extrude_only_accel, 266.081), "{l:?}");
    }

    #[test]
    fn a_retraction_runs_at_the_extruders_limits() {
        // 0.8 mm at 35 mm/s with 800 mm/s²: 35² / 800 = 1.53 mm > 0.8, so
        // it never reaches 35: 2√(0.8 / 800) = 0.0632456 s; 5 mm at 35:
        // 5/35 + 35/800 = 0.1866071 s
        let mut p = planner();
        p.extrude_only(-0.8, 35.0);
        assert!((p.finish() - 0.063_245_553).abs() < 1e-9);
        let mut p = planner();
        p.extrude_only(5.0, 35.0);
        assert!((p.finish() - 0.186_607_143).abs() < 1e-9);
    }

    fn xy(x: f64, y: f64) -> DVec3 {
        DVec3::new(x, y, 0.0)
    }

    /// A made-up print: runs of short and long moves at changing speeds,
    /// turns, Z moves, and retractions now and then.
    enum Op {
        Line(DVec3, DVec3, f64, f64),
        Retract(f64),
    }

    fn ops() -> Vec<Op> {
        let mut v = Vec::new();
        let mut at = DVec3::ZERO;
        let mut k = 0u64;
        for i in 0..400 {
            k = crate::geom::hash::splitmix64(k + i);
            let r = |s: u32| ((k >> s) & 0xff) as f64 / 255.0;
            if i % 37 == 11 || r(0) < 0.03 {
                v.push(Op::Retract(-0.8 + r(8)));
                continue;
            }
            let to = if i % 53 == 0 {
                at + DVec3::new(0.0, 0.0, 0.2 + r(16))
            } else {
                at + DVec3::new(r(16) * 8.0 - 4.0, r(24) * 8.0 - 4.0, 0.0)
            };
            v.push(Op::Line(at, to, 20.0 + 100.0 * r(32), 0.03 * r(40)));
            at = to;
        }
        v
    }

    fn feed(p: &mut Planner, ops: &[Op]) {
        for o in ops {
            match *o {
                Op::Line(a, b, v, e) => p.line(a, b, v, e),
                Op::Retract(de) => p.extrude_only(de, 35.0),
            }
        }
    }

    #[test]
    fn stretches_planned_apart_and_joined_take_the_time_of_the_whole() {
        let ops = ops();
        let mut whole = planner();
        feed(&mut whole, &ops);
        let whole = whole.finish();
        assert!(whole > 10.0, "{whole}");
        // cut anywhere: at stops, between them, into stretches with no stop
        for cuts in [
            vec![1, 2, 3],
            vec![11, 12, 200],
            vec![5, 90, 91, 250, 399],
            vec![],
        ] {
            let mut bounds = vec![0];
            bounds.extend(cuts);
            bounds.push(ops.len());
            let mut joined = planner();
            for w in bounds.windows(2) {
                let mut part = Planner::stretch(joined.lim);
                feed(&mut part, &ops[w[0]..w[1]]);
                joined.join(part.into_stretch());
            }
            let t = joined.finish();
            assert!((t - whole).abs() < 1e-9 * whole, "{t} against {whole}");
        }
        // and a cut that lost the look-ahead across it would not agree:
        // the first half planned to a stop, then the rest
        let mut apart = planner();
        feed(&mut apart, &ops[..200]);
        apart.stop(0.0);
        feed(&mut apart, &ops[200..]);
        assert!((apart.finish() - whole).abs() > 1e-6);
    }

    #[test]
    fn one_long_move_is_a_trapezoid_from_rest_to_rest() {
        // v = 50, a = 1000: up in 0.05 s over 1.25 mm, the same down, and
        // 97.5 mm at 50 mm/s: 0.1 + 1.95 = 2.05 s
        let mut p = planner();
        p.line(xy(0.0, 0.0), xy(100.0, 0.0), 50.0, 0.0);
        assert!((p.finish() - 2.05).abs() < 1e-12);
    }

    #[test]
    fn a_short_move_peaks_where_half_the_acceleration_allows() {
        // 1 mm: the smoothed peak is (0 + 2·1·500) / 2 = 500 mm²/s², so
        // v = √500 = 22.3607; up and down take 2 × 0.0223607 s over
        // 0.25 mm each, and 0.5 mm cruise at v take 0.0223607 s:
        // 0.0670820 s (without the smoothing, 2√(1/1000) = 0.0632 s)
        let mut p = planner();
        p.line(xy(0.0, 0.0), xy(1.0, 0.0), 50.0, 0.0);
        assert!((p.finish() - 0.067_082_039).abs() < 1e-9);
    }

    #[test]
    fn a_square_takes_its_corners_at_the_square_corner_velocity() {
        // a right angle: junction deviation 25 (√2 − 1) / 1000 =
        // 0.0103553 mm, R = sin 45° / (1 − sin 45°) = 2.41421, so v² =
        // 2.41421 × 0.0103553 × 1000 = 25: 5 mm/s at each corner.
        // First side, 0 → 50 → 5: up 0.05 s over 1.25 mm, down 0.045 s
        // over 1.2375 mm, 7.5125 mm at 50: 0.24525 s; the last the same.
        // The middle two, 5 → 50 → 5: 2 × 0.045 s over 2 × 1.2375 mm and
        // 7.525 mm at 50: 0.2405 s. In all 0.9715 s.
        let mut p = planner();
        let c = [
            xy(0.0, 0.0),
            xy(10.0, 0.0),
            xy(10.0, 10.0),
            xy(0.0, 10.0),
            xy(0.0, 0.0),
        ];
        for w in c.windows(2) {
            p.line(w[0], w[1], 50.0, 0.0);
        }
        assert!((p.finish() - 0.9715).abs() < 1e-9);
    }

    #[test]
    fn moves_in_line_cost_one_trapezoid() {
        // ten 10 mm moves in a line: as the one 100 mm move, 2.05 s
        let mut p = planner();
        for i in 0..10 {
            p.line(
                xy(i as f64 * 10.0, 0.0),
                xy((i + 1) as f64 * 10.0, 0.0),
                50.0,
                0.0,
            );
        }
        assert!((p.finish() - 2.05).abs() < 1e-9);
        // a stop between them splits it in two 50 mm trapezoids of
        // 0.1 + 47.5 / 50 = 1.05 s, with the 0.5 s standing between
        let mut p = planner();
        for i in 0..10 {
            if i == 5 {
                p.stop(0.5);
            }
            p.line(
                xy(i as f64 * 10.0, 0.0),
                xy((i + 1) as f64 * 10.0, 0.0),
                50.0,
                0.0,
            );
        }
        assert!((p.finish() - 2.6).abs() < 1e-9);
    }

    #[test]
    fn a_travel_into_a_bead_slows_the_join_for_the_extruder() {
        // two 100 mm moves in line, the second extruding 0.05 mm of
        // filament per mm: the extruder's speed may jump by 1 mm/s, so
        // the join is at 1 / 0.05 = 20 mm/s. First: 0 → 50 → 20, up 0.05 s
        // over 1.25 mm, down 0.03 s over 1.05 mm, 97.7 mm at 50: 2.034 s;
        // the second 20 → 50 → 0: the same, 4.068 s in all (2 × 2.05 =
        // 4.1 s from rest, 4.05 s flying through)
        let mut p = planner();
        p.line(xy(0.0, 0.0), xy(100.0, 0.0), 50.0, 0.0);
        p.line(xy(100.0, 0.0), xy(200.0, 0.0), 50.0, 0.05);
        assert!((p.finish() - 4.068).abs() < 1e-9);
    }

    #[test]
    fn z_moves_keep_to_the_z_limits() {
        // a 0.4 mm lift at F600 with max_z_accel 100: the smoothed peak
        // is (0 + 2·0.4·100) / 2 = 40, v = 6.3246 mm/s, up and down over
        // 0.2 mm each: 2 × 0.063246 = 0.126491 s (at constant speed it
        // would be 0.04 s)
        let mut p = planner();
        p.line(DVec3::ZERO, DVec3::new(0.0, 0.0, 0.4), 10.0, 0.0);
        assert!((p.finish() - 0.126_491_106).abs() < 1e-9);
        // a 10 mm lift asked at 50 mm/s goes at max_z_velocity 10: up and
        // down in 0.1 s over 0.5 mm each, 9 mm at 10: 0.2 + 0.9 = 1.1 s
        let mut p = planner();
        p.line(DVec3::ZERO, DVec3::new(0.0, 0.0, 10.0), 50.0, 0.0);
        assert!((p.finish() - 1.1).abs() < 1e-9);
    }
}
