//! The stages after the design, run in order on a loaded pattern with
//! every problem located in the pattern's source: the relief mesh and the
//! SCAD program that rebuilds it.

use crate::design::Built;
use crate::error::Result;
use crate::pattern::load::Loaded;

/// The relief mesh of a built layout.
pub fn mesh(l: &Loaded, b: &Built) -> Result<crate::mesh::Mesh> {
    use crate::error::{Key, Problem};
    let located = |e: Problem| l.source.error(&[e], Some(&l.pattern));
    let m = crate::relief::build(&b.layout, &l.pattern.relief).map_err(located)?;
    if m.triangles.is_empty() {
        // the layout has tiles (see build_pattern): the relief made nothing
        let e = Problem::new(
            vec![Key::Field("relief".into())],
            "the relief makes no solid from the layout",
        )
        .help("a relief height above 0, and walls or a roof thick enough to print");
        return Err(located(e));
    }
    Ok(m)
}

/// Whether a layout's garment pieces, laid side by side, fit the bed of
/// `printer`: when they do not, by how much and which piece, at
/// `tiling.fabric.pieces`.
pub fn pieces_fit(l: &Loaded, b: &Built, printer: &crate::profile::Printer) -> Result<()> {
    match crate::slice::setup::pieces_misfit(b, printer) {
        None => Ok(()),
        Some(e) => Err(l.source.error(&[e], Some(&l.pattern))),
    }
}

/// The limits a loaded pattern is checked against ([`crate::check::Limits::at`]),
/// a bad printer or material located in its file.
pub fn limits(l: &Loaded, layer: Option<f64>) -> Result<crate::check::Limits> {
    crate::check::Limits::at(&l.pattern, layer).map_err(|e| l.source.error(&[e], Some(&l.pattern)))
}

/// The relief mesh of a built design and its printability report, with
/// `layer` mm for the height check in place of the default.
pub fn checked(
    l: &Loaded,
    b: &Built,
    layer: Option<f64>,
) -> Result<(crate::mesh::Mesh, crate::check::Report)> {
    // the limits first: a bad printer or material is named before any work
    let limits = limits(l, layer)?;
    let m = mesh(l, b)?;
    let r = crate::check::check(&l.pattern, b, Some(&m), &limits);
    Ok((m, r))
}

/// The OpenSCAD program that rebuilds a built design from its rules (see
/// [`crate::export::scad`]), for a design whose relief has been built already (so
/// its relief settings are known to be valid).
pub fn scad(l: &Loaded, b: &Built) -> Result<String> {
    let name = l.pattern.name.as_deref().unwrap_or(&l.source.file);
    crate::export::scad::export(&l.pattern, b, name)
        .map_err(|e| l.source.error(&[e], Some(&l.pattern)))
}

/// The relief of a built design as a 3MF package (see
/// [`crate::export::threemf`]), with a pause at the adhesion height and at
/// every `pause_at`, each of which must lie within the model's height.
pub fn threemf(l: &Loaded, b: &Built, m: &crate::mesh::Mesh) -> Result<Vec<u8>> {
    use crate::error::{Error, Key, Problem};
    use crate::export::threemf::{About, Pause, package};
    use crate::pattern::validate::num;
    let pr = &l.pattern.print;
    let top = m.bbox().1.z;
    let heights = crate::slice::ordered_pauses(pr.adhesion_height, &pr.pause_at);
    let n = heights.len();
    let mut pauses = Vec::with_capacity(n);
    for (i, &(h, key)) in heights.iter().enumerate() {
        if !(h > 0.0 && h < top) {
            let e = Problem::new(
                vec![Key::Field("print".into()), Key::Field(key.into())],
                format!(
                    "a pause at {} mm is not within the model's height (0 to {} mm): nothing would print onto the fabric",
                    num(h),
                    num((top * 1e3).round() / 1e3)
                ),
            )
            .help(format!("a height above 0 and below {:.2} mm", top));
            return Err(l.source.error(&[e], Some(&l.pattern)));
        }
        let fabric = if n == 1 {
            "the fabric".to_string()
        } else {
            format!("fabric {} of {n}", i + 1)
        };
        pauses.push(Pause {
            height: h,
            message: format!(
                "Lay {fabric} ({} mm), then resume",
                num(crate::slice::fabric_thickness(pr))
            ),
        });
    }
    let title = l
        .pattern
        .name
        .clone()
        .unwrap_or_else(|| l.source.file.clone());
    let about = About {
        title,
        metadata: vec![
            ("tessera:tiles".into(), b.layout.tiles.len().to_string()),
            ("tessera:adhesion_height_mm".into(), num(pr.adhesion_height)),
            (
                "tessera:fabric_thickness_mm".into(),
                num(crate::slice::fabric_thickness(pr)),
            ),
            (
                "tessera:pause_heights_mm".into(),
                heights
                    .iter()
                    .map(|h| num(h.0))
                    .collect::<Vec<_>>()
                    .join(" "),
            ),
        ],
        pauses,
    };
    package(m, &about).map_err(|e| Error::Internal(format!("cannot write the 3MF package: {e}")))
}

