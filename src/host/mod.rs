//! Printer hosts: where G-code is sent to be printed. A host is a
//! Moonraker (Klipper's API server, behind Mainsail or Fluidd) or an
//! OctoPrint, named in a `hosts.toml`:
//!
//! ```toml
//! [hosts.workshop]
//! kind = "moonraker"                 # or "octoprint"
//! url = "http://printer.local:7125"
//! api_key_env = "WORKSHOP_KEY"       # or api_key_file = "~/.config/tessera/workshop.key"
//! ```
//!
//! The files are read as the profiles' folders are, later ones winning
//! by name: `hosts.toml` in the working directory, then
//! `$XDG_CONFIG_HOME/tessera/hosts.toml` (or `~/.config/tessera/hosts.toml`),
//! then the file `$TESSERA_HOSTS` names. An API key is never written in
//! the file itself: it comes from an environment variable or from a file
//! only its owner can read, and it goes nowhere but into the request's
//! header (not into a message, a log or the G-code). [`Client`] asks a
//! host for its state and uploads to it.

mod failure;
mod send;

pub use send::{Answer, Client, Sent, Status};

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Diagnostic, Error, Result};

/// The kind of program a host runs: what its API is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    Moonraker,
    Octoprint,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Moonraker => "Moonraker",
            Kind::Octoprint => "OctoPrint",
        }
    }
}

/// Where a host's API key comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum KeyFrom {
    /// No key: the host trusts this machine (Moonraker's trusted clients).
    None,
    /// The environment variable of this name.
    Env(String),
    /// The file at this path, readable by its owner only.
    File(PathBuf),
}

/// One printer host.
#[derive(Clone, Debug)]
pub struct Host {
    pub name: String,
    pub kind: Kind,
    /// The API's base address, without a trailing `/`.
    pub url: String,
    pub key: KeyFrom,
    /// Seconds a request may take to answer (an upload: to send each
    /// part of the file), by default [`DEFAULT_TIMEOUT`].
    pub timeout: f64,
    /// The file it was read from.
    pub origin: String,
}

/// Seconds a host has to answer, by default.
pub const DEFAULT_TIMEOUT: f64 = 30.0;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    #[serde(default)]
    hosts: BTreeMap<String, Entry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    kind: Kind,
    url: String,
    api_key_env: Option<String>,
    api_key_file: Option<String>,
    timeout: Option<f64>,
}

/// The `hosts.toml` files read, in order (later ones win by name).
pub fn search_files() -> Vec<PathBuf> {
    crate::files::config_search("hosts.toml", "TESSERA_HOSTS")
}

/// A problem in a hosts file at `line` (0 when it has none).
fn bad(file: &str, text: &str, key: &str, message: String, help: &str) -> Error {
    // the line of the host's table (or of the key in it), for the editor
    // and the terminal
    let at = text
        .find(&format!("[hosts.{key}]"))
        .or_else(|| text.find(key))
        .map_or((0, 0), |o| crate::files::line_col(text, o));
    Error::Input(vec![Diagnostic {
        file: file.to_string(),
        line: at.0,
        column: at.1,
        rule: None,
        key: None,
        message,
        help: Some(help.to_string()),
    }])
}

