//! Printer hosts against the real Moonraker and the real OctoPrint (from
//! PyPI, run on 127.0.0.1 with folders of the test's own and no printer):
//! its own G-code parser reads tessera's files in full; uploads through
//! its API and its OctoPrint-compatible one land and are checked; a key
//! is needed where the host asks for one; and every failure a user meets
//! is an exit code 3 with a message and a `help:` line, the G-code left
//! as it was. The host's limits (its largest upload, a full disk, no
//! answer, no TLS) come from the real server; a redirect, a 413 from a
//! proxy and a connection closed in the middle of the upload, which it
//! cannot be made to produce, from a listener in the test.
//!
//! Moonraker's Python is `$TESSERA_MOONRAKER_PYTHON`, else
//! `target/moonraker-venv/bin/python`; OctoPrint's command is
//! `$TESSERA_OCTOPRINT`, else `target/octoprint-venv/bin/octoprint`
//! (`.ci/run` makes both venvs). Without them the tests say that they
//! skipped, unless `TESSERA_REQUIRE_MOONRAKER=1` or
//! `TESSERA_REQUIRE_OCTOPRINT=1` (`.ci/run` sets both).

mod common;

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::moonraker::{Moonraker, Setup, free_port, hosts_file, python};

/// `tessera ARGS` with the hosts of `hosts`, from `dir`.
fn run(dir: &Path, hosts: &Path, args: &[&str]) -> (i32, String, String) {
    output(
        common::tessera()
            .current_dir(dir)
            .env("TESSERA_HOSTS", hosts)
            .args(args),
    )
}

fn fixture(name: &str) -> String {
    common::fixture(name).display().to_string()
}

/// The number after `key` in the G-code's header or footer.
fn header_number(gcode: &str, key: &str) -> f64 {
    gcode
        .lines()
        .find_map(|l| l.strip_prefix(key))
        .unwrap_or_else(|| panic!("no {key} in the G-code"))
        .trim()
        .parse()
        .unwrap()
}

/// A Moonraker set up as `s` for `test` in a folder of its own, or
/// `None` where there is none (the test skips).
fn served(test: &str, s: Setup) -> Option<(tempfile::TempDir, Moonraker)> {
    let py = python(test)?;
    let dir = tempfile::tempdir().unwrap();
    let m = Moonraker::start(&py, &dir.path().join("printer_data"), s)?;
    Some((dir, m))
}

