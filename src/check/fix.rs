//! `tessera check --fix`: the smallest parameter changes that might make a
//! design pass (rounding, `[paint] round`; the stroke width, the tiling
//! gap, the relief height and a loft's taper), and the table of those that
//! helped. `pipeline::fix` tries them in turn through a session and keeps
//! each only if the re-check finds fewer violations. What no change mends
//! is said with its limit and its place.

use super::{Kind, Report};
use crate::design::Built;
use crate::pattern::Pattern;
use crate::pattern::sections::{ReliefKind, Round, RoundWord};

/// One parameter changed, as `key: before → after`.
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    pub key: &'static str,
    pub before: String,
    pub after: String,
    /// The violations after this change (and those before it).
    pub violations: usize,
}

/// A design and its changes.
pub struct Fixed {
    pub pattern: Pattern,
    pub built: Built,
    pub before: Report,
    pub after: Report,
    pub changes: Vec<Change>,
}

fn show(v: f64) -> String {
    crate::pattern::spec::fmt_num(v)
}

/// One change tried: the key it sets (as [`value_at`] reads it) and the
/// edit.
pub type Candidate = (&'static str, Box<dyn Fn(&mut Pattern)>);

/// The changes that might mend what `r` reports, on `p`, in the order
/// tried. `stiff` is the stiffest direction's ratio to bare fabric of `p`
/// with another relief height (None where that does not build).
pub fn candidates(
    p: &Pattern,
    b: &Built,
    r: &Report,
    stiff: &mut dyn FnMut(f64) -> Option<f64>,
) -> Vec<Candidate> {
    let has = |k: Kind| r.count(k) > 0;
    let mut out: Vec<Candidate> = Vec::new();
    if (has(Kind::Radius) || has(Kind::Gap) || has(Kind::Island)) && p.paint.round.is_none() {
        out.push((
            "paint.round",
            Box::new(|q: &mut Pattern| q.paint.round = Some(Round::Auto(RoundWord::Auto))),
        ));
    }
    let t = r.limits.min_thickness;
    if has(Kind::Thickness) && p.primitive.stroke_width.is_some_and(|w| w < t) {
        out.push((
            "primitive.stroke_width",
            Box::new(move |q: &mut Pattern| q.primitive.stroke_width = Some(t)),
        ));
    }
    // islands across a tile seam: the gap they need, to a tenth of a mm
    let g = r.limits.min_gap;
    let seam = r
        .violations
        .iter()
        .filter(|v| v.kind == Kind::Gap && v.message.contains("tile seam"))
        .map(|v| ((p.tiling.gap + g - v.measured) * 10.0 - crate::geom::tol::ON_STEP).ceil() / 10.0)
        .fold(f64::NAN, f64::max);
    // an aperiodic tiling whose edge is set: the edge that keeps the
    // motifs the gap apart, to a tenth of a mm
    if seam.is_finite()
        && let Some(fit) = super::seam_edge(p, b, g)
    {
        out.push((
            "tiling.edge",
            Box::new(move |q: &mut Pattern| q.tiling.edge = Some(fit)),
        ));
    }
    if seam.is_finite() && seam > p.tiling.gap {
        out.push((
            "tiling.gap",
            Box::new(move |q: &mut Pattern| q.tiling.gap = seam),
        ));
    }
    let h = 2.0 * r.limits.layer_height;
    if has(Kind::Height) && p.relief.height < h {
        out.push((
            "relief.height",
            Box::new(move |q: &mut Pattern| q.relief.height = h),
        ));
    }
    if has(Kind::Flex) && p.relief.height > h {
        // the stiffening grows with the height cubed where the print is
        // solid: the height that meets the limit, to a tenth of a mm,
        // found by halving between two layers and today's
        let max = r.limits.max_stiffness.unwrap_or(f64::INFINITY);
        if let Some(lower) = flex_height(p, h, max, stiff) {
            out.push((
                "relief.height",
                Box::new(move |q: &mut Pattern| q.relief.height = lower),
            ));
        }
    }
    if has(Kind::Flex) {
        // or wider hinges: the gap doubled
        let g = (p.tiling.gap * 2.0).max(1.0);
        if g <= crate::pattern::spec::MAX_GAP {
            out.push((
                "tiling.gap",
                Box::new(move |q: &mut Pattern| q.tiling.gap = g),
            ));
        }
    }
    if has(Kind::Overhang) && p.relief.kind == ReliefKind::Loft {
        // the steepest tile's taper: the smallest scale any fix names
        let s = r
            .violations
            .iter()
            .filter(|v| v.kind == Kind::Overhang)
            .filter_map(|v| v.fix.strip_prefix("top_scale to "))
            .filter_map(|f| f.split(' ').next()?.parse::<f64>().ok())
            .fold(f64::INFINITY, f64::min);
        if s.is_finite() {
            out.push((
                "relief.top_scale",
                Box::new(move |q: &mut Pattern| q.relief.top_scale = Some(s)),
            ));
        }
    }
    out
}

/// The highest relief, from `lo` mm up to the pattern's own, a tenth of
/// a mm at a time, whose stiffest direction stays within `max` times bare
/// fabric; None when even `lo` does not.
fn flex_height(
    p: &Pattern,
    lo: f64,
    max: f64,
    stiff: &mut dyn FnMut(f64) -> Option<f64>,
) -> Option<f64> {
    let (mut ok, mut bad) = ((lo * 10.0).ceil() / 10.0, p.relief.height);
    if stiff(ok)? > max {
        return None;
    }
    while bad - ok > 0.1 + crate::geom::tol::SAME_MM {
        let mid = ((ok + bad) * 5.0).round() / 10.0;
        if mid <= ok || mid >= bad {
            break;
        }
        match stiff(mid) {
            Some(s) if s <= max => ok = mid,
            _ => bad = mid,
        }
    }
    Some(ok)
}

/// The value a change left at `key`, as the file would say it.
/// The value `key` (as a candidate names it) has in `p`, as the table
/// shows it.
pub fn value_at(p: &Pattern, key: &str) -> String {
    match key {
        "paint.round" => match p.paint.round {
            Some(Round::Auto(_)) => "\"auto\"".into(),
            Some(Round::Mm(r)) => show(r),
            None => "off".into(),
        },
        "primitive.stroke_width" => show(p.primitive.stroke_width.unwrap_or(0.0)),
        "tiling.gap" => show(p.tiling.gap),
        "tiling.edge" => p.tiling.edge.map_or("auto".into(), show),
        "relief.height" => show(p.relief.height),
        "relief.top_scale" => show(p.relief.top_scale.unwrap_or(1.0)),
        _ => String::new(),
    }
}

impl Fixed {
    /// The before/after table: each change, then the violations by kind.
    pub fn table(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let _ = writeln!(s, "{:<24} {:>12} {:>12}", "parameter", "before", "after");
        if self.changes.is_empty() {
            let _ = writeln!(s, "{:<24} {:>12} {:>12}", "(no change helps)", "", "");
        }
        for c in &self.changes {
            let _ = writeln!(s, "{:<24} {:>12} {:>12}", c.key, c.before, c.after);
        }
        let _ = writeln!(
            s,
            "{:<24} {:>12} {:>12}",
            "violations",
            self.before.violations.len(),
            self.after.violations.len()
        );
        for k in Kind::ALL {
            let (a, b) = (self.before.count(k), self.after.count(k));
            if a + b > 0 {
                let _ = writeln!(s, "  {:<22} {a:>12} {b:>12}", k.name());
            }
        }
        // what no change mends: its limit and its place
        for k in Kind::ALL {
            if let Some(v) = self.after.violations.iter().find(|v| v.kind == k) {
                let _ = writeln!(
                    s,
                    "not fixed: {} {} (limit {} {}); the first at ({:.2}, {:.2}): {}\n  try: {}",
                    self.after.count(k),
                    k.name(),
                    show(v.limit),
                    v.unit,
                    v.at[0],
                    v.at[1],
                    v.message,
                    v.fix
                );
            }
        }
        s
    }
}