/// What slicing a pattern gave: the G-code's totals and, where the beads
/// were measured against the layers, their fit.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Sliced {
    pub layers: usize,
    /// Seconds.
    pub time: f64,
    /// mm of filament and grams.
    pub filament: f64,
    pub mass: f64,
    /// The whole print's beads against its layers (`--report`).
    pub fit: Option<crate::slice::report::Fit>,
}

/// The relief `m` of a built design sliced with the pattern's own print
/// settings and profiles into `sink`, a layer batch at a time (as
/// `tessera slice` writes it); with `report`, the beads measured too.
pub fn slice_into<W: std::io::Write + std::io::Seek + Send>(
    l: &Loaded,
    b: &Built,
    m: &crate::mesh::Mesh,
    profiles: &crate::profile::Profiles,
    sink: W,
    report: bool,
) -> Result<(Sliced, W)> {
    use crate::error::Error;
    use crate::slice::gcode::{Failure, Stream};
    let located = |e: crate::error::Problem| l.source.error(&[e], Some(&l.pattern));
    let file = &l.source.file;
    let su =
        crate::slice::setup::setup(profiles, Some(&l.pattern.print), &Default::default(), file)?;
    pieces_fit(l, b, su.printer)?;
    let tiles = b.layout.tile_polygons();
    let (head, mut planning) =
        crate::slice::plan::start(m, &tiles, &su.settings, su.material, su.printer)
            .map_err(located)?;
    let failed = |e: Failure| match e {
        Failure::Io(e) => Error::Internal(format!("writing the G-code: {e}")),
        Failure::Problem(e) => located(e),
        Failure::Stopped => Error::Internal("the G-code's writing stopped".into()),
    };
    let mut st = Stream::start(
        head.frame(),
        &su.settings,
        su.material,
        su.printer,
        file,
        sink,
    )
    .map_err(|e| failed(Failure::Io(e)))?;
    let mut tally = crate::slice::report::Tally::default();
    st.planned(&mut planning, &|_, _| {}, false, |batch| {
        if report {
            tally.add(batch);
        }
        true
    })
    .map_err(failed)?;
    let (o, sink) = st.finish().map_err(failed)?;
    let fit = report.then(|| {
        let mut all = crate::slice::report::Fit::default();
        for r in &tally.rows {
            all.add(&r.fit);
        }
        all
    });
    Ok((
        Sliced {
            layers: o.layers,
            time: o.time,
            filament: o.filament,
            mass: o.mass,
            fit,
        },
        sink,
    ))
}

/// A sink that keeps nothing, for a slice whose figures are wanted and
/// not its text.
#[derive(Default)]
pub struct Discard {
    at: u64,
    len: u64,
}

impl std::io::Write for Discard {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.at += buf.len() as u64;
        self.len = self.len.max(self.at);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for Discard {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        use std::io::SeekFrom;
        let to = match pos {
            SeekFrom::Start(n) => Some(n),
            SeekFrom::End(d) => self.len.checked_add_signed(d),
            SeekFrom::Current(d) => self.at.checked_add_signed(d),
        };
        self.at = to.ok_or_else(|| std::io::Error::other("a seek before the start"))?;
        Ok(self.at)
    }
}
