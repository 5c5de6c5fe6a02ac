//! Terminal previews: a polygon raster shown as braille (2 × 4 dots a
//! cell) or ASCII shades. Terminal cells are about twice as tall as wide,
//! so a braille dot is about square and an ASCII cell is two units tall.

use glam::DVec2;

use crate::geom::poly::{BBox, Polygon};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    Braille,
    Ascii,
}

/// Samples per dot along each axis; a dot is lit when at least a third of
/// its samples are inside.
const SS: usize = 3;

/// A coverage raster in samples, row 0 at the top.
struct Raster {
    w: usize,
    h: usize,
    bits: Vec<bool>,
}

impl Raster {
    fn new(w: usize, h: usize) -> Raster {
        Raster {
            w,
            h,
            bits: vec![false; w * h],
        }
    }

    /// Even-odd scanline fill of every ring, sampled at sample centres.
    /// `(k, tx, ty)` maps a point in µm to samples: x = k·x + tx,
    /// y = ty − k·y (rows run down).
    fn fill<'a>(
        &mut self,
        rings: impl Iterator<Item = &'a [crate::units::IPoint]>,
        (k, tx, ty): (f64, f64, f64),
    ) {
        // the crossings of each sample row's centre, in one pass over the
        // edges (no active-edge list to walk per row)
        let mut rows: Vec<Vec<f64>> = vec![Vec::new(); self.h];
        let h = self.h as f64;
        let at = |p: crate::units::IPoint| (p.x as f64 * k + tx, ty - p.y as f64 * k);
        for r in rings {
            let Some(&last) = r.last() else {
                continue;
            };
            let (mut ax, mut ay) = at(last);
            let mut ra = row_of(ay);
            for &p in r {
                let (bx, by) = at(p);
                let rb = row_of(by);
                // rows whose centre lies in [min y, max y); most edges of a
                // large design cross none
                if ra != rb {
                    let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
                    let (lo, hi) = (lo.max(0.0), hi.min(h));
                    let slope = (bx - ax) / (by - ay);
                    let mut row = lo;
                    while row < hi {
                        let yc = row + 0.5;
                        rows[row as usize].push(ax + (yc - ay) * slope);
                        row += 1.0;
                    }
                }
                (ax, ay, ra) = (bx, by, rb);
            }
        }
        for (y, xs) in rows.iter_mut().enumerate() {
            xs.sort_unstable_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                let a = (pair[0] - 0.5).ceil().max(0.0) as usize;
                let b = ((pair[1] - 0.5).floor() + 1.0).min(self.w as f64).max(0.0) as usize;
                for x in a..b.max(a) {
                    let i = y * self.w + x;
                    self.bits[i] = !self.bits[i];
                }
            }
        }
    }

    /// Mark the samples along a closed polyline.
    fn stroke(&mut self, pts: &[DVec2]) {
        let n = pts.len();
        for i in 0..n {
            let Some((a, b)) = self.clip_segment(pts[i], pts[(i + 1) % n]) else {
                continue;
            };
            let steps = ((b - a).abs().max_element() * 2.0).ceil().max(1.0) as usize;
            for k in 0..=steps {
                let p = a + (b - a) * (k as f64 / steps as f64);
                // the far edges of the view fall on the last sample
                let x = p.x.floor().clamp(0.0, (self.w - 1) as f64) as usize;
                let y = p.y.floor().clamp(0.0, (self.h - 1) as f64) as usize;
                if p.x >= -1.0
                    && p.y >= -1.0
                    && p.x <= self.w as f64 + 1.0
                    && p.y <= self.h as f64 + 1.0
                {
                    self.bits[y * self.w + x] = true;
                }
            }
        }
    }

    /// The segment a–b, both ways (as a two-point closed [`stroke`]):
    /// where both ends lie in one sample of the raster, only that sample,
    /// which is all the stroke would mark (every point between two points
    /// of a sample's square lies in it), without walking it. A layer of a
    /// garment panel seen whole is millions of such segments.
    ///
    /// [`stroke`]: Raster::stroke
    fn segment(&mut self, a: DVec2, b: DVec2) {
        let (fa, fb) = (a.floor(), b.floor());
        // (clear of the square's edges by more than a rounding, so that
        // no sample the stroke would take rounds into the next)
        let clear = |v: DVec2, f: DVec2| {
            let t = v - f;
            t.cmpge(DVec2::splat(crate::geom::tol::SAME)).all()
                && t.cmple(DVec2::splat(1.0 - crate::geom::tol::SAME)).all()
        };
        if fa == fb
            && fa.x >= 0.0
            && fa.y >= 0.0
            && fa.x < self.w as f64
            && fa.y < self.h as f64
            && clear(a, fa)
            && clear(b, fb)
        {
            self.bits[fa.y as usize * self.w + fa.x as usize] = true;
        } else {
            self.stroke(&[a, b]);
        }
    }

    /// The part of segment a–b inside the raster (with a sample's margin),
    /// so a zoomed-in view does not walk millions of samples off-screen.
    fn clip_segment(&self, a: DVec2, b: DVec2) -> Option<(DVec2, DVec2)> {
        let (lo, hi) = (
            DVec2::splat(-1.0),
            DVec2::new(self.w as f64 + 1.0, self.h as f64 + 1.0),
        );
        let d = b - a;
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-d.x, a.x - lo.x),
            (d.x, hi.x - a.x),
            (-d.y, a.y - lo.y),
            (d.y, hi.y - a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        (t0 <= t1).then(|| (a + d * t0, a + d * t1))
    }

    fn coverage(&self, x0: usize, y0: usize, w: usize, h: usize) -> f64 {
        let mut n = 0;
        for y in y0..(y0 + h).min(self.h) {
            for x in x0..(x0 + w).min(self.w) {
                n += self.bits[y * self.w + x] as usize;
            }
        }
        n as f64 / (w * h) as f64
    }
}

