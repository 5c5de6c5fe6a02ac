//! The terminal loop: raw mode and the alternate screen, keys in, frames
//! out, background results polled between keys.
//!
//! The terminal is restored on every way out: a normal quit, an error, a
//! panic (ratatui's hook), and SIGTERM or SIGHUP (a dropped SSH link),
//! which set a flag the loop checks at least every 50 ms. Every change is
//! already in the recovery file by then, so stopping loses nothing.
//!
//! A terminal can also vanish with no signal at all (its tmux server
//! killed, a pty closed under a detached process): reads then return
//! nothing forever, and crossterm's poll spins on them without returning
//! to the loop. A watchdog thread looks for the hang-up on stdin every
//! 200 ms, sets the same flag, and ends the process itself if the loop has
//! not ended half a second later.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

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
    let done = Arc::new(AtomicBool::new(false));
    watchdog(stop.clone(), done.clone());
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
            let wait = if app.slice.running.is_some() || app.slice.measuring.is_some() {
                BUSY_WAIT
            } else {
                IDLE_WAIT
            };
            if event::poll(wait)? {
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
    done.store(true, Ordering::SeqCst);
    ratatui::try_restore().ok();
    result.map_err(|e| Error::Internal(format!("terminal: {e}")))
}

/// How long the loop waits for a key before it looks at the background
/// work again, while a slice or its fill measure is on the way: a finished
/// slice is on screen within this, and the progress bar moves at this
/// rate (40 a second, each redraw sending only the cells that changed).
const BUSY_WAIT: Duration = Duration::from_millis(25);
/// The same, otherwise: checks and metrics are shown within this.
const IDLE_WAIT: Duration = Duration::from_millis(50);

/// How long the loop may take to end once the terminal has hung up, or a
/// signal has asked it to, before the watchdog ends the process. A signal
/// leaves a working terminal, which the loop restores, so it gets longer.
const HANGUP_GRACE: Duration = Duration::from_millis(500);
const SIGNAL_GRACE: Duration = Duration::from_secs(3);

/// Start the thread that ends the editor when its terminal goes away (see
/// the module's notes); `done` says the loop has ended by itself.
fn watchdog(stop: Arc<AtomicBool>, done: Arc<AtomicBool>) {
    // stdin that is not a terminal is not where the keys come from
    // (crossterm opens /dev/tty then), so its end means nothing; asked
    // once, as a hung-up terminal may no longer say it is one
    // SAFETY: isatty only reads the descriptor's state
    let tty = unsafe { libc::isatty(libc::STDIN_FILENO) } == 1;
    let spawned = std::thread::Builder::new()
        .name("terminal-watch".into())
        .spawn(move || {
            let mut since: Option<(Instant, Duration)> = None;
            loop {
                std::thread::sleep(Duration::from_millis(200));
                if done.load(Ordering::SeqCst) {
                    return;
                }
                if since.is_none() {
                    if tty && hung_up() {
                        stop.store(true, Ordering::SeqCst);
                        since = Some((Instant::now(), HANGUP_GRACE));
                    } else if stop.load(Ordering::SeqCst) {
                        since = Some((Instant::now(), SIGNAL_GRACE));
                    }
                }
                if let Some((t, grace)) = since
                    && t.elapsed() >= grace
                    && !done.load(Ordering::SeqCst)
                {
                    // the loop is stuck reading a terminal that is gone;
                    // restoring it is best effort, the edits are on disk;
                    // a slice's G-code goes (no destructor runs past here)
                    ratatui::try_restore().ok();
                    crate::files::remove_scratch();
                    std::process::exit(129);
                }
            }
        });
    // without the watchdog the editor still runs, as it did before it
    drop(spawned);
}

/// Whether stdin's terminal has hung up (its other end closed).
fn hung_up() -> bool {
    let mut fd = libc::pollfd {
        fd: libc::STDIN_FILENO,
        events: 0,
        revents: 0,
    };
    // SAFETY: one valid pollfd, a zero timeout
    let n = unsafe { libc::poll(&mut fd, 1, 0) };
    n > 0 && fd.revents & (libc::POLLHUP | libc::POLLERR | libc::POLLNVAL) != 0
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