/// A command's exit code, standard output and standard error.
fn output(c: &mut assert_cmd::Command) -> (i32, String, String) {
    let o = c.timeout(Duration::from_secs(300)).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).to_string(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

/// A failure as the user sees it: exit code 3, a message and a `help:`.
fn fails_clearly(r: &(i32, String, String), says: &str) {
    assert_eq!(r.0, 3, "exit code: {r:?}");
    assert!(r.2.contains(says), "{says:?} not in: {}", r.2);
    assert!(r.2.contains("\n  help: "), "no help line: {}", r.2);
    assert!(!r.2.contains("panicked"), "{}", r.2);
}

#[test]
fn moonraker_reads_the_default_the_swirl_and_a_garment_piece_in_full() {
    let Some((dir, m)) = served(
        "moonraker_reads_the_default_the_swirl_and_a_garment_piece_in_full",
        Setup {
            trusted: true,
            ..Setup::default()
        },
    ) else {
        return;
    };
    let hosts = hosts_file(dir.path(), &[("workshop", "moonraker", &m.url, "")]);
    for (input, name) in [
        (None, "default.gcode"),
        (Some(fixture("swirl-4x4.toml")), "swirl.gcode"),
        (Some(fixture("piece-yoke.toml")), "yoke.gcode"),
    ] {
        let out = dir.path().join(name);
        let mut args = vec!["slice".to_string()];
        args.extend(input);
        args.extend(["--printer", "klipper", "-o"].map(String::from));
        args.push(out.display().to_string());
        args.extend(["--upload", "workshop"].map(String::from));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let r = run(dir.path(), &hosts, &args);
        assert_eq!(r.0, 0, "{r:?}");
        assert!(r.1.contains("wrote "), "the slice's summary first: {}", r.1);
        assert!(r.1.contains("its SHA-256 checked by the host"), "{}", r.1);
        let gcode = std::fs::read_to_string(&out).unwrap();
        // the metadata is read after the upload: asked for until it is
        // there, for at most 30 s
        let t = Instant::now();
        let meta = loop {
            let (status, v) = m.get(&format!("/server/files/metadata?filename={name}"), None);
            if status == 200 && v["result"]["slicer"].is_string() {
                break v["result"].clone();
            }
            assert!(t.elapsed() < Duration::from_secs(30), "no metadata: {v}");
            std::thread::sleep(Duration::from_millis(200));
        };
        assert_eq!(meta["slicer"], "tessera", "{meta}");
        assert_eq!(meta["slicer_version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(
            meta["estimated_time"].as_f64().unwrap(),
            header_number(&gcode, "; estimated printing time (s) = ")
        );
        assert_eq!(
            meta["filament_total"].as_f64().unwrap(),
            header_number(&gcode, "; filament used [mm] = ")
        );
        assert_eq!(
            meta["filament_weight_total"].as_f64().unwrap(),
            header_number(&gcode, "; total filament used [g] = ")
        );
        let layers = gcode.lines().filter(|l| l.starts_with(";LAYER:")).count();
        assert_eq!(meta["layer_count"].as_u64().unwrap() as usize, layers);
        let lh = header_number(&gcode, "; layer_height = ");
        assert_eq!(meta["layer_height"].as_f64().unwrap(), lh);
        assert_eq!(
            meta["first_layer_height"].as_f64().unwrap(),
            header_number(&gcode, "; first_layer_height = ")
        );
        // the texture's top, as printed (the last layer's height), not
        // the lift at the end
        let top = gcode
            .lines()
            .filter_map(|l| l.strip_prefix(";Z:"))
            .map(|z| z.parse::<f64>().unwrap())
            .fold(0.0, f64::max);
        let h = meta["object_height"].as_f64().unwrap();
        assert!((h - top).abs() <= lh, "object height {h}, top {top}");
        let thumbs = meta["thumbnails"].as_array().unwrap();
        let sizes: Vec<(u64, u64)> = thumbs
            .iter()
            .map(|t| (t["width"].as_u64().unwrap(), t["height"].as_u64().unwrap()))
            .collect();
        assert_eq!(sizes.len(), 2, "{sizes:?}");
        for (w, ht) in sizes {
            assert!(
                gcode.contains(&format!("; thumbnail begin {w}x{ht} ")),
                "{w}x{ht}"
            );
        }
        let material = gcode
            .lines()
            .find_map(|l| l.strip_prefix("; filament_type = "))
            .unwrap();
        assert_eq!(meta["filament_type"], material);
        // the file's name only: no folder of this machine goes to the host
        assert!(!gcode.contains(&dir.path().display().to_string()));
    }
}

#[test]
fn uploads_land_through_both_apis_and_a_start_waits_for_a_ready_printer() {
    let Some((dir, m)) = served(
        "uploads_land_through_both_apis_and_a_start_waits_for_a_ready_printer",
        Setup {
            trusted: true,
            tls: true,
            ..Setup::default()
        },
    ) else {
        return;
    };
    let down = format!("http://127.0.0.1:{}", free_port());
    let hosts = hosts_file(
        dir.path(),
        &[
            ("workshop", "moonraker", &m.url, ""),
            ("compat", "octoprint", &m.url, ""),
            ("down", "moonraker", &down, ""),
        ],
    );
    let gcode = dir.path().join("swirl.gcode");
    let r = run(
        dir.path(),
        &hosts,
        &[
            "slice",
            &fixture("swirl-4x4.toml"),
            "-o",
            gcode.to_str().unwrap(),
        ],
    );
    assert_eq!(r.0, 0, "{r:?}");
    let size = std::fs::metadata(&gcode).unwrap().len();
    let before = std::fs::read(&gcode).unwrap();

    // `tessera hosts`: each host and what it says; one down, so exit 3
    let r = run(dir.path(), &hosts, &["hosts"]);
    assert_eq!(r.0, 3, "{r:?}");
    assert!(r.1.contains("workshop  Moonraker at"), "{}", r.1);
    assert!(
        r.1.contains("reachable: Moonraker") && r.1.contains("Klipper is disconnected"),
        "{}",
        r.1
    );
    assert!(r.1.contains("unreachable: "), "{}", r.1);

    for host in ["workshop", "compat"] {
        let r = run(
            dir.path(),
            &hosts,
            &["upload", gcode.to_str().unwrap(), "--host", host],
        );
        assert_eq!(r.0, 0, "{host}: {r:?}");
        assert!(r.1.contains(&format!("{size} bytes")), "{}", r.1);
        assert!(m.files().contains(&("swirl.gcode".into(), size)));
    }

    // --start with Klipper away: refused before anything is sent
    let other = dir.path().join("other.gcode");
    std::fs::copy(&gcode, &other).unwrap();
    for host in ["workshop", "compat"] {
        let r = run(
            dir.path(),
            &hosts,
            &["upload", other.to_str().unwrap(), "--host", host, "--start"],
        );
        fails_clearly(&r, "not starting other.gcode");
        assert!(!m.files().iter().any(|(n, _)| n == "other.gcode"));
    }

    // a host that is down: refused at once
    let r = run(
        dir.path(),
        &hosts,
        &["upload", gcode.to_str().unwrap(), "--host", "down"],
    );
    fails_clearly(&r, "the connection was refused");

    // https to a host whose certificate no one signed: the TLS failure
    // said as one, nothing sent
    let tls = hosts_file(
        dir.path(),
        &[("tls", "moonraker", m.tls_url.as_deref().unwrap(), "")],
    );
    let r = run(
        dir.path(),
        &tls,
        &["upload", other.to_str().unwrap(), "--host", "tls"],
    );
    fails_clearly(&r, "the secure connection (TLS)");
    assert!(!m.files().iter().any(|(n, _)| n == "other.gcode"));

    // a host that stops answering: given up after its timeout
    let slow = hosts_file(dir.path(), &[("slow", "moonraker", &m.url, "timeout = 1")]);
    unsafe {
        libc::kill(m.pid(), libc::SIGSTOP);
    }
    let t = Instant::now();
    let r = run(
        dir.path(),
        &slow,
        &["upload", gcode.to_str().unwrap(), "--host", "slow"],
    );
    unsafe {
        libc::kill(m.pid(), libc::SIGCONT);
    }
    fails_clearly(&r, "did not answer within 1 s");
    assert!(t.elapsed() < Duration::from_secs(30));

    // an unknown host: bad input, with the names there are
    let r = run(
        dir.path(),
        &hosts,
        &["upload", gcode.to_str().unwrap(), "--host", "nope"],
    );
    assert_eq!(r.0, 2, "{r:?}");
    assert!(r.2.contains("compat, down, workshop"), "{}", r.2);
    assert_eq!(
        std::fs::read(&gcode).unwrap(),
        before,
        "the G-code is as it was"
    );
}

#[test]
fn a_host_that_asks_for_a_key_takes_the_right_one_only() {
    let Some(py) = python("a_host_that_asks_for_a_key_takes_the_right_one_only") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("printer_data");
    // Moonraker makes its key on first start: read from a trusted client,
    // then the same data served to clients that need it
    let key = {
        let m = Moonraker::start(
            &py,
            &data,
            Setup {
                trusted: true,
                ..Setup::default()
            },
        )
        .unwrap();
        let (_, v) = m.get("/access/api_key", None);
        v["result"].as_str().unwrap().to_string()
    };
    let m = Moonraker::start(&py, &data, Setup::default()).unwrap();
    assert_eq!(m.get("/server/info", None).0, 401);
    let key_file = dir.path().join("key");
    std::fs::write(&key_file, format!("{key}\n")).unwrap();
    let open_file = dir.path().join("open-key");
    std::fs::write(&open_file, &key).unwrap();
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&key_file, std::fs::Permissions::from_mode(0o600)).unwrap();
        std::fs::set_permissions(&open_file, std::fs::Permissions::from_mode(0o644)).unwrap();
    }
    let hosts = hosts_file(
        dir.path(),
        &[
            ("nokey", "moonraker", &m.url, ""),
            ("wrong", "moonraker", &m.url, "api_key_env = \"WRONG_KEY\""),
            (
                "unset",
                "octoprint",
                &m.url,
                "api_key_env = \"NO_SUCH_KEY\"",
            ),
            (
                "open",
                "moonraker",
                &m.url,
                &format!("api_key_file = \"{}\"", open_file.display()),
            ),
            (
                "good",
                "moonraker",
                &m.url,
                &format!("api_key_file = \"{}\"", key_file.display()),
            ),
            ("compat", "octoprint", &m.url, "api_key_env = \"GOOD_KEY\""),
        ],
    );
    let gcode = dir.path().join("a.gcode");
    std::fs::write(&gcode, "G28\nG1 X10 Y10 F3000\n").unwrap();
    let g = gcode.to_str().unwrap();
    let up = |host: &str, env: &[(&str, &str)]| {
        let mut c = common::tessera();
        c.current_dir(dir.path())
            .env("TESSERA_HOSTS", &hosts)
            .env_remove("NO_SUCH_KEY")
            .args(["upload", g, "--host", host])
            .timeout(Duration::from_secs(120));
        for (k, v) in env {
            c.env(k, v);
        }
        output(&mut c)
    };
    let r = up("nokey", &[]);
    fails_clearly(&r, "the host refused the request (401");
    let r = up("wrong", &[("WRONG_KEY", "0123456789abcdef")]);
    fails_clearly(&r, "the host refused the request (401");
    assert!(!r.2.contains("0123456789abcdef"), "the key is never shown");
    // a key that is not there, or a key file others can read: bad input
    let r = up("unset", &[]);
    assert_eq!(r.0, 2, "{r:?}");
    assert!(r.2.contains("NO_SUCH_KEY, which is not set"), "{}", r.2);
    let r = up("open", &[]);
    assert_eq!(r.0, 2, "{r:?}");
    assert!(
        r.2.contains("mode 644") && r.2.contains("chmod 600"),
        "{}",
        r.2
    );
    assert!(!r.2.contains(&key));
    assert!(m.files().is_empty());
    let r = up("good", &[]);
    assert_eq!(r.0, 0, "{r:?}");
    assert!(!r.1.contains(&key) && !r.2.contains(&key));
    let r = up("compat", &[("GOOD_KEY", &key)]);
    assert_eq!(r.0, 0, "{r:?}");
    assert_eq!(m.get("/server/files/list?root=gcodes", Some(&key)).0, 200);
}

