//! Talking to a host over HTTP (ureq, with rustls for `https`): whether
//! it is there and its printer ready, an upload streamed from the file
//! with its SHA-256 and then checked, and the start of a print. Every
//! failure is an [`Error::Tool`] (exit code 3) that names the host and
//! says what to do (`failure.rs`); the file on disk is never touched.

use std::io::Read;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use super::{Host, Kind};
use crate::error::{Error, Result};

/// A client for one host, its key read.
pub struct Client<'a> {
    pub(super) host: &'a Host,
    key: Option<String>,
    agent: ureq::Agent,
}

/// What a host says of itself.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Status {
    /// The server, with its version where it says it.
    pub server: String,
    /// Why its printer cannot start a print now, if it cannot.
    pub not_ready: Option<String>,
}

/// An upload done.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sent {
    /// The file's name on the host.
    pub name: String,
    /// Bytes, as the host counts them (equal to the file's).
    pub size: u64,
    /// The host checked the file's SHA-256 (Moonraker does).
    pub checksum_checked: bool,
    /// The print was started.
    pub started: bool,
}

/// An answer from the host: its status code and its body.
pub struct Answer {
    pub status: u16,
    pub body: String,
    /// Where a redirect points.
    pub location: Option<String>,
}

/// The most of a host's answer read, bytes (its JSON is small; a server
/// that sends more is not a printer host).
const MOST_ANSWER: u64 = 1 << 20;

/// The slowest upload allowed before a stalled one is given up: no byte
/// may wait longer than the host's timeout to be taken.
fn agent(h: &Host) -> ureq::Agent {
    let t = Duration::from_secs_f64(h.timeout);
    ureq::Agent::config_builder()
        .timeout_connect(Some(t.min(Duration::from_secs(10))))
        .timeout_per_read(Some(t))
        .timeout_per_write(Some(t))
        // a redirect is reported, not followed: the key and the file go
        // only where hosts.toml says
        .max_redirects(0)
        .http_status_as_error(false)
        .proxy(None)
        .user_agent(concat!("tessera/", env!("CARGO_PKG_VERSION")))
        .build()
        .into()
}

