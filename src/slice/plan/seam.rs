//! Where a loop starts and ends (its seam): the point nearest the
//! nozzle, nearest the last loop's seam (aligned, so seams line up from
//! layer to layer), or at the back of the loop (rear).

use glam::DVec2;

use super::super::Seam;
use super::super::toolpath::Path;
use crate::geom::poly::BBox;

/// The point a loop of bounds `b` should start nearest, by the seam
/// rule, with the nozzle at `cur` and the last loop's seam.
pub(super) fn target(seam: Seam, cur: DVec2, last_seam: Option<DVec2>, b: &BBox) -> DVec2 {
    match seam {
        Seam::Nearest => cur,
        Seam::Aligned => last_seam.unwrap_or(cur),
        Seam::Rear => DVec2::new(b.center().x, b.max.y + 1e6),
    }
}

/// Loop `p` started at its point nearest `target` and closed there (its
/// first point repeated at the end). Returns that point's index in the
/// loop as it was.
pub(super) fn start_at(p: &mut Path, target: DVec2) -> usize {
    let j = p
        .pts
        .iter()
        .enumerate()
        .map(|(j, q)| (j, q.distance_squared(target)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0, |x| x.0);
    start_from(p, j);
    j
}

/// Loop `p` started at its point `j` and closed there.
pub(super) fn start_from(p: &mut Path, j: usize) {
    p.pts = closed_from(&p.pts, j);
    p.widths = closed_from(&p.widths, j);
}

/// `v` from its item `j` round to `j` again, in one copy: the loops come
/// with no room to spare, and a rotation in place and a push grew each
/// of them again.
fn closed_from<T: Copy>(v: &[T], j: usize) -> Vec<T> {
    v[j..].iter().chain(&v[..=j]).copied().collect()
}
