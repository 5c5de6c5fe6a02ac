//! What the integration tests share: the fixtures, meshes, and the
//! `tessera` command run in an environment of its own.

#![allow(dead_code)]

pub mod moonraker;

use std::path::PathBuf;

use glam::DVec3;
use tessera::mesh::Mesh;

/// Whether `var` asks for an outside tool (`TESSERA_REQUIRE_OPENSCAD`,
/// `TESSERA_REQUIRE_TMUX`): only `1` does, so `0` or unset lets a test
/// skip where the tool is missing.
pub fn required(var: &str) -> bool {
    std::env::var(var).is_ok_and(|v| v.trim() == "1")
}

/// Say that `test` skipped, and why, where `cargo test` shows it: straight
/// to the process's stderr, which the test harness does not capture (it
/// keeps what `eprintln!` prints of a passing test to itself).
pub fn skipped(test: &str, why: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "SKIPPED {test}: {why}");
}

/// Whether the outside program `cmd` runs (`cmd arg` succeeds). When it
/// does not: a panic if `var` requires it, else a SKIPPED line for `test`
/// saying `why`.
pub fn have(cmd: &str, arg: &str, var: &str, test: &str, why: &str) -> bool {
    let ok = std::process::Command::new(cmd)
        .arg(arg)
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !ok {
        if required(var) {
            panic!("{cmd} is required ({var}=1) but was not found");
        }
        skipped(test, why);
    }
    ok
}

/// The openscad to use, or `None` when it is not installed and not
/// required. `.ci/run` sets TESSERA_REQUIRE_OPENSCAD=1, so CI cannot skip.
pub fn openscad(test: &str) -> Option<PathBuf> {
    let found = tessera::export::openscad::find();
    if found.is_none() {
        assert!(
            !required("TESSERA_REQUIRE_OPENSCAD"),
            "TESSERA_REQUIRE_OPENSCAD=1 but openscad is not installed"
        );
        skipped(
            test,
            "openscad is not on PATH (install it to run the live check)",
        );
    }
    found
}

/// `tessera crosscheck PATTERN`, which must agree on every metric (exit
/// 0): its stdout (the table) and stderr.
pub fn crosscheck_agrees(pattern: &std::path::Path) -> (String, String) {
    let out = tessera().arg("crosscheck").arg(pattern).assert().code(0);
    let o = out.get_output();
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        text.contains("agree: every metric within its tolerance"),
        "{text}"
    );
    (text, String::from_utf8_lossy(&o.stderr).to_string())
}

/// The `tessera` binary with a home of its own: `HOME`, the `XDG_*`
/// folders and `TESSERA_STATE_DIR` point into the test target's scratch
/// folder, and `TESSERA_PROFILES` is unset, so a user's own profiles and
/// recovery files never change a test's result; `SOURCE_DATE_EPOCH` is
/// set, so G-code is stamped with one time. A test that needs one of
/// them sets it after.
pub fn tessera() -> assert_cmd::Command {
    let home = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("isolated-home");
    let _ = std::fs::create_dir_all(&home);
    let mut c = assert_cmd::Command::cargo_bin("tessera").unwrap();
    c.env("HOME", &home)
        .env("XDG_CONFIG_HOME", home.join(".config"))
        .env("XDG_STATE_HOME", home.join(".local/state"))
        .env("XDG_DATA_HOME", home.join(".local/share"))
        .env("XDG_CACHE_HOME", home.join(".cache"))
        .env("TESSERA_STATE_DIR", home.join("state"))
        .env_remove("TESSERA_PROFILES")
        .env_remove("TESSERA_HOSTS")
        // G-code stamped with one time, not the clock's: two slices of
        // one pattern are the same bytes whatever second each ran in
        .env("SOURCE_DATE_EPOCH", "1797552000");
    c
}

/// Each case's pattern text, written to `dir`, is refused by `check` with
/// a located error (exit 2, the file named first) whose text holds every
/// one of the case's expected strings (the message, the help, the key).
pub fn refused_with(dir: &std::path::Path, cases: &[(String, Vec<&str>)]) {
    for (k, (text, expected)) in cases.iter().enumerate() {
        let f = dir.join(format!("case{k}.toml"));
        std::fs::write(&f, text).unwrap();
        let a = tessera().arg("check").arg(&f).assert().code(2);
        let e = String::from_utf8_lossy(&a.get_output().stderr).to_string();
        for x in expected {
            assert!(e.contains(x), "case {k}: no {x:?} in {e}");
        }
        assert!(e.contains(&format!("{}:", f.display())), "case {k}: {e}");
    }
}

/// Every pattern in `fixtures/`, in name order.
/// The file `name` in the project's `fixtures/` folder.
pub fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
}

pub fn fixture_paths() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

/// A box's 12 triangles, outward, over its corners numbered by bits (x
/// is bit 0, y bit 1, z bit 2: corner 0 at the low end, 7 at the high).
pub const CUBE_FACES: [[u32; 3]; 12] = tessera::mesh::BOX_FACES;

/// Corner `i` of the box from `lo` to `hi`, numbered as [`CUBE_FACES`].
pub fn corner(lo: DVec3, hi: DVec3, i: u32) -> DVec3 {
    DVec3::new(
        if i & 1 == 0 { lo.x } else { hi.x },
        if i & 2 == 0 { lo.y } else { hi.y },
        if i & 4 == 0 { lo.z } else { hi.z },
    )
}