impl<'a> Client<'a> {
    /// A client of `host`, with its API key read (a key that cannot be
    /// read is bad input, exit code 2).
    pub fn new(host: &'a Host) -> Result<Client<'a>> {
        Ok(Client {
            host,
            key: host.api_key()?,
            agent: agent(host),
        })
    }

    /// The request to `path` with the key in its header.
    fn request(&self, method: &str, path: &str) -> ureq::RequestBuilder<ureq::typestate::WithBody> {
        let url = format!("{}{path}", self.host.url);
        let mut r = match method {
            "PUT" => self.agent.put(&url),
            _ => self.agent.post(&url),
        };
        if let Some(k) = &self.key {
            r = r.header("X-Api-Key", k);
        }
        r
    }

    fn get(&self, path: &str) -> ureq::RequestBuilder<ureq::typestate::WithoutBody> {
        let mut r = self.agent.get(&format!("{}{path}", self.host.url));
        if let Some(k) = &self.key {
            r = r.header("X-Api-Key", k);
        }
        r
    }

    /// An answer's status and body (read to at most [`MOST_ANSWER`]).
    pub(super) fn answer(
        &self,
        r: std::result::Result<ureq::http::Response<ureq::Body>, ureq::Error>,
        doing: &str,
    ) -> Result<Answer> {
        let mut r = r.map_err(|e| self.transport(e, doing))?;
        let status = r.status().as_u16();
        let location = r
            .headers()
            .get("location")
            .and_then(|v| v.to_str().ok())
            .map(str::to_string);
        let body = r
            .body_mut()
            .with_config()
            .limit(MOST_ANSWER)
            .read_to_string()
            .unwrap_or_default();
        Ok(Answer {
            status,
            body,
            location,
        })
    }

    /// Whether the host is there, what it runs and whether its printer is
    /// ready to start a print.
    pub fn status(&self) -> Result<Status> {
        let doing = "asking for the host's state";
        match self.host.kind {
            Kind::Moonraker => {
                let v = self.get_json("/server/info", doing)?;
                let r = v.get("result").unwrap_or(&v);
                let state = r
                    .get("klippy_state")
                    .and_then(|x| x.as_str())
                    .unwrap_or("unknown");
                let version = r
                    .get("moonraker_version")
                    .and_then(|x| x.as_str())
                    .unwrap_or("");
                Ok(Status {
                    server: format!("Moonraker {version}").trim().to_string(),
                    not_ready: (state != "ready").then(|| format!("Klipper is {state}")),
                })
            }
            Kind::Octoprint => {
                let v = self.get_json("/api/version", doing)?;
                let server = v
                    .get("text")
                    .and_then(|x| x.as_str())
                    .unwrap_or("OctoPrint")
                    .to_string();
                let p = self.answer(self.get("/api/printer").call(), doing)?;
                let not_ready = match p.status {
                    200 => {
                        let v = json(&p.body).unwrap_or_default();
                        let st = v.pointer("/state/text").and_then(|x| x.as_str());
                        let ready = v
                            .pointer("/state/flags/ready")
                            .and_then(|x| x.as_bool())
                            .unwrap_or(false);
                        (!ready).then(|| format!("the printer is {}", st.unwrap_or("not ready")))
                    }
                    409 => Some("the printer is not connected".into()),
                    _ => return Err(self.refused(&p, doing)),
                };
                Ok(Status { server, not_ready })
            }
        }
    }

    /// GET `path`: its JSON, or why there is none.
    fn get_json(&self, path: &str, doing: &str) -> Result<serde_json::Value> {
        let a = self.answer(self.get(path).call(), doing)?;
        if a.status != 200 {
            return Err(self.refused(&a, doing));
        }
        json(&a.body).ok_or_else(|| self.not_json(doing))
    }

    fn not_json(&self, doing: &str) -> Error {
        self.fail(
            format!("{doing}: the host's answer is not the JSON of a printer host"),
            format!("check that url points at {}'s API", self.host.kind.name()),
        )
    }

    /// `file` uploaded (streamed from disk, its progress given to
    /// `progress` as bytes sent of the total), checked, and the print
    /// started when `start` is set and the printer is ready (refused,
    /// before anything is sent, when it is not). `cancel` stops it.
    pub fn upload(
        &self,
        file: &Path,
        start: bool,
        progress: &(dyn Fn(u64, u64) + Sync),
        cancel: &AtomicBool,
    ) -> Result<Sent> {
        let name = file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "tessera.gcode".into());
        let doing = format!("uploading {name}");
        let read_err = |e: std::io::Error| Error::Read {
            path: file.to_path_buf(),
            source: e,
        };
        let stopped =
            || Error::Interrupted(format!("{doing} stopped; the G-code file is as it was"));
        if start && let Some(why) = self.status()?.not_ready {
            return Err(self.fail(
                format!("not starting {name}: {why}; nothing was sent"),
                match self.host.kind {
                    Kind::Moonraker => "turn the printer on and bring Klipper up (FIRMWARE_RESTART in Mainsail or Fluidd), then send again; without --start the file is only uploaded",
                    Kind::Octoprint => "turn the printer on and connect it in OctoPrint's Connection panel, then send again; without --start the file is only uploaded",
                },
            ));
        }
        let size = std::fs::metadata(file).map_err(read_err)?.len();
        if self.host.kind == Kind::Moonraker {
            self.room_for(size, &name)?;
        }
        let checksum = sha256_of(file, cancel).map_err(|e| {
            if e.to_string() == CANCELLED {
                stopped()
            } else {
                read_err(e)
            }
        })?;
        let fields: Vec<(&str, &str)> = match (self.host.kind, start) {
            (Kind::Moonraker, _) => vec![("root", "gcodes"), ("checksum", &checksum)],
            (Kind::Octoprint, true) => vec![("select", "true"), ("print", "true")],
            (Kind::Octoprint, false) => Vec::new(),
        };
        // (stopped while the host was asked: nothing is sent)
        if cancel.load(Ordering::Relaxed) {
            return Err(stopped());
        }
        let f = std::fs::File::open(file).map_err(read_err)?;
        let a = self.post_file(f, size, &name, &fields, progress, cancel, &doing)?;
        let v = json(&a.body).unwrap_or_default();
        let (remote, told) = self.held(&v, &name, size, &doing)?;
        let started = match (self.host.kind, start) {
            (Kind::Moonraker, true) => {
                let doing = format!("starting {remote}");
                let q = format!("/printer/print/start?filename={}", escape(&remote));
                let a = self.answer(self.request("POST", &q).send_empty(), &doing)?;
                if a.status != 200 {
                    return Err(self.refused(&a, &doing));
                }
                true
            }
            (Kind::Octoprint, true) => v
                .get("print_started")
                .and_then(|x| x.as_bool())
                .unwrap_or(true),
            (_, false) => false,
        };
        Ok(Sent {
            name: remote,
            size: told,
            checksum_checked: self.host.kind == Kind::Moonraker,
            started,
        })
    }