/// The first sample row whose centre lies at or below `y` (in samples):
/// ⌈y − ½⌉, without a libm call per vertex.
fn row_of(y: f64) -> f64 {
    let t = y - 0.5;
    let i = t as i64 as f64;
    if i < t { i + 1.0 } else { i }
}

/// Largest preview in cells; a larger request is drawn at this size.
pub const MAX_COLS: usize = 400;
pub const MAX_ROWS: usize = 200;

/// Options for one preview.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    pub style: Style,
    /// Largest size in terminal cells.
    pub cols: usize,
    pub rows: usize,
}

/// Render polygons seen through `view` (mm) into at most `cols × rows`
/// cells, keeping the aspect ratio; `frame` is drawn as an outline.
pub fn render<'a>(
    polys: impl Iterator<Item = &'a Polygon>,
    view: BBox,
    frame: &[Polygon],
    o: Options,
) -> Vec<String> {
    render_marked(polys, view, frame, &[], o)
}

/// The character that marks a place (a printability violation).
pub const MARK: char = '×';
/// The same in ASCII.
pub const MARK_ASCII: char = 'X';

/// [`render`] with the cells holding each of `marks` (mm) drawn as
/// [`MARK`] (or [`MARK_ASCII`]).
pub fn render_marked<'a>(
    polys: impl Iterator<Item = &'a Polygon>,
    view: BBox,
    frame: &[Polygon],
    marks: &[DVec2],
    o: Options,
) -> Vec<String> {
    render_all(polys, view, frame, |_| {}, marks, o)
}

/// The view that shows a built design whole: the motif with a margin, or
/// the fabric.
pub fn home_view(b: &crate::design::Built, motif: bool) -> BBox {
    if motif {
        let mut view = b.region.bbox;
        let pad = view.size().max_element() * 0.05;
        view.min -= DVec2::splat(pad);
        view.max += DVec2::splat(pad);
        view
    } else {
        // with a garment piece's cut line, outside the seam allowance
        let cut = BBox::from_points(
            b.layout
                .fabric
                .parts()
                .iter()
                .flat_map(|p| p.cut.outer.iter()),
        );
        b.layout.fabric.bbox().union(&cut)
    }
}

/// A built design: one motif or the tiled layout (with the fabric's
/// outline and `marks`), through `view` or else its [`home_view`].
pub fn of_built(
    b: &crate::design::Built,
    motif: bool,
    view: Option<BBox>,
    marks: &[DVec2],
    o: Options,
) -> Vec<String> {
    built(b, motif, view, marks, o, false)
}

/// [`of_built`]'s tiled layout with the tiling's cells drawn over it
/// ([`crate::tiling::Layout::cells`]): the lattice's cells, or each
/// rhomb and hat.
pub fn of_built_with_cells(
    b: &crate::design::Built,
    view: Option<BBox>,
    marks: &[DVec2],
    o: Options,
) -> Vec<String> {
    built(b, false, view, marks, o, true)
}