/// The box from `lo` to `hi` as a mesh.
pub fn cuboid(lo: DVec3, hi: DVec3) -> Mesh {
    Mesh {
        vertices: (0..8).map(|i| corner(lo, hi, i)).collect(),
        triangles: CUBE_FACES.to_vec(),
    }
}

/// A 10 mm cube's 12 triangles, outward.
pub fn cube_triangles() -> Vec<[[f32; 3]; 3]> {
    let v = |i: u32| {
        corner(DVec3::ZERO, DVec3::splat(10.0), i)
            .as_vec3()
            .to_array()
    };
    CUBE_FACES.iter().map(|t| t.map(v)).collect()
}

/// A binary STL with the given 80-byte header text and zero normals.
pub fn binary(header: &str, tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = header.as_bytes().to_vec();
    b.resize(80, b' ');
    b.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        b.extend_from_slice(&[0u8; 12]);
        for p in t {
            for c in p {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}

/// The 10 mm cube as ASCII STL, after `lead` (white space before `solid`).
pub fn ascii_cube(lead: &str) -> String {
    let mut s = format!("{lead}solid cube\n");
    for t in cube_triangles() {
        s.push_str(" facet normal 0 0 0\n  outer loop\n");
        for p in t {
            s.push_str(&format!("   vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        s.push_str("  endloop\n endfacet\n");
    }
    s.push_str("endsolid cube\n");
    s
}

/// How a run under [`limited`] ended.
#[derive(Debug)]
pub struct Limited {
    /// The exit code; `None` when a signal ended it (an allocation the
    /// address-space limit refused aborts) or the time ran out.
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    /// Wall time, s.
    pub seconds: f64,
    /// The child's peak resident memory, MB.
    pub peak_mb: f64,
    pub timed_out: bool,
}

/// `tessera ARGS` in the isolated home of [`tessera`], with its address
/// space limited to `mem_mb` (RLIMIT_AS, set in the child before it runs)
/// and killed after `secs` of wall time: an input that would take the
/// machine down ends here as a failed run, not a killed test machine.
pub fn limited(args: &[&std::ffi::OsStr], mem_mb: u64, secs: f64) -> Limited {
    limited_env(args, &[], mem_mb, secs)
}

/// [`limited`] with more environment variables set.
pub fn limited_env(
    args: &[&std::ffi::OsStr],
    env: &[(&str, &std::ffi::OsStr)],
    mem_mb: u64,
    secs: f64,
) -> Limited {
    use std::io::Read;
    use std::os::unix::process::CommandExt;
    use std::process::{Command, Stdio};
    let home = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("isolated-home");
    let _ = std::fs::create_dir_all(&home);
    let mut c = Command::new(env!("CARGO_BIN_EXE_tessera"));
    c.args(args)
        .env("HOME", &home)
        .env("XDG_CONFIG_HOME", home.join(".config"))
        .env("XDG_STATE_HOME", home.join(".local/state"))
        .env("XDG_DATA_HOME", home.join(".local/share"))
        .env("XDG_CACHE_HOME", home.join(".cache"))
        .env("TESSERA_STATE_DIR", home.join("state"))
        .env_remove("TESSERA_PROFILES")
        .envs(env.iter().map(|(k, v)| (k, v)))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let bytes = mem_mb * 1024 * 1024;
    // SAFETY: setrlimit is async-signal-safe, and nothing else runs
    // between fork and exec
    unsafe {
        c.pre_exec(move || {
            let lim = libc::rlimit {
                rlim_cur: bytes,
                rlim_max: bytes,
            };
            if libc::setrlimit(libc::RLIMIT_AS, &lim) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let started = std::time::Instant::now();
    // reaped by wait4 below, which also gives its own rusage
    #[allow(clippy::zombie_processes)]
    let mut child = c.spawn().expect("tessera runs");
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let o = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let e = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    // wait4 reaps the child with its own rusage: its peak memory alone
    let pid = child.id() as libc::pid_t;
    let (mut timed_out, mut status, mut usage) =
        (false, 0i32, unsafe { std::mem::zeroed::<libc::rusage>() });
    loop {
        let r = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage) };
        if r == pid {
            break;
        }
        assert!(r == 0, "wait4 failed: {}", std::io::Error::last_os_error());
        if !timed_out && started.elapsed().as_secs_f64() > secs {
            timed_out = true;
            let _ = child.kill();
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let seconds = started.elapsed().as_secs_f64();
    let peak_mb = usage.ru_maxrss as f64 / 1024.0;
    let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
    Limited {
        code,
        stdout: o.join().unwrap(),
        stderr: e.join().unwrap(),
        seconds,
        peak_mb,
        timed_out,
    }
}

/// `dir/skirt.toml`: 8 mm squares at a 10 mm pitch, whole tiles only,
/// on the garment piece of `dir/skirt.dxf` that `select` (TOML lines of
/// `[tiling.fabric]`) chooses.
pub fn skirt_pattern(dir: &std::path::Path, select: &str) -> PathBuf {
    let p = dir.join("skirt.toml");
    std::fs::write(
        &p,
        format!(
            "name = \"skirt\"\n\n[primitive]\nshape = \"square\"\nsize = 8.0\npaint = \"fill\"\n\n\
             [tiling]\ngap = 2.0\ntrim = \"whole\"\n\n[tiling.fabric]\nshape = \"dxf\"\nfile = \"skirt.dxf\"\n{select}\n"
        ),
    )
    .unwrap();
    p
}
