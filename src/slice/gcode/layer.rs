//! A layer's text: its start, its steps (objects, types, travel and
//! the beads, as lines or arcs) and the pause after it.

use std::fmt::Write as _;

use glam::DVec2;

use super::header::filament_area;
use super::writer::Writer;
use crate::slice::arcs;
use crate::slice::flow::Flow;
use crate::slice::plan::{Frame, PlannedLayer, Step};

/// Filament primed after a pause, mm (beyond undoing the retraction).
pub(super) const PRIME: f64 = 3.0;
/// An absolute E is set to 0 again before a path once it is this far
/// (mm of filament), so that it keeps few digits.
pub(super) const E_RESET: f64 = 10.0;

/// What a layer's text carries from one step to the next: the type last
/// marked and the object open.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Marks {
    pub(super) role: Option<crate::slice::toolpath::Role>,
    pub(super) open: Option<u32>,
}

/// How many steps ahead [`prefetch`] asks for a path's points.
const AHEAD: usize = 4;

/// Ask for the points and widths of `path` to be brought into the cache:
/// every path is two allocations of its own, and a layer's text reads
/// a quarter of a million of them, each missing the cache at its first
/// point (an eighth of the text's time on a garment panel). A path is
/// mostly a few points: the first two lines of its points (eight of
/// them) and the first of its widths. (The pointer past the first line
/// may point past the points: a prefetch of it reads nothing.)
#[inline]
fn prefetch(path: &crate::slice::toolpath::Path) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: a prefetch reads nothing and never faults, whatever the
        // address; SSE is in every x86-64 processor
        unsafe {
            _mm_prefetch::<_MM_HINT_T0>(path.pts.as_ptr().cast());
            _mm_prefetch::<_MM_HINT_T0>(path.pts.as_ptr().wrapping_add(4).cast());
            _mm_prefetch::<_MM_HINT_T0>(path.widths.as_ptr().cast());
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = path;
}

impl Writer<'_> {
    /// A layer's start: its marks, the temperatures and fan where they
    /// change, and the move up to it.
    pub(super) fn layer_start(&mut self, i: usize, layer: &PlannedLayer) {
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
    pub(super) fn layer_part(
        &mut self,
        f: &Frame,
        i: usize,
        layer: &PlannedLayer,
        part: std::ops::Range<usize>,
        marks: &mut Marks,
    ) {
        let offset = f.offset;
        let z = layer.z;
        let (first, last) = (part.start == 0, part.end == layer.steps.len());
        if first {
            self.layer_start(i, layer);
        }
        let fil_area = filament_area(self.p);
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
        let steps = &layer.steps[part];
        for (k, step) in steps.iter().enumerate() {
            if let Some(ahead) = steps.get(k + AHEAD) {
                prefetch(&ahead.path);
            }
            self.marks(f, step, marks);
            let path = &step.path;
            let start = path.pts[0] + offset;
            // and again before it reaches ten millimetres, as PrusaSlicer
            // sets it again at every retraction: a layer of a garment
            // panel takes metres of filament
            self.zero_e(E_RESET);
            self.travel(start, z, &step.travel, offset);
            self.z_to(z);
            self.unretract();
            self.beads(&path.pts, &path.widths, offset, e_per_mm, step.speed);
        }
        if !last {
            return;
        }
        if let Some(k) = marks.open {
            self.object_line("END", f, k);
        }
        if let Some(k) = f.pauses.iter().position(|x| x.after_layer == i) {
            self.pause(f, k, z);
        }
    }

    /// The object and type marks before `step`, where they change from
    /// `marks`.
    fn marks(&mut self, f: &Frame, step: &Step, marks: &mut Marks) {
        if step.object != marks.open {
            if let Some(k) = marks.open {
                self.object_line("END", f, k);
            }
            if let Some(k) = step.object {
                self.object_line("START", f, k);
                // a skipped object's last type is not the next one's
                marks.role = None;
            }
            marks.open = step.object;
        }
        let role = step.path.role;
        if marks.role != Some(role) {
            if !self.dry {
                let _ = writeln!(self.out, ";TYPE:{}", role.tag());
            }
            marks.role = Some(role);
        }
    }

    /// A bead along `pts` (moved by `offset`): each segment at the mean
    /// width of its ends, runs of them on a circle as arcs where the
    /// printer takes them.
    fn beads(
        &mut self,
        pts: &[DVec2],
        widths: &[f64],
        offset: DVec2,
        e_per_mm: impl Fn(f64) -> f64,
        speed: f64,
    ) {
        if self.s.arcs {
            let r = &self.s.resolution;
            for mv in arcs::fit(pts, widths, r.deviation, r.width) {
                match mv {
                    arcs::Move::Line { to, width } => {
                        self.extrude(to + offset, e_per_mm(width), speed)
                    }
                    arcs::Move::Arc {
                        to,
                        centre,
                        ccw,
                        width,
                    } => {
                        self.extrude_arc(to + offset, centre + offset, ccw, e_per_mm(width), speed)
                    }
                }
            }
        } else {
            // (most of a path's segments are of one width)
            let mut last = (f64::NAN, f64::NAN);
            for (k, q) in pts.iter().enumerate().skip(1) {
                let width = (widths[k - 1] + widths[k]) * 0.5;
                if width != last.0 {
                    last = (width, e_per_mm(width));
                }
                self.extrude(*q + offset, last.1, speed);
            }
        }
    }

    /// Pause `k` of `f`, after the layer at `z`: finish, lift, park, keep
    /// the heaters and motors on, the pause command; on resume reheat,
    /// prime away from the fabric and retract, the next layer's first
    /// move to come from the safe height.
    fn pause(&mut self, f: &Frame, k: usize, z: f64) {
        let (m, p) = (self.m, self.p);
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
