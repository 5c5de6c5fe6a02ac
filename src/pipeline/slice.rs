//! A session's slice written into any sink a batch of layers at a time,
//! with its totals: what a sweep's `--slice` makes of each variant.

use super::Session;
use crate::error::{Error, Result};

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

/// The session's relief sliced with the pattern's own print settings and
/// profiles into `sink`, a layer batch at a time (as `tessera slice`
/// writes it); with `report`, the beads measured too. The session keeps
/// the relief and its layers for the next slice.
pub fn slice_into<W: std::io::Write + std::io::Seek + Send>(
    session: &mut Session,
    profiles: &crate::profile::Profiles,
    sink: W,
    report: bool,
) -> Result<(Sliced, W)> {
    use crate::slice::gcode::{Failure, Stream};
    let file = session.file().to_string();
    let su = crate::slice::setup::setup(
        profiles,
        Some(&session.pattern().print),
        &Default::default(),
        &file,
    )?;
    let (head, mut planning) =
        session.located(|s| s.start_plan(&su.settings, su.material, su.printer))?;
    let failed = |e: Failure| match e {
        Failure::Io(e) => Error::Internal(format!("writing the G-code: {e}")),
        Failure::Problem(e) => session.error(e),
        Failure::Stopped => Error::Internal("the G-code's writing stopped".into()),
    };
    let mut st = Stream::start(
        head.frame(),
        &su.settings,
        su.material,
        su.printer,
        &file,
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