#[test]
fn a_file_too_large_or_a_full_disk_is_told_before_it_is_sent() {
    let Some(py) = python("a_file_too_large_or_a_full_disk_is_told_before_it_is_sent") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // uploads of at most 2 MB, onto a disk of 1 MiB
    let Some(m) = Moonraker::start(
        &py,
        &dir.path().join("printer_data"),
        Setup {
            trusted: true,
            max_upload_mb: Some(2),
            tiny_disk: true,
            tls: false,
        },
    ) else {
        return;
    };
    let hosts = hosts_file(dir.path(), &[("small", "moonraker", &m.url, "")]);
    let line = "G1 X10.000 Y10.000 E.0123\n";
    let write = |name: &str, bytes: usize| {
        let p = dir.path().join(name);
        std::fs::write(&p, line.repeat(bytes / line.len())).unwrap();
        p
    };
    let big = write("big.gcode", 3 << 20);
    let r = run(
        dir.path(),
        &hosts,
        &["upload", big.to_str().unwrap(), "--host", "small"],
    );
    fails_clearly(&r, "the host takes at most 2 MB (too large, 413)");
    let mid = write("mid.gcode", 3 << 19);
    let r = run(
        dir.path(),
        &hosts,
        &["upload", mid.to_str().unwrap(), "--host", "small"],
    );
    fails_clearly(&r, "MB free and the file is 1.5 MB");
    assert!(m.files().is_empty(), "nothing was sent: {:?}", m.files());
    let fits = write("fits.gcode", 1 << 19);
    let r = run(
        dir.path(),
        &hosts,
        &["upload", fits.to_str().unwrap(), "--host", "small"],
    );
    assert_eq!(r.0, 0, "{r:?}");
}