    /// The file posted as a multipart form after `fields`, streamed from
    /// disk with its length known; the host's answer, a success.
    #[allow(clippy::too_many_arguments)]
    fn post_file(
        &self,
        f: std::fs::File,
        size: u64,
        name: &str,
        fields: &[(&str, &str)],
        progress: &(dyn Fn(u64, u64) + Sync),
        cancel: &AtomicBool,
        doing: &str,
    ) -> Result<Answer> {
        let boundary = boundary();
        let (head, tail) = multipart(&boundary, fields, name);
        let total = head.len() as u64 + size + tail.len() as u64;
        let mut body = Counting {
            inner: std::io::Cursor::new(head)
                .chain(f)
                .chain(std::io::Cursor::new(tail)),
            sent: 0,
            total,
            progress,
            cancel,
        };
        let path = match self.host.kind {
            Kind::Moonraker => "/server/files/upload",
            Kind::Octoprint => "/api/files/local",
        };
        let r = self
            .request("POST", path)
            .header(
                "Content-Type",
                format!("multipart/form-data; boundary={boundary}"),
            )
            .header("Content-Length", total.to_string())
            .send(ureq::SendBody::from_reader(&mut body));
        let a = self.answer(r, doing)?;
        if !(200..300).contains(&a.status) {
            return Err(self.refused(&a, doing));
        }
        Ok(a)
    }

    /// The name the host keeps the upload under and its size there, from
    /// the upload's answer `v` (Moonraker's item) or else asked for
    /// (OctoPrint's file), checked against the `size` sent.
    fn held(
        &self,
        v: &serde_json::Value,
        name: &str,
        size: u64,
        doing: &str,
    ) -> Result<(String, u64)> {
        let item = v.get("result").unwrap_or(v).get("item");
        let remote = item
            .and_then(|i| i.get("path"))
            .and_then(|x| x.as_str())
            .or_else(|| v.pointer("/files/local/name").and_then(|x| x.as_str()))
            .unwrap_or(name)
            .to_string();
        let told = match item.and_then(|i| i.get("size")).and_then(|x| x.as_u64()) {
            Some(s) => Some(s),
            None => self.remote_size(&remote, doing)?,
        };
        let Some(told) = told else {
            return Err(self.fail(
                format!("{doing}: the host took the file but does not say how big it is, so it cannot be checked"),
                "see the file in the host's file list; its size should be the local file's",
            ));
        };
        if told != size {
            return Err(self.fail(
                format!("{doing}: the host holds {told} bytes of the file's {size}"),
                "the upload was cut short: send it again",
            ));
        }
        Ok((remote, told))
    }

    /// A Moonraker's limits, asked before the upload so that a file it
    /// cannot take is not sent: its largest upload (`[server]
    /// max_upload_size`; past it Moonraker drops the connection without
    /// an answer) and the room left on its G-code disk (a full disk
    /// leaves a cut-off file there). A host that does not say is not
    /// refused.
    fn room_for(&self, size: u64, name: &str) -> Result<()> {
        let doing = format!("uploading {name}");
        const MB: f64 = 1024.0 * 1024.0;
        let a = self.answer(self.get("/server/config").call(), &doing)?;
        if matches!(a.status, 300..=399 | 401 | 403) {
            return Err(self.refused(&a, &doing));
        }
        let most = json(&a.body).and_then(|v| {
            v.pointer("/result/config/server/max_upload_size")
                .and_then(|x| x.as_f64())
        });
        if let Some(mb) = most
            && (size as f64) > mb * MB
        {
            return Err(self.fail(
                format!(
                    "{doing}: the file is {:.1} MB and the host takes at most {mb} MB (too large, 413); nothing was sent",
                    size as f64 / MB
                ),
                "raise max_upload_size in the [server] section of the host's moonraker.conf, or slice a smaller print",
            ));
        }
        let a = self.answer(
            self.get("/server/files/directory?path=gcodes&extended=false")
                .call(),
            &doing,
        )?;
        let free = json(&a.body).and_then(|v| {
            v.pointer("/result/disk_usage/free")
                .and_then(|x| x.as_u64())
        });
        if let Some(free) = free
            && free < size
        {
            return Err(self.fail(
                format!(
                    "{doing}: the host's disk has {:.1} MB free and the file is {:.1} MB; nothing was sent",
                    free as f64 / MB,
                    size as f64 / MB
                ),
                "free space on the host (delete old G-code in Mainsail or Fluidd), then upload again",
            ));
        }
        Ok(())
    }