fn built(
    b: &crate::design::Built,
    motif: bool,
    view: Option<BBox>,
    marks: &[DVec2],
    o: Options,
    cells: bool,
) -> Vec<String> {
    let view = view.unwrap_or_else(|| home_view(b, motif));
    if motif {
        // marks in the motif's own coordinates (see `Layout::motif_point`)
        render_marked(b.region.polygons.iter(), view, &[], marks, o)
    } else {
        // a garment piece's cut line (where the tiles keep off it), its
        // grain line and notches: drawn, not printed
        let mut lines: Vec<Vec<DVec2>> = Vec::new();
        for p in b.layout.fabric.parts() {
            if p.cut != p.region {
                for r in std::iter::once(&p.cut.outer).chain(&p.cut.holes) {
                    lines.push(r.iter().chain(r.first()).copied().collect());
                }
            }
            lines.extend(p.grain.map(|g| g.to_vec()));
            lines.extend(p.notches.iter().cloned());
        }
        if cells {
            for c in b.layout.cells() {
                let c = c.corners;
                lines.push(c.iter().chain(c.first()).copied().collect());
            }
        }
        render_all(
            b.layout.polygons(),
            view,
            &b.layout.fabric_polygons,
            segments_of(&lines),
            marks,
            o,
        )
    }
}

/// Open polylines (toolpaths, mm) drawn one dot wide, with `marks`.
pub fn render_paths(paths: &[Vec<DVec2>], view: BBox, marks: &[DVec2], o: Options) -> Vec<String> {
    render_all(std::iter::empty(), view, &[], segments_of(paths), marks, o)
}

/// How a view fits the raster: dots per cell, the view's size (mm), the
/// capped cells and the dots per mm that fit both ways.
struct Fit {
    dots_x: usize,
    dots_y: usize,
    size: DVec2,
    cols: usize,
    rows: usize,
    k: f64,
}

impl Fit {
    fn of(view: BBox, o: Options) -> Fit {
        let (dots_x, dots_y) = match o.style {
            Style::Braille => (2, 4),
            Style::Ascii => (1, 2),
        };
        let size = view
            .size()
            .max(DVec2::splat(crate::geom::tol::NO_LENGTH_MM));
        // a cap on the raster, whatever size the terminal claims
        let (cols, rows) = (o.cols.clamp(1, MAX_COLS), o.rows.clamp(1, MAX_ROWS));
        let k = ((cols * dots_x) as f64 / size.x).min((rows * dots_y) as f64 / size.y);
        Fit {
            dots_x,
            dots_y,
            size,
            cols,
            rows,
            k,
        }
    }
}

/// Toolpaths with their bead widths (extrusion widths per point, mm):
/// beads under 3/4 of `nominal` are drawn dashed, beads over 5/4 of it
/// drawn three dots wide, so thin and thick beads look different at any
/// zoom. Paths without widths are drawn plain. With `boxes` (each path's
/// bounds), the paths that lie off the view are passed over: a view
/// zoomed into a garment panel's layer draws the few it shows, not the
/// 10⁵ of the layer.
pub fn render_beads(
    paths: &[Vec<DVec2>],
    widths: &[Vec<f64>],
    boxes: Option<&[BBox]>,
    nominal: f64,
    view: BBox,
    o: Options,
) -> Vec<String> {
    let dot = 1.0 / Fit::of(view, o).k;
    // (the raster may reach a cell past the view, and a thick bead's
    // side strokes a dot past its path)
    let reach = BBox {
        min: view.min - DVec2::splat(16.0 * dot),
        max: view.max + DVec2::splat(16.0 * dot),
    };
    let segments = |emit: &mut dyn FnMut(DVec2, DVec2)| {
        for (i, p) in paths.iter().enumerate() {
            if boxes
                .and_then(|b| b.get(i))
                .is_some_and(|b| !b.overlaps(&reach))
            {
                continue;
            }
            let w = widths.get(i).filter(|w| w.len() == p.len());
            let mean = w.map_or(nominal, |w| w.iter().sum::<f64>() / w.len().max(1) as f64);
            if mean > nominal * 1.25 {
                // the path and a copy a dot to each side
                for side in [-1.0, 0.0, 1.0] {
                    let at = |k: usize| {
                        let a = p[k.saturating_sub(1)];
                        let b = p[(k + 1).min(p.len() - 1)];
                        p[k] + (b - a).normalize_or_zero().perp() * (side * dot)
                    };
                    for k in 1..p.len() {
                        emit(at(k - 1), at(k));
                    }
                }
            } else if mean < nominal * 0.75 {
                // dashes two dots long, two apart
                for seg in p.windows(2) {
                    let len = seg[0].distance(seg[1]);
                    let n = (len / (2.0 * dot)).floor() as usize;
                    for k in (0..=n).step_by(2) {
                        let t0 = (k as f64 * 2.0 * dot / len).min(1.0);
                        let t1 = ((k + 1) as f64 * 2.0 * dot / len).min(1.0);
                        if t1 > t0 {
                            emit(seg[0].lerp(seg[1], t0), seg[0].lerp(seg[1], t1));
                        }
                    }
                }
            } else {
                for w in p.windows(2) {
                    emit(w[0], w[1]);
                }
            }
        }
    };
    render_all(std::iter::empty(), view, &[], segments, &[], o)
}