/// The hosts of one file's text.
pub fn parse(file: &str, text: &str) -> Result<Vec<Host>> {
    let f: File = crate::files::parse_toml(file, text)?;
    let mut out = Vec::new();
    for (name, e) in f.hosts {
        let url = e.url.trim().trim_end_matches('/').to_string();
        let host_part = url.split_once("://").map_or("", |x| x.1);
        if !(url.starts_with("http://") || url.starts_with("https://"))
            || host_part.is_empty()
            || host_part.starts_with('/')
        {
            return Err(bad(
                file,
                text,
                &name,
                format!(
                    "host {name:?}: url {:?} is not an http:// or https:// address",
                    e.url
                ),
                "url = \"http://printer.local:7125\" (Moonraker's port is 7125; OctoPrint's is 80 or 5000)",
            ));
        }
        let key = match (e.api_key_env, e.api_key_file) {
            (Some(_), Some(_)) => {
                return Err(bad(
                    file,
                    text,
                    &name,
                    format!("host {name:?} names both api_key_env and api_key_file"),
                    "keep one of them: the key comes from one place",
                ));
            }
            (Some(v), None) => KeyFrom::Env(v),
            (None, Some(p)) => KeyFrom::File(expand_home(&p)),
            (None, None) => KeyFrom::None,
        };
        let timeout = e.timeout.unwrap_or(DEFAULT_TIMEOUT);
        if !(timeout.is_finite() && (0.1..=3600.0).contains(&timeout)) {
            return Err(bad(
                file,
                text,
                &name,
                format!("host {name:?}: timeout {timeout} is out of range"),
                "timeout = seconds from 0.1 to 3600 (by default 30)",
            ));
        }
        out.push(Host {
            name,
            kind: e.kind,
            url,
            key,
            timeout,
            origin: file.to_string(),
        });
    }
    Ok(out)
}

/// `~/x` as `$HOME/x`.
fn expand_home(p: &str) -> PathBuf {
    match (p.strip_prefix("~/"), std::env::var_os("HOME")) {
        (Some(rest), Some(h)) => PathBuf::from(h).join(rest),
        _ => PathBuf::from(p),
    }
}

/// The hosts of the files that exist among `files`, later ones winning by
/// name.
pub fn load(files: &[PathBuf]) -> Result<Vec<Host>> {
    let mut all: Vec<Host> = Vec::new();
    for f in files {
        if !f.is_file() {
            continue;
        }
        let text = crate::files::read_text(f)?;
        for h in parse(&f.display().to_string(), &text)? {
            all.retain(|x| x.name != h.name);
            all.push(h);
        }
    }
    Ok(all)
}

/// The hosts of the usual files ([`search_files`]).
pub fn discover() -> Result<Vec<Host>> {
    load(&search_files())
}

/// The host called `name` among `hosts`, or an error that lists the
/// names there are.
pub fn find<'a>(hosts: &'a [Host], name: &str, flag: &str) -> Result<&'a Host> {
    hosts.iter().find(|h| h.name == name).ok_or_else(|| {
        let names: Vec<&str> = hosts.iter().map(|h| h.name.as_str()).collect();
        Error::usage(
            flag,
            format!("no printer host is called {name:?}"),
            if names.is_empty() {
                format!(
                    "no hosts.toml names a host: write one in {} ([hosts.{name}] with kind and url; the README's \"Printing through a host\" shows how)",
                    search_files()
                        .get(1)
                        .map_or("~/.config/tessera/hosts.toml".into(), |p| p.display().to_string())
                )
            } else {
                format!("{flag} one of {} (tessera hosts lists them)", names.join(", "))
            },
        )
    })
}

impl Host {
    /// The API key, read from where the host's entry says. A key file
    /// must be readable by its owner only; an environment variable must
    /// be set and not empty. The key itself is never in the error.
    pub fn api_key(&self) -> Result<Option<String>> {
        let refuse = |message: String, help: &str| {
            Err(Error::usage(
                format!("{} (host {:?})", self.origin, self.name),
                message,
                help,
            ))
        };
        match &self.key {
            KeyFrom::None => Ok(None),
            KeyFrom::Env(v) => match std::env::var(v) {
                Ok(k) if !k.trim().is_empty() => Ok(Some(k.trim().to_string())),
                _ => refuse(
                    format!("api_key_env names {v}, which is not set"),
                    &format!("export {v}=… with the host's API key, or use api_key_file"),
                ),
            },
            KeyFrom::File(p) => {
                if let Some(why) = too_open(p) {
                    return refuse(
                        format!("the key file {} {why}", p.display()),
                        &format!("make it readable by you alone: chmod 600 {}", p.display()),
                    );
                }
                match std::fs::read_to_string(p) {
                    Ok(k) if !k.trim().is_empty() => Ok(Some(k.trim().to_string())),
                    Ok(_) => refuse(
                        format!("the key file {} is empty", p.display()),
                        "write the host's API key into it (Moonraker: `moonraker/api_key`; OctoPrint: Settings → Application Keys)",
                    ),
                    Err(e) => refuse(
                        format!("cannot read the key file {}: {e}", p.display()),
                        "check api_key_file's path",
                    ),
                }
            }
        }
    }
}

