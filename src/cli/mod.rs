//! The command line: [`flags`] declares it (clap), one file per group of
//! commands runs them, and this module holds what they share: loading,
//! output, progress and the mapping of clap's errors. `src/main.rs` only
//! parses, dispatches and sets the exit code.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use crate::design::Built;
use crate::error::Error;
use crate::measure::stats;
use crate::pattern::load::{self, Loaded};
use crate::pipeline::Session;
use crate::render::preview::{self, Style};

pub mod check;
pub mod flags;
pub mod host;
pub mod show;
pub mod slice;
pub mod sweep;
pub mod write;

/// What a command printed on standard output, and its exit code.
pub struct Outcome {
    pub out: String,
    pub code: u8,
}

impl Outcome {
    /// Output with exit code 0.
    pub fn text(out: String) -> Outcome {
        Outcome { out, code: 0 }
    }

    /// Writes the output; a closed pipe (`| head`) is not an error worth
    /// reporting.
    pub fn print(&self) {
        let _ = std::io::stdout().lock().write_all(self.out.as_bytes());
    }
}

/// Pretty JSON with a trailing newline.
pub trait Json {
    fn json(&self) -> Result<String, Error>;
}

impl<T: serde::Serialize> Json for T {
    fn json(&self) -> Result<String, Error> {
        let mut s =
            serde_json::to_string_pretty(self).map_err(|e| Error::Internal(e.to_string()))?;
        s.push('\n');
        Ok(s)
    }
}

pub fn terminal_size() -> (usize, usize) {
    if std::io::stdout().is_terminal()
        && let Ok((w, h)) = crossterm::terminal::size()
        && w > 0
        && h > 0
    {
        return (w as usize, h as usize);
    }
    (80, 24)
}

/// The input files of a command, for [`crate::output::guard`].
pub fn inputs(p: &Option<PathBuf>) -> Vec<&Path> {
    p.as_deref().into_iter().collect()
}

pub fn loaded(p: Option<&Path>) -> Result<Loaded, Error> {
    load::load(p)
}

/// The session on the pattern at `p` (the default's for None), its
/// problems located in the file.
pub fn session(p: Option<&Path>) -> Result<Session, Error> {
    Ok(Session::loaded(loaded(p)?))
}

/// The design of a session, made (or taken as it is).
pub fn built(s: &mut Session) -> Result<std::sync::Arc<Built>, Error> {
    s.located(Session::built)
}

pub fn caption(session: &Session, b: &Built) -> String {
    let s = stats::stats(&b.layout, b.motif.shapes.len());
    let name = session
        .pattern()
        .name
        .clone()
        .unwrap_or_else(|| session.file().to_string());
    let fs = b.layout.fabric.bbox().size();
    format!(
        "{name} · {} tiles · fabric {:.0}×{:.0} mm · coverage {:.1} %",
        s.tiles,
        fs.x,
        fs.y,
        s.coverage * 100.0
    )
}

/// `--layer-height` for the height check, refused outside 0 to 1 mm.
fn layer_height(layer: Option<f64>) -> Result<Option<f64>, Error> {
    match layer.filter(|h| !(*h > 0.0 && *h <= 1.0)) {
        Some(h) => Err(usage(
            "--layer-height",
            format!("--layer-height {h} is out of range"),
            "a layer height between 0 and 1 mm, e.g. 0.2",
        )),
        None => Ok(layer),
    }
}

/// The limits of a session's pattern, with `layer` (from
/// `--layer-height`) for the height check.
pub fn limits(s: &mut Session, layer: Option<f64>) -> Result<crate::check::Limits, Error> {
    let layer = layer_height(layer)?;
    s.located(|s| s.limits(layer))
}

/// The printability report of a session's design, with `layer` (from
/// `--layer-height`) for the height check.
pub fn report(s: &mut Session, layer: Option<f64>) -> Result<crate::check::Report, Error> {
    let layer = layer_height(layer)?;
    Ok(s.located(|s| s.checked(layer))?.1)
}

/// A progress bar on standard error, `what [####------] k/n`, drawn only
/// on a terminal and only for `min` steps or more; [`Progress::done`]
/// clears it.
pub struct Progress {
    bar: indicatif::ProgressBar,
    min: usize,
    tty: bool,
    shown: std::sync::Once,
}