/// A listener that answers each of at most `n` connections with `answer`
/// after reading its request (all of its body when `drain`, else 64 kB of
/// it, then the connection is dropped without an answer when `answer` is
/// empty). Its address.
fn listener(n: usize, answer: &'static str, drain: bool) -> String {
    let l = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let url = format!("http://{}", l.local_addr().unwrap());
    std::thread::spawn(move || {
        for s in l.incoming().take(n) {
            let Ok(mut s) = s else { continue };
            s.set_read_timeout(Some(Duration::from_secs(10))).ok();
            let mut got = Vec::new();
            let mut buf = [0u8; 65536];
            // the head, then the body by its length
            let mut need = None;
            while need.is_none_or(|n| got.len() < n) {
                let Ok(k) = s.read(&mut buf) else { break };
                if k == 0 {
                    break;
                }
                got.extend_from_slice(&buf[..k]);
                if need.is_none()
                    && let Some(end) = got.windows(4).position(|w| w == b"\r\n\r\n")
                {
                    let head = String::from_utf8_lossy(&got[..end]).to_lowercase();
                    let len: usize = head
                        .lines()
                        .find_map(|l| l.strip_prefix("content-length:"))
                        .map_or(0, |v| v.trim().parse().unwrap_or(0));
                    need = Some(end + 4 + if drain { len } else { len.min(65536) });
                }
            }
            if !answer.is_empty() {
                let _ = s.write_all(answer.as_bytes());
            }
            let _ = s.shutdown(std::net::Shutdown::Both);
        }
    });
    url
}

