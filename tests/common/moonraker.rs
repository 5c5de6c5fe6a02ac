//! A real Moonraker (a printer host's API server, from PyPI) run on
//! 127.0.0.1 for a test, with a `printer_data` folder of the test's own
//! and no Klipper; and hosts files that name it.
//!
//! Moonraker's Python is `$TESSERA_MOONRAKER_PYTHON`, else
//! `target/moonraker-venv/bin/python` (`.ci/run` makes it). Without it a
//! test says that it skipped, unless `TESSERA_REQUIRE_MOONRAKER=1`
//! (`.ci/run` sets it).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Moonraker's Python for `test`, or `None` (the test skips) where it is
/// not installed and not required.
pub fn python(test: &str) -> Option<PathBuf> {
    let p = std::env::var_os("TESSERA_MOONRAKER_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/moonraker-venv/bin/python")
        });
    let ok = Command::new(&p)
        .args(["-c", "import moonraker"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        return Some(p);
    }
    assert!(
        !super::required("TESSERA_REQUIRE_MOONRAKER"),
        "TESSERA_REQUIRE_MOONRAKER=1 but {} cannot import moonraker",
        p.display()
    );
    super::skipped(
        test,
        "no Moonraker (python3 -m venv target/moonraker-venv && target/moonraker-venv/bin/pip install moonraker)",
    );
    None
}

/// A port nothing listens on now.
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// One Moonraker on 127.0.0.1, stopped (and its process gone) when
/// dropped.
pub struct Moonraker {
    child: Child,
    pub url: String,
    /// Its https address, with a self-signed certificate, when set up so.
    pub tls_url: Option<String>,
    data: PathBuf,
}

/// How a Moonraker is set up.
#[derive(Clone, Copy, Default)]
pub struct Setup {
    /// 127.0.0.1 may call without a key.
    pub trusted: bool,
    /// `[server] max_upload_size`, MB.
    pub max_upload_mb: Option<u32>,
    /// Its G-code folder on a 1 MiB tmpfs of its own (in a mount
    /// namespace, so nothing is left mounted).
    pub tiny_disk: bool,
    /// https too, with a certificate of its own that no one signed.
    pub tls: bool,
}

