//! The terminal loop: raw mode and the alternate screen, keys in, frames
//! out, background results polled between keys.
//!
//! The terminal is restored on every way out: a normal quit, an error, a
//! panic (ratatui's hook), and SIGTERM or SIGHUP (a dropped SSH link),
//! which set a flag the loop checks at least every 50 ms. Every change is
//! already in the recovery file by then, so stopping loses nothing.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use crossterm::event::{self, Event, KeyEventKind};

use super::app::App;
use super::view::{Theme, draw};
use crate::error::{Error, Result};

/// Run the editor until the user quits.
pub fn run(mut app: App) -> Result<()> {
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGHUP] {
        signal_hook::flag::register(sig, stop.clone())
            .map_err(|e| Error::Internal(format!("cannot watch for signals: {e}")))?;
    }
    let theme = Theme::from_env();
    let mut terminal = ratatui::try_init()
        .map_err(|e| Error::Internal(format!("cannot open the terminal: {e}")))?;
    let result = (|| -> std::io::Result<()> {
        let mut redraw = true;
        while !app.quit && !App::interrupted(&stop) {
            if redraw {
                terminal.draw(|f| draw(f, &app, theme))?;
            }
            redraw = false;
            let wait = if app.slice.running.is_some() { 100 } else { 50 };
            if event::poll(Duration::from_millis(wait))? {
                // take every waiting key before drawing again
                loop {
                    match event::read()? {
                        Event::Key(k) if k.kind != KeyEventKind::Release => app.key(k),
                        Event::Resize(..) => {}
                        _ => {}
                    }
                    redraw = true;
                    if app.quit || !event::poll(Duration::ZERO)? {
                        break;
                    }
                }
            }
            redraw |= app.poll();
        }
        Ok(())
    })();
    ratatui::try_restore().ok();
    result.map_err(|e| Error::Internal(format!("terminal: {e}")))
}

/// Open the editor on a pattern file (or the default), with its recovery
/// file.
pub fn open(path: Option<PathBuf>) -> Result<App> {
    let loaded = match &path {
        // a new file starts from the default pattern
        Some(p) if !p.exists() => crate::pattern::load::load(None)?,
        Some(p) => crate::pattern::load::load(Some(p))?,
        None => crate::pattern::load::load(None)?,
    };
    let rec = super::recovery::path_for(path.as_deref());
    // a pattern that validates but does not build: its problem located
    let mut app = App::new(loaded.pattern.clone(), path.clone(), Some(rec))
        .map_err(|p| loaded.source.error(&[p], Some(&loaded.pattern)))?;
    app.saved_text = Some(loaded.source.text.clone());
    // an edit waits for its build about two frames, then goes on with the
    // last design on screen
    app.build_wait = Some(Duration::from_millis(100));
    if let Some(p) = &path
        && !p.exists()
    {
        app.status = Some((
            format!(
                "new file {}: starts from the default pattern; s saves it",
                p.display()
            ),
            super::app::Level::Info,
        ));
    }
    Ok(app)
}