/// Every segment of `paths`, to `emit`.
fn segments_of(paths: &[Vec<DVec2>]) -> impl FnOnce(&mut dyn FnMut(DVec2, DVec2)) + '_ {
    move |emit| {
        for path in paths {
            for w in path.windows(2) {
                emit(w[0], w[1]);
            }
        }
    }
}

/// The raster of `polys` filled, the `frame` outlines and the segments
/// `segments` hands its argument (mm), with `marks`.
fn render_all<'a>(
    polys: impl Iterator<Item = &'a Polygon>,
    view: BBox,
    frame: &[Polygon],
    segments: impl FnOnce(&mut dyn FnMut(DVec2, DVec2)),
    marks: &[DVec2],
    o: Options,
) -> Vec<String> {
    let Fit {
        dots_x,
        dots_y,
        size,
        cols,
        rows,
        k,
    } = Fit::of(view, o);
    let used_cols = ((size.x * k / dots_x as f64).round() as usize).clamp(1, cols);
    let used_rows = ((size.y * k / dots_y as f64).round() as usize).clamp(1, rows);
    let (cw, ch) = (used_cols * dots_x * SS, used_rows * dots_y * SS);
    let scale = k * SS as f64;
    let off = DVec2::new(cw as f64, ch as f64) * 0.5 - DVec2::new(size.x, size.y) * scale * 0.5;
    let map = move |p: DVec2| -> DVec2 {
        let q = (p - view.min) * scale + off;
        DVec2::new(q.x, ch as f64 - q.y)
    };
    let mut r = Raster::new(cw, ch);
    let polys: Vec<&Polygon> = polys.collect();
    let k_um = scale / 1000.0;
    let affine = (
        k_um,
        off.x - view.min.x * scale,
        ch as f64 - (off.y - view.min.y * scale),
    );
    r.fill(
        polys.iter().flat_map(|p| p.rings().map(|x| x.as_slice())),
        affine,
    );
    // the outline and a garment piece's holes
    for f in frame {
        for ring in f.rings() {
            let pts: Vec<DVec2> = ring.iter().map(|v| map(v.to_mm())).collect();
            r.stroke(&pts);
        }
    }
    segments(&mut |a, b| r.segment(map(a), map(b)));
    let mut out = Vec::with_capacity(used_rows);
    for cy in 0..used_rows {
        let mut line = String::with_capacity(used_cols * 3);
        for cx in 0..used_cols {
            match o.style {
                Style::Braille => {
                    const BIT: [[u32; 4]; 2] = [[0x01, 0x02, 0x04, 0x40], [0x08, 0x10, 0x20, 0x80]];
                    let mut bits = 0u32;
                    for (dx, column) in BIT.iter().enumerate() {
                        for (dy, bit) in column.iter().enumerate() {
                            let (x0, y0) = ((cx * 2 + dx) * SS, (cy * 4 + dy) * SS);
                            if r.coverage(x0, y0, SS, SS) >= 1.0 / 3.0 {
                                bits |= bit;
                            }
                        }
                    }
                    line.push(char::from_u32(0x2800 + bits).unwrap_or(' '));
                }
                Style::Ascii => {
                    const RAMP: &[u8] = b" .:-=+*#%@";
                    let c = r.coverage(cx * SS, cy * 2 * SS, SS, 2 * SS);
                    let i = (c * (RAMP.len() - 1) as f64).round() as usize;
                    line.push(RAMP[i.min(RAMP.len() - 1)] as char);
                }
            }
        }
        out.push(line);
    }
    if !marks.is_empty() {
        let mut grid: Vec<Vec<char>> = out.iter().map(|l| l.chars().collect()).collect();
        let mark = if o.style == Style::Braille {
            MARK
        } else {
            MARK_ASCII
        };
        for m in marks {
            let q = map(*m);
            let (cx, cy) = (
                (q.x / (dots_x * SS) as f64).floor(),
                (q.y / (dots_y * SS) as f64).floor(),
            );
            if cx >= 0.0 && cy >= 0.0 && (cx as usize) < used_cols && (cy as usize) < used_rows {
                grid[cy as usize][cx as usize] = mark;
            }
        }
        out = grid.into_iter().map(|l| l.into_iter().collect()).collect();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A segment marks what the two-point stroke it stands for marks,
    /// whether it lies in one sample (the short way) or not, off the
    /// raster or on it.
    #[test]
    fn a_segment_marks_what_its_stroke_marks() {
        let (mut fast, mut slow) = (Raster::new(40, 30), Raster::new(40, 30));
        // (a fixed sequence: the same segments every run)
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for k in 0..20_000 {
            let a = DVec2::new(next() * 46.0 - 3.0, next() * 36.0 - 3.0);
            // most much shorter than a sample, some longer, some whole
            let reach = [0.05, 0.4, 3.0][k % 3];
            let b = a + DVec2::new(next() - 0.5, next() - 0.5) * reach;
            fast.segment(a, b);
            slow.stroke(&[a, b]);
        }
        // and ends on a sample's edges
        for (a, b) in [
            (DVec2::new(3.0, 4.0), DVec2::new(3.5, 4.5)),
            (DVec2::new(3.2, 4.2), DVec2::new(4.0, 4.9)),
            (DVec2::new(39.5, 29.5), DVec2::new(39.9, 29.99)),
        ] {
            fast.segment(a, b);
            slow.stroke(&[a, b]);
        }
        assert!(slow.bits.iter().filter(|b| **b).count() > 600);
        assert_eq!(fast.bits, slow.bits);
    }
    use crate::geom::poly::ring_from_mm;

    fn square(x: f64, y: f64, s: f64) -> Polygon {
        crate::check::shapes::rect(x, y, s, s)
    }

    fn view(w: f64, h: f64) -> BBox {
        BBox {
            min: DVec2::ZERO,
            max: DVec2::new(w, h),
        }
    }

    #[test]
    fn full_square_is_all_dots() {
        let p = square(0.0, 0.0, 10.0);
        let lines = render(
            [&p].into_iter(),
            view(10.0, 8.0),
            &[],
            Options {
                style: Style::Braille,
                cols: 5,
                rows: 5,
            },
        );
        // 10 × 8 mm at one dot a mm: 5 columns of 2 dots, 2 rows of 4 dots
        assert_eq!(lines.len(), 2);
        assert!(
            lines.iter().all(|l| l.chars().all(|c| c == '⣿')),
            "{lines:?}"
        );
        assert_eq!(lines[0].chars().count(), 5);
    }

    #[test]
    fn left_half_lit_in_ascii() {
        let p = square(0.0, 0.0, 10.0);
        let lines = render(
            [&p].into_iter(),
            view(20.0, 10.0),
            &[],
            Options {
                style: Style::Ascii,
                cols: 20,
                rows: 10,
            },
        );
        assert_eq!(lines.len(), 5);
        for l in &lines {
            assert_eq!(&l[..10], "@@@@@@@@@@");
            assert_eq!(&l[10..], "          ");
        }
    }

    #[test]
    fn holes_are_empty() {
        // 12 × 24 mm in 3 × 3 ASCII cells of 4 × 8 mm; the hole is the middle cell
        let mut hole = ring_from_mm(&[
            DVec2::new(4.0, 8.0),
            DVec2::new(8.0, 8.0),
            DVec2::new(8.0, 16.0),
            DVec2::new(4.0, 16.0),
        ]);
        hole.reverse();
        let outer = ring_from_mm(&[
            DVec2::ZERO,
            DVec2::new(12.0, 0.0),
            DVec2::new(12.0, 24.0),
            DVec2::new(0.0, 24.0),
        ]);
        let p = Polygon {
            outer,
            holes: vec![hole],
        };
        let lines = render(
            [&p].into_iter(),
            view(12.0, 24.0),
            &[],
            Options {
                style: Style::Ascii,
                cols: 3,
                rows: 3,
            },
        );
        assert_eq!(lines, vec!["@@@".to_string(), "@ @".into(), "@@@".into()]);
    }
}