impl Moonraker {
    pub fn start(py: &Path, data: &Path, s: Setup) -> Option<Moonraker> {
        let port = free_port();
        for d in ["config", "gcodes", "logs", "comms"] {
            std::fs::create_dir_all(data.join(d)).unwrap();
        }
        let conf = format!(
            "[server]\nhost: 127.0.0.1\nport: {port}\nklippy_uds_address: {}/comms/klippy.sock\n{}\n\
             [authorization]\n{}cors_domains:\n    *\n\n[file_manager]\n\n[octoprint_compat]\n",
            data.display(),
            s.max_upload_mb
                .map_or(String::new(), |m| format!("max_upload_size: {m}\n")),
            if s.trusted {
                "trusted_clients:\n    127.0.0.1/32\n"
            } else {
                ""
            }
        );
        let mut conf = conf;
        let mut tls_url = None;
        if s.tls {
            let (cert, key) = (data.join("cert.pem"), data.join("key.pem"));
            let made = Command::new("openssl")
                .args([
                    "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1",
                ])
                .args(["-subj", "/CN=127.0.0.1", "-keyout"])
                .arg(&key)
                .arg("-out")
                .arg(&cert)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status()
                .expect("openssl makes the test's certificate (apt-get install openssl)");
            assert!(made.success());
            let ssl = free_port();
            conf = conf.replacen(
                "[authorization]",
                &format!(
                    "ssl_port: {ssl}\nssl_certificate_path: {}\nssl_key_path: {}\n\n[authorization]",
                    cert.display(),
                    key.display()
                ),
                1,
            );
            tls_url = Some(format!("https://127.0.0.1:{ssl}"));
        }
        std::fs::write(data.join("config/moonraker.conf"), conf).unwrap();
        let log = std::fs::File::create(data.join("out.log")).unwrap();
        let mut cmd = if s.tiny_disk {
            let mut c = Command::new("unshare");
            c.args(["-rm", "sh", "-c"])
                .arg("mount -t tmpfs -o size=1m tmpfs \"$0\" && exec \"$1\" -m moonraker -d \"$2\" -n")
                .arg(data.join("gcodes"))
                .arg(py)
                .arg(data);
            c
        } else {
            let mut c = Command::new(py);
            c.args(["-m", "moonraker", "-d"]).arg(data).arg("-n");
            c
        };
        let child = cmd
            .stdin(Stdio::null())
            .stdout(log.try_clone().unwrap())
            .stderr(log)
            .spawn()
            .unwrap();
        let mut m = Moonraker {
            child,
            url: format!("http://127.0.0.1:{port}"),
            tls_url,
            data: data.to_path_buf(),
        };
        // up within 60 s, or its log says why not
        let t = Instant::now();
        loop {
            if let Some(st) = m.child.try_wait().unwrap() {
                let log = std::fs::read_to_string(data.join("out.log")).unwrap_or_default();
                if s.tiny_disk {
                    super::skipped(
                        "hosts",
                        &format!("Moonraker on a tmpfs of its own did not start ({st}): {log}"),
                    );
                    return None;
                }
                panic!("Moonraker exited ({st}):\n{log}");
            }
            let asked: ureq::Agent = ureq::Agent::config_builder()
                .http_status_as_error(false)
                .timeout_global(Some(Duration::from_secs(5)))
                .build()
                .into();
            if asked
                .get(&format!("{}/server/info", m.url))
                .call()
                .is_ok_and(|r| r.status().as_u16() < 500)
            {
                return Some(m);
            }
            assert!(
                t.elapsed() < Duration::from_secs(60),
                "Moonraker did not answer within 60 s:\n{}",
                std::fs::read_to_string(data.join("out.log")).unwrap_or_default()
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    pub fn pid(&self) -> i32 {
        self.child.id() as i32
    }

    /// GET `path` as JSON (with `key` when given).
    pub fn get(&self, path: &str, key: Option<&str>) -> (u16, serde_json::Value) {
        let agent: ureq::Agent = ureq::Agent::config_builder()
            .http_status_as_error(false)
            .timeout_global(Some(Duration::from_secs(20)))
            .build()
            .into();
        let mut r = agent.get(&format!("{}{path}", self.url));
        if let Some(k) = key {
            r = r.header("X-Api-Key", k);
        }
        let mut a = r.call().unwrap();
        let status = a.status().as_u16();
        let body = a.body_mut().read_to_string().unwrap_or_default();
        (status, serde_json::from_str(&body).unwrap_or_default())
    }

    /// The G-code files the host holds, by name.
    pub fn files(&self) -> Vec<(String, u64)> {
        let (_, v) = self.get("/server/files/list?root=gcodes", None);
        v["result"]
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|f| {
                        (
                            f["path"].as_str().unwrap_or("").to_string(),
                            f["size"].as_u64().unwrap_or(0),
                        )
                    })
                    .collect()
            })
            .unwrap_or_default()
    }
}

impl Drop for Moonraker {
    fn drop(&mut self) {
        // (a stopped one is let go on first)
        unsafe {
            libc::kill(self.pid(), libc::SIGCONT);
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = &self.data;
    }
}

/// A hosts file in `dir` (named after its first host) naming each
/// `(name, kind, url, extra lines)`.
pub fn hosts_file(dir: &Path, hosts: &[(&str, &str, &str, &str)]) -> PathBuf {
    let mut t = String::new();
    for (name, kind, url, extra) in hosts {
        t.push_str(&format!(
            "[hosts.{name}]\nkind = \"{kind}\"\nurl = \"{url}\"\n{extra}\n"
        ));
    }
    let p = dir.join(format!(
        "hosts-{}.toml",
        hosts.first().map_or("none", |h| h.0)
    ));
    std::fs::write(&p, t).unwrap();
    p
}