#[test]
fn a_redirect_a_proxy_413_and_a_connection_closed_mid_upload_are_said() {
    let dir = tempfile::tempdir().unwrap();
    let redirect = listener(
        3,
        "HTTP/1.1 307 Temporary Redirect\r\nLocation: http://elsewhere.invalid/api\r\nContent-Length: 0\r\n\r\n",
        true,
    );
    let too_large = listener(
        1,
        "HTTP/1.1 413 Request Entity Too Large\r\nContent-Type: text/plain\r\nContent-Length: 15\r\nConnection: close\r\n\r\nfile too large\n",
        true,
    );
    let closes = listener(1, "", false);
    let hosts = hosts_file(
        dir.path(),
        &[
            ("moved", "moonraker", &redirect, ""),
            ("proxy", "octoprint", &too_large, ""),
            ("closes", "octoprint", &closes, ""),
        ],
    );
    let gcode = dir.path().join("a.gcode");
    std::fs::write(&gcode, "G1 X1 Y1 E.01\n".repeat(200_000)).unwrap();
    let before = std::fs::read(&gcode).unwrap();
    let g = gcode.to_str().unwrap();
    let r = run(dir.path(), &hosts, &["upload", g, "--host", "moved"]);
    fails_clearly(&r, "a redirect (307) to http://elsewhere.invalid/api");
    let r = run(dir.path(), &hosts, &["upload", g, "--host", "proxy"]);
    fails_clearly(&r, "too large (413: file too large)");
    let r = run(dir.path(), &hosts, &["upload", g, "--host", "closes"]);
    fails_clearly(&r, "closed the connection");
    assert_eq!(std::fs::read(&gcode).unwrap(), before);
}

/// A real OctoPrint (from PyPI) on 127.0.0.1, headless, with one admin
/// whose API key is `key`; stopped when dropped.
struct OctoPrint {
    child: std::process::Child,
    url: String,
    key: String,
}

impl Drop for OctoPrint {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// OctoPrint's command (`$TESSERA_OCTOPRINT`, else
/// `target/octoprint-venv/bin/octoprint`, which `.ci/run` makes), or
/// `None` where it is not installed and not required.
fn octoprint_exe(test: &str) -> Option<PathBuf> {
    let p = std::env::var_os("TESSERA_OCTOPRINT")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/octoprint-venv/bin/octoprint")
        });
    if p.is_file() {
        return Some(p);
    }
    assert!(
        !common::required("TESSERA_REQUIRE_OCTOPRINT"),
        "TESSERA_REQUIRE_OCTOPRINT=1 but {} is not there",
        p.display()
    );
    common::skipped(
        test,
        "no OctoPrint (python3 -m venv target/octoprint-venv && target/octoprint-venv/bin/pip install octoprint)",
    );
    None
}