/// Why a key file is not private, if it is not: readable or writable by
/// its group or by others.
fn too_open(p: &Path) -> Option<String> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(p).ok()?.permissions().mode() & 0o777;
        (mode & 0o077 != 0).then(|| {
            format!(
                "can be read by others than its owner (mode {mode:03o}): an API key lets anyone run the printer"
            )
        })
    }
    #[cfg(not(unix))]
    {
        let _ = p;
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hosts_file_names_each_host_and_refuses_what_cannot_work() {
        let h = parse(
            "h.toml",
            "[hosts.a]\nkind = \"moonraker\"\nurl = \"http://p.local:7125/\"\n\n\
             [hosts.b]\nkind = \"octoprint\"\nurl = \"https://o.local\"\napi_key_env = \"K\"\ntimeout = 5\n",
        )
        .unwrap();
        assert_eq!(h.len(), 2);
        assert_eq!(
            (h[0].kind, h[0].url.as_str()),
            (Kind::Moonraker, "http://p.local:7125")
        );
        assert_eq!(h[0].key, KeyFrom::None);
        assert_eq!(h[0].timeout, DEFAULT_TIMEOUT);
        assert_eq!(
            (h[1].key.clone(), h[1].timeout),
            (KeyFrom::Env("K".into()), 5.0)
        );
        for (text, says) in [
            (
                "[hosts.a]\nkind = \"moonraker\"\nurl = \"printer.local\"\n",
                "not an http://",
            ),
            (
                "[hosts.a]\nkind = \"octoprint\"\nurl = \"http://o\"\napi_key_env = \"K\"\napi_key_file = \"k\"\n",
                "both api_key_env and api_key_file",
            ),
            (
                "[hosts.a]\nkind = \"moonraker\"\nurl = \"http://p.local\"\ntimeout = 0\n",
                "timeout 0",
            ),
            (
                "[hosts.a]\nkind = \"klipper\"\nurl = \"http://p.local\"\n",
                "unknown variant",
            ),
            (
                "[hosts.a]\nkind = \"moonraker\"\nurl = \"http://p.local\"\napi_key = \"x\"\n",
                "unknown field",
            ),
        ] {
            let e = parse("h.toml", text).unwrap_err().to_string();
            assert!(e.contains(says) && e.contains("h.toml:"), "{e}");
            assert!(e.contains("help: "), "{e}");
        }
    }

    #[cfg(unix)]
    #[test]
    fn a_key_file_others_can_read_is_refused_and_never_shown() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("key");
        std::fs::write(&f, "s3cr3t-key\n").unwrap();
        let host = |p: &Path| Host {
            name: "w".into(),
            kind: Kind::Moonraker,
            url: "http://p.local".into(),
            key: KeyFrom::File(p.to_path_buf()),
            timeout: DEFAULT_TIMEOUT,
            origin: "h.toml".into(),
        };
        for mode in [0o644, 0o640, 0o604] {
            std::fs::set_permissions(&f, std::fs::Permissions::from_mode(mode)).unwrap();
            let e = host(&f).api_key().unwrap_err().to_string();
            assert!(
                e.contains(&format!("mode {mode:03o}")) && e.contains("chmod 600"),
                "{e}"
            );
            assert!(!e.contains("s3cr3t"), "{e}");
        }
        std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o600)).unwrap();
        assert_eq!(host(&f).api_key().unwrap().as_deref(), Some("s3cr3t-key"));
    }
}