    /// The size OctoPrint reports of `name` (None when it reports none).
    fn remote_size(&self, name: &str, doing: &str) -> Result<Option<u64>> {
        let a = self.answer(
            self.get(&format!("/api/files/local/{}", escape(name)))
                .call(),
            doing,
        )?;
        if a.status != 200 {
            return Ok(None);
        }
        Ok(json(&a.body).and_then(|v| v.get("size").and_then(|x| x.as_u64())))
    }
}

pub(super) fn json(body: &str) -> Option<serde_json::Value> {
    serde_json::from_str(body).ok()
}

/// A file name in a URL's path or query: every byte but the unreserved
/// ones percent-encoded.
fn escape(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(char::from(b));
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// The text of a cancelled upload's error.
pub(super) const CANCELLED: &str = "cancelled";

/// A multipart boundary that no G-code line holds: G-code is text in
/// lines, and the boundary follows a line break inside it only as
/// `--tessera-…`, which no command starts with.
fn boundary() -> String {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    format!(
        "tessera-{:032x}",
        t ^ (u128::from(std::process::id()) << 64)
    )
}

/// The body around the file: its form fields and the file's part header,
/// then the end.
fn multipart(boundary: &str, fields: &[(&str, &str)], file_name: &str) -> (Vec<u8>, Vec<u8>) {
    let mut head = String::new();
    for (k, v) in fields {
        head.push_str(&format!(
            "--{boundary}\r\nContent-Disposition: form-data; name=\"{k}\"\r\n\r\n{v}\r\n"
        ));
    }
    // a name with a quote, a backslash or a line break would end the
    // header: those become `_`
    let safe: String = file_name
        .chars()
        .map(|c| {
            if c == '"' || c == '\\' || c.is_control() {
                '_'
            } else {
                c
            }
        })
        .collect();
    head.push_str(&format!(
        "--{boundary}\r\nContent-Disposition: form-data; name=\"file\"; filename=\"{safe}\"\r\nContent-Type: application/octet-stream\r\n\r\n"
    ));
    (
        head.into_bytes(),
        format!("\r\n--{boundary}--\r\n").into_bytes(),
    )
}

/// The SHA-256 of a file, in lowercase hex, read a megabyte at a time.
fn sha256_of(p: &Path, cancel: &AtomicBool) -> std::io::Result<String> {
    use sha2::Digest;
    let mut f = std::fs::File::open(p)?;
    let mut h = sha2::Sha256::new();
    let mut buf = vec![0u8; 1 << 20];
    loop {
        if cancel.load(Ordering::Relaxed) {
            return Err(std::io::Error::new(
                std::io::ErrorKind::Interrupted,
                CANCELLED,
            ));
        }
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
    }
    Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// A body that counts what is read of it and stops when cancelled.
struct Counting<'p, R> {
    inner: R,
    sent: u64,
    total: u64,
    progress: &'p (dyn Fn(u64, u64) + Sync),
    cancel: &'p AtomicBool,
}

impl<R: Read> Read for Counting<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.cancel.load(Ordering::Relaxed) {
            return Err(std::io::Error::new(
                std::io::ErrorKind::Interrupted,
                CANCELLED,
            ));
        }
        let n = self.inner.read(buf)?;
        self.sent += n as u64;
        (self.progress)(self.sent, self.total);
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_multipart_body_frames_the_file_with_its_fields() {
        let (head, tail) = multipart("B", &[("root", "gcodes")], "a\"b.gcode");
        let head = String::from_utf8(head).unwrap();
        assert!(
            head.starts_with(
                "--B\r\nContent-Disposition: form-data; name=\"root\"\r\n\r\ngcodes\r\n"
            )
        );
        assert!(
            head.ends_with(
                "filename=\"a_b.gcode\"\r\nContent-Type: application/octet-stream\r\n\r\n"
            )
        );
        assert_eq!(tail, b"\r\n--B--\r\n");
    }

    #[test]
    fn names_in_urls_are_escaped() {
        assert_eq!(escape("a b/ü.gcode"), "a%20b/%C3%BC.gcode");
    }
}