impl OctoPrint {
    fn start(exe: &Path, base: &Path) -> OctoPrint {
        use std::process::{Command, Stdio};
        std::fs::create_dir_all(base).unwrap();
        // no first-run wizard, nothing fetched from the internet
        std::fs::write(
            base.join("config.yaml"),
            "server:\n  firstRun: false\n  onlineCheck:\n    enabled: false\n  pluginBlacklist:\n    enabled: false\n\
             plugins:\n  tracking:\n    enabled: false\n  announcements:\n    enabled: false\n",
        )
        .unwrap();
        let made = Command::new(exe)
            .arg("--basedir")
            .arg(base)
            .args([
                "user",
                "add",
                "admin",
                "--password",
                "not-used-here",
                "--admin",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .unwrap();
        assert!(made.success(), "octoprint user add failed");
        // a user's own API key, which OctoPrint takes in X-Api-Key
        let key = "6B3D2C1A0F9E8D7C6B5A49382716A5B4".to_string();
        let users = std::fs::read_to_string(base.join("users.yaml")).unwrap();
        assert!(users.contains("apikey: null"), "{users}");
        std::fs::write(
            base.join("users.yaml"),
            users.replace("apikey: null", &format!("apikey: {key}")),
        )
        .unwrap();
        let port = free_port();
        let log = std::fs::File::create(base.join("out.log")).unwrap();
        let child = Command::new(exe)
            .arg("--basedir")
            .arg(base)
            .args(["serve", "--host", "127.0.0.1", "--port", &port.to_string()])
            // (CI runs as root, which OctoPrint asks to be told it means)
            .arg("--iknowwhatimdoing")
            .stdin(Stdio::null())
            .stdout(log.try_clone().unwrap())
            .stderr(log)
            .spawn()
            .unwrap();
        let mut o = OctoPrint {
            child,
            url: format!("http://127.0.0.1:{port}"),
            key,
        };
        let t = Instant::now();
        loop {
            if let Some(st) = o.child.try_wait().unwrap() {
                panic!(
                    "OctoPrint exited ({st}):\n{}",
                    std::fs::read_to_string(base.join("out.log")).unwrap_or_default()
                );
            }
            if o.get("/api/version").0 == 200 {
                return o;
            }
            assert!(
                t.elapsed() < Duration::from_secs(120),
                "OctoPrint did not answer within 120 s"
            );
            std::thread::sleep(Duration::from_millis(250));
        }
    }

    fn get(&self, path: &str) -> (u16, serde_json::Value) {
        let agent: ureq::Agent = ureq::Agent::config_builder()
            .http_status_as_error(false)
            .timeout_global(Some(Duration::from_secs(10)))
            .build()
            .into();
        match agent
            .get(&format!("{}{path}", self.url))
            .header("X-Api-Key", &self.key)
            .call()
        {
            Ok(mut a) => {
                let status = a.status().as_u16();
                let body = a.body_mut().read_to_string().unwrap_or_default();
                (status, serde_json::from_str(&body).unwrap_or_default())
            }
            Err(_) => (0, serde_json::Value::Null),
        }
    }
}

#[test]
fn octoprint_itself_takes_an_upload_with_its_key_and_refuses_one_without() {
    let test = "octoprint_itself_takes_an_upload_with_its_key_and_refuses_one_without";
    let Some(exe) = octoprint_exe(test) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let o = OctoPrint::start(&exe, &dir.path().join("octoprint"));
    let hosts = hosts_file(
        dir.path(),
        &[
            ("octo", "octoprint", &o.url, "api_key_env = \"OCTO_KEY\""),
            ("nokey", "octoprint", &o.url, ""),
        ],
    );
    let gcode = dir.path().join("a.gcode");
    std::fs::write(&gcode, "G28\nG1 X10 Y10 F3000\n".repeat(50_000)).unwrap();
    let size = std::fs::metadata(&gcode).unwrap().len();
    let g = gcode.to_str().unwrap();
    let up = |args: &[&str]| {
        output(
            common::tessera()
                .current_dir(dir.path())
                .env("TESSERA_HOSTS", &hosts)
                .env("OCTO_KEY", &o.key)
                .args(args),
        )
    };
    let r = up(&["hosts"]);
    assert!(
        r.1.contains("reachable: OctoPrint 1.") && r.1.contains("the printer is not connected"),
        "{r:?}"
    );
    assert!(r.1.contains("refused: "), "the host without a key: {}", r.1);
    let r = up(&["upload", g, "--host", "nokey"]);
    fails_clearly(&r, "the API key is missing or wrong");
    let r = up(&["upload", g, "--host", "octo", "--start"]);
    fails_clearly(&r, "not starting a.gcode: the printer is not connected");
    assert_eq!(o.get("/api/files/local/a.gcode").0, 404, "nothing was sent");
    let r = up(&["upload", g, "--host", "octo"]);
    assert_eq!(r.0, 0, "{r:?}");
    assert!(
        r.1.contains(&format!("{size} bytes, its size checked")),
        "{}",
        r.1
    );
    let (status, v) = o.get("/api/files/local/a.gcode");
    assert_eq!(status, 200);
    assert_eq!(v["size"].as_u64(), Some(size));
    assert!(!r.2.contains(&o.key) && !r.1.contains(&o.key));
}
