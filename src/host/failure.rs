//! A host's failures as the errors a user can act on: no answer (down,
//! refused, timed out, TLS, closed), or an answer that is not a success
//! (a key refused, too large, no room, a redirect), each naming the host
//! with what to do. The key is never in them.

use super::Kind;
use super::send::{Answer, CANCELLED, Client, json};
use crate::error::Error;

impl Client<'_> {
    /// The error of this host: `message`, and what to do.
    pub(super) fn fail(&self, message: impl Into<String>, help: impl Into<String>) -> Error {
        Error::Tool {
            tool: format!(
                "host {} ({} at {})",
                self.host.name,
                self.host.kind.name(),
                self.host.url
            ),
            message: message.into(),
            help: Some(help.into()),
        }
    }

    /// A transport failure (no answer) as the error a user can act on.
    pub(super) fn transport(&self, e: ureq::Error, doing: &str) -> Error {
        use std::io::ErrorKind as K;
        let url = &self.host.url;
        match e {
            ureq::Error::Io(io) if io.kind() == K::Interrupted && io.to_string() == CANCELLED => {
                Error::Interrupted(format!("{doing} stopped; the G-code file is as it was"))
            }
            ureq::Error::Io(io) if io.kind() == K::ConnectionRefused => self.fail(
                format!("{doing}: the connection was refused (nothing listens at {url})"),
                format!(
                    "is {} running, and is the port right? `tessera hosts` checks every host",
                    self.host.kind.name()
                ),
            ),
            ureq::Error::ConnectionFailed | ureq::Error::HostNotFound => self.fail(
                format!("{doing}: cannot reach {url}"),
                "check the address in hosts.toml and that the host is on the network (`tessera hosts`)",
            ),
            ureq::Error::Timeout(t) => {
                let connect = matches!(t, ureq::Timeout::Connect);
                let secs = if connect {
                    self.host.timeout.min(10.0)
                } else {
                    self.host.timeout
                };
                self.fail(
                    format!(
                        "{doing}: the host did not answer within {secs} s ({})",
                        if connect { "connecting" } else { "waiting for it" }
                    ),
                    if connect && url.starts_with("https://") {
                        "check that the host serves https (TLS) on that port: Moonraker serves plain http on 7125 and https only on its ssl_port"
                    } else {
                        "the host may be busy or the network slow: try again, or raise the host's timeout in hosts.toml"
                    },
                )
            }
            // (rustls's refusals, a certificate no one trusted among them,
            // come as data that cannot be read)
            ureq::Error::Io(ref io) if url.starts_with("https://") && io.kind() == K::InvalidData => {
                self.fail(
                    format!("{doing}: the secure connection (TLS) to {url} failed: {io}"),
                    "check that the host serves https on that port with a certificate this machine trusts, or use http:// on a trusted local network",
                )
            }
            ureq::Error::Tls(_) | ureq::Error::Rustls(_) | ureq::Error::Pem(_) | ureq::Error::TlsRequired => {
                self.fail(
                    format!("{doing}: the secure connection (TLS) to {url} failed: {e}"),
                    "check that the host serves https on that port with a certificate this machine trusts, or use http:// on a trusted local network",
                )
            }
            ureq::Error::Io(io)
                if matches!(
                    io.kind(),
                    K::ConnectionReset | K::ConnectionAborted | K::BrokenPipe | K::UnexpectedEof
                ) =>
            {
                self.fail(
                    format!("{doing}: the host closed the connection before it answered ({io})"),
                    "the host may have restarted or refused the size; the file on disk is whole: try again, and see the host's log",
                )
            }
            ureq::Error::Protocol(_) => self.fail(
                format!("{doing}: the host's answer is not HTTP ({e})"),
                "check that the url is the host's API address (Moonraker's port is 7125 by default) and not https on an http port",
            ),
            e => self.fail(
                format!("{doing}: {e}"),
                "check the host and the network (`tessera hosts`)",
            ),
        }
    }

    /// An answer that is not a success, as the error to show.
    pub(super) fn refused(&self, a: &Answer, doing: &str) -> Error {
        let said = server_message(&a.body);
        let said = if said.is_empty() {
            String::new()
        } else {
            format!(": {said}")
        };
        let (what, help): (String, String) = match a.status {
            // (OctoPrint takes a POST without a key for a browser's, and
            // refuses it for its missing CSRF token)
            s if s == 401 || s == 403 || (s == 400 && said.contains("CSRF")) => (
                format!("the host refused the request ({}{said})", a.status),
                match self.host.kind {
                    Kind::Moonraker => "the API key is missing or wrong: set api_key_env or api_key_file in hosts.toml to Moonraker's key (`/access/api_key`), or add this machine to [authorization] trusted_clients".into(),
                    Kind::Octoprint => "the API key is missing or wrong: set api_key_env or api_key_file in hosts.toml to a key from OctoPrint's Settings → Application Keys".into(),
                },
            ),
            413 => (
                format!("the host refused the file as too large (413{said})"),
                "raise the host's upload limit (Moonraker's [server] max_upload_size, nginx's client_max_body_size), or slice a smaller print".into(),
            ),
            507 => (
                format!("the host has no room for the file (507{said})"),
                "free space on the host (delete old G-code in Mainsail, Fluidd or OctoPrint), then upload again".into(),
            ),
            500 if doing.starts_with("uploading") => (
                format!("the host could not save the file (500{said})"),
                "the host's disk may be full: free space on it (delete old G-code in its file manager), then upload again".into(),
            ),
            300..=399 => (
                format!(
                    "the host answered with a redirect ({}) to {}",
                    a.status,
                    a.location.as_deref().unwrap_or("an address it did not give")
                ),
                "tessera does not follow redirects, so that the key and the file go only where hosts.toml says: put the address it redirects to in url".into(),
            ),
            404 => (
                format!("the host has no such API (404{said})"),
                format!(
                    "check that url is the {} API's address and kind = \"{}\" is the program it runs",
                    self.host.kind.name(),
                    match self.host.kind {
                        Kind::Moonraker => "moonraker",
                        Kind::Octoprint => "octoprint",
                    }
                ),
            ),
            s => (
                format!("the host answered {s}{said}"),
                "see the host's log for why".into(),
            ),
        };
        self.fail(format!("{doing}: {what}"), help)
    }
}

/// The message a host's error body carries, if any: Moonraker's
/// `{"error": {"message": …}}`, OctoPrint's `{"error": …}`, or a short
/// text.
fn server_message(body: &str) -> String {
    if let Some(v) = json(body) {
        let m = v
            .pointer("/error/message")
            .or_else(|| v.get("error"))
            .or_else(|| v.get("message"));
        if let Some(s) = m.and_then(|x| x.as_str()) {
            return s.chars().take(200).collect();
        }
    }
    let t = body.trim();
    if t.len() <= 200 && !t.contains('<') {
        t.to_string()
    } else {
        String::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_host_message_is_taken_from_its_json() {
        assert_eq!(
            server_message(r#"{"error": {"code": 401, "message": "Unauthorized"}}"#),
            "Unauthorized"
        );
        assert_eq!(server_message(r#"{"error": "Forbidden"}"#), "Forbidden");
        assert_eq!(server_message("<html>long page</html>"), "");
    }
}
