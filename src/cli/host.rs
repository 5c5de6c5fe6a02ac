//! `tessera hosts`, `tessera upload` and `slice --upload`: G-code sent to
//! a printer host ([`crate::host`]).

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use super::flags::{HostsArgs, UploadArgs};
use super::{Outcome, Progress};
use crate::error::Error;
use crate::host::{self, Client, Host};

/// The host called `name` in the hosts files, its key readable (checked
/// now, so that a slice does not run for nothing).
pub fn named(name: &str, flag: &str) -> Result<Host, Error> {
    let hosts = host::discover()?;
    let h = host::find(&hosts, name, flag)?.clone();
    h.api_key()?;
    Ok(h)
}

/// `file` sent to `h` with a progress bar (Ctrl-C stops it), and the line
/// that says what the host holds now.
pub fn send(h: &Host, file: &Path, start: bool) -> Result<String, Error> {
    let client = Client::new(h)?;
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, stop.clone())
            .map_err(|e| Error::Internal(format!("cannot watch for signals: {e}")))?;
    }
    let bar = Progress::new("uploading (bytes)", 1);
    let tick = |k: u64, n: u64| bar.tick(k as usize, n as usize);
    let sent = client.upload(file, start, &tick, &stop);
    bar.done();
    let sent = sent?;
    Ok(format!(
        "sent {} to {} ({} at {}): {} bytes, {}{}\n",
        file.display(),
        h.name,
        h.kind.name(),
        h.url,
        sent.size,
        if sent.checksum_checked {
            "its SHA-256 checked by the host"
        } else {
            "its size checked"
        },
        if sent.started {
            format!("; printing {}", sent.name)
        } else {
            format!("; as {}", sent.name)
        }
    ))
}

/// `tessera upload`.
pub fn upload(a: UploadArgs) -> Result<Outcome, Error> {
    let h = named(&a.host, "--host")?;
    if !a.file.is_file() {
        return Err(Error::Read {
            path: a.file.clone(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    Ok(Outcome::text(send(&h, &a.file, a.start)?))
}

/// `tessera hosts`: each host, where it comes from, where its key comes
/// from, and (unless `--offline`) what it answers.
pub fn hosts(a: HostsArgs) -> Result<Outcome, Error> {
    let hosts = host::discover()?;
    if hosts.is_empty() {
        let files: Vec<String> = host::search_files()
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        return Ok(Outcome::text(format!(
            "no printer hosts: none of {} names one\n  help: write [hosts.NAME] with kind = \"moonraker\" or \"octoprint\" and url; the README's \"Printing through a host\" shows how\n",
            files.join(", ")
        )));
    }
    let mut out = String::new();
    let mut unreachable = 0;
    for h in &hosts {
        let key = match &h.key {
            host::KeyFrom::None => "no key".to_string(),
            host::KeyFrom::Env(v) => format!("key from ${v}"),
            host::KeyFrom::File(p) => format!("key from {}", p.display()),
        };
        out.push_str(&format!(
            "{}  {} at {}  ({key}; from {})\n",
            h.name,
            h.kind.name(),
            h.url,
            h.origin
        ));
        if a.offline {
            continue;
        }
        let said = Client::new(h).and_then(|c| c.status());
        match said {
            Ok(s) => out.push_str(&format!(
                "  reachable: {}; {}\n",
                s.server,
                s.not_ready
                    .map_or("its printer is ready".into(), |w| format!(
                        "not ready to print: {w}"
                    ))
            )),
            Err(e) => {
                unreachable += 1;
                let text = e.to_string();
                let mut lines = text.lines();
                let first = lines.next().unwrap_or("");
                let first = first.split_once(": ").map_or(first, |(_, m)| m);
                // (reached but refusing, as with a wrong key, is as
                // unusable as not reached)
                let what = if first.contains("refused the request") {
                    "refused"
                } else {
                    "unreachable"
                };
                out.push_str(&format!("  {what}: {first}\n"));
                for l in lines {
                    out.push_str(&format!("  {}\n", l.trim_start()));
                }
            }
        }
    }
    Ok(Outcome {
        out,
        code: if unreachable > 0 { 3 } else { 0 },
    })
}