impl Progress {
    /// A bar for `what` (indicatif), drawn on stderr once a job of at least
    /// `min` steps reports, and never when stderr is not a terminal.
    pub fn new(what: &'static str, min: usize) -> Progress {
        let bar =
            indicatif::ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::hidden());
        if let Ok(style) = indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len}") {
            bar.set_style(style.progress_chars("#>-"));
        }
        bar.set_message(what);
        Progress {
            bar,
            min,
            tty: std::io::stderr().is_terminal(),
            shown: std::sync::Once::new(),
        }
    }

    /// `k` of `n` steps done (from any thread).
    pub fn tick(&self, k: usize, n: usize) {
        if self.tty && n >= self.min {
            self.shown.call_once(|| {
                self.bar
                    .set_draw_target(indicatif::ProgressDrawTarget::stderr())
            });
            self.bar.set_length(n as u64);
            self.bar.set_position(k.min(n) as u64);
        }
    }

    /// Take the bar off the screen.
    pub fn done(&self) {
        self.bar.finish_and_clear();
    }
}

/// A bad command-line value.
pub fn usage(what: &str, message: String, help: &str) -> Error {
    Error::usage(what, message, help)
}

/// A command line clap refuses: its message, then one `help:` line in
/// place of clap's tips (whose `-- value` advice does not fit tessera's
/// options). Help and version requests print as clap prints them.
pub fn usage_error(e: clap::Error) -> u8 {
    use clap::error::{ContextKind, ContextValue, ErrorKind as K};
    if matches!(
        e.kind(),
        K::DisplayHelp | K::DisplayVersion | K::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = e.print();
        return 0;
    }
    let text = e.render().to_string();
    let strings = |k: ContextKind| match e.get(k) {
        Some(ContextValue::Strings(v)) => Some(v.join(", ")),
        Some(ContextValue::String(v)) => Some(v.clone()),
        _ => None,
    };
    let mut first = text
        .lines()
        .next()
        .unwrap_or("error: bad command line")
        .to_string();
    if e.kind() == K::MissingRequiredArgument
        && let Some(args) = strings(ContextKind::InvalidArg)
    {
        first = format!("{} {args}", first.trim_end());
    }
    let suggested =
        strings(ContextKind::SuggestedSubcommand).or(strings(ContextKind::SuggestedArg));
    let help = match (e.kind(), strings(ContextKind::ValidValue)) {
        (_, Some(v)) => format!("one of: {v}"),
        _ if suggested.is_some() => format!("did you mean {}?", suggested.unwrap_or_default()),
        (K::UnknownArgument, _) => {
            "`tessera <command> --help` lists each command's options".to_string()
        }
        (K::InvalidSubcommand, _) => "`tessera --help` lists the commands".to_string(),
        (K::MissingRequiredArgument, _) => {
            "add the missing option; `tessera <command> --help` shows them".to_string()
        }
        (K::ValueValidation, _) => {
            "a number, such as 0.2 (negative numbers are written -1)".to_string()
        }
        _ => "`tessera --help` shows the commands and `tessera <command> --help` their options"
            .to_string(),
    };
    eprintln!("{first}\n  help: {help}");
    2
}

/// The preview lines and the caption under them.
pub fn preview_text(
    s: &Session,
    b: &Built,
    motif: bool,
    marks: &[glam::DVec2],
    o: preview::Options,
) -> String {
    let mut out = String::new();
    for line in preview::of_built(b, motif, None, marks, o) {
        out.push_str(&line);
        out.push('\n');
    }
    out.push_str(&caption(s, b));
    out.push('\n');
    out
}

impl flags::RasterOpts {
    /// The raster's style and size: the terminal's, or the options', less
    /// `reserve` rows for the lines under it.
    pub fn options(&self, reserve: usize) -> preview::Options {
        let (tw, th) = terminal_size();
        preview::Options {
            style: if self.ascii {
                Style::Ascii
            } else {
                Style::Braille
            },
            cols: self.width.unwrap_or(tw),
            rows: self.height.unwrap_or(th).saturating_sub(reserve).max(1),
        }
    }
}

pub fn write_out(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_out_parts(path, &[bytes])
}

/// [`write_out`] of `parts` one after another.
pub fn write_out_parts(path: &Path, parts: &[&[u8]]) -> Result<(), Error> {
    if path == Path::new("-") {
        let mut out = std::io::stdout().lock();
        parts
            .iter()
            .try_for_each(|b| out.write_all(b))
            .map_err(|source| Error::Write {
                path: path.to_path_buf(),
                source,
            })
    } else {
        crate::files::write_atomic_parts(path, parts)
    }
}
