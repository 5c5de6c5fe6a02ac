//! Sending the written G-code to a printer host from the slicing screen
//! (`s`): the upload runs on a thread of its own, its progress and the
//! host's answer on the status line; the keys never wait for it, and Esc
//! stops it.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, mpsc};

use super::{App, Mode, Purpose};

/// An upload under way.
pub struct Upload {
    pub host: String,
    pub file: PathBuf,
    rx: mpsc::Receiver<Result<String, String>>,
    cancel: Arc<AtomicBool>,
    sent: Arc<AtomicU64>,
    total: Arc<AtomicU64>,
}

impl Upload {
    /// Bytes sent of the total (0 of 0 before the first).
    pub fn progress(&self) -> (u64, u64) {
        (
            self.sent.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        )
    }
}

impl App {
    /// `s` on the slicing screen: the host to send to asked for (the
    /// first named, ready to take Enter), once the slice is written.
    pub(super) fn ask_host(&mut self) {
        if self.slice.upload.is_some() {
            self.say_error("an upload is under way: Esc stops it");
            return;
        }
        if self.slice.written.is_none() {
            self.say_error("write the G-code first (w), then send it (s)");
            return;
        }
        match crate::host::discover() {
            Ok(hosts) if hosts.is_empty() => self.say_error(
                "no printer hosts: name one in ~/.config/tessera/hosts.toml (the README's \"Printing through a host\")",
            ),
            Ok(hosts) => {
                self.slice.hosts = hosts.iter().map(|h| h.name.clone()).collect();
                self.mode = Mode::Input {
                    purpose: Purpose::Host,
                    buf: hosts[0].name.clone(),
                    error: None,
                };
            }
            Err(e) => self.say_error(format!("hosts.toml: {e}")),
        }
    }

    /// The written G-code sent to the host called `name`, in the
    /// background. An unknown name or an unreadable key is refused at
    /// once (the prompt stays, with the reason).
    pub(super) fn send_gcode(&mut self, name: &str) -> Result<(), String> {
        let Some(file) = self.slice.written.clone() else {
            return Err("write the G-code first (w)".into());
        };
        let hosts = crate::host::discover().map_err(|e| e.to_string())?;
        let host = crate::host::find(&hosts, name, "host")
            .map_err(|e| e.to_string().replace('\n', " "))?
            .clone();
        host.api_key()
            .map_err(|e| e.to_string().replace('\n', " "))?;
        let (tx, rx) = mpsc::channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let sent = Arc::new(AtomicU64::new(0));
        let total = Arc::new(AtomicU64::new(0));
        let (c, s, t, f) = (cancel.clone(), sent.clone(), total.clone(), file.clone());
        std::thread::spawn(move || {
            let tick = |k: u64, n: u64| {
                s.store(k, Ordering::Relaxed);
                t.store(n, Ordering::Relaxed);
            };
            let r = crate::host::Client::new(&host)
                .and_then(|cl| cl.upload(&f, false, &tick, &c))
                .map(|done| {
                    // (one line of an 80-column screen)
                    format!(
                        "sent {} to {}: {:.1} MB, {} checked by the host",
                        f.file_name().map_or(f.display().to_string(), |n| n
                            .to_string_lossy()
                            .into_owned()),
                        host.name,
                        done.size as f64 / 1e6,
                        if done.checksum_checked {
                            "SHA-256"
                        } else {
                            "size"
                        }
                    )
                })
                .map_err(|e| e.to_string().replace("\n  help:", " · help:"));
            let _ = tx.send(r);
        });
        self.slice.upload = Some(Upload {
            host: name.to_string(),
            file,
            rx,
            cancel,
            sent,
            total,
        });
        self.say(format!("sending to {name} ... (Esc stops it)"));
        Ok(())
    }

    /// Esc while an upload runs: it stops (true), the screen stays. The
    /// thread is let go at once: it sends nothing more (a request it
    /// waits on ends with the host's timeout, and no upload follows it).
    pub(super) fn stop_upload(&mut self) -> bool {
        match self.slice.upload.take() {
            Some(u) => {
                u.cancel.store(true, Ordering::Relaxed);
                self.say(format!(
                    "upload to {} stopped; {} is as it was",
                    u.host,
                    u.file
                        .file_name()
                        .map_or(u.file.display().to_string(), |n| n
                            .to_string_lossy()
                            .into_owned())
                ));
                true
            }
            None => false,
        }
    }

    /// The upload's progress and end, for [`App::poll`]. True when the
    /// screen changed.
    pub(super) fn poll_upload(&mut self) -> bool {
        let Some(u) = &self.slice.upload else {
            return false;
        };
        match u.rx.try_recv() {
            Ok(r) => {
                self.slice.upload = None;
                match r {
                    Ok(line) => self.say(line),
                    Err(e) => self.say_error(format!("not sent: {e}")),
                }
                true
            }
            Err(mpsc::TryRecvError::Empty) => {
                let (k, n) = u.progress();
                if !u.cancel.load(Ordering::Relaxed) && n > 0 {
                    let line = format!(
                        "sending to {}: {:.0} % of {:.1} MB (Esc stops it)",
                        u.host,
                        100.0 * k as f64 / n as f64,
                        n as f64 / 1e6
                    );
                    if self.status.as_ref().is_none_or(|s| s.0 != line) {
                        self.say(line);
                        return true;
                    }
                }
                false
            }
            Err(mpsc::TryRecvError::Disconnected) => {
                self.slice.upload = None;
                self.say_error("the upload stopped unexpectedly");
                true
            }
        }
    }
}
