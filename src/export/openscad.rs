//! Running OpenSCAD: finding it, asking its version and rendering a SCAD
//! file to binary STL while reporting progress.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::error::{Error, Result};

/// The environment variable that names the OpenSCAD binary to use.
pub const ENV: &str = "TESSERA_OPENSCAD";

fn tool(message: impl Into<String>, help: &str) -> Error {
    Error::Tool {
        tool: "openscad".into(),
        message: message.into(),
        help: Some(help.into()),
    }
}

fn interrupted(after: Duration) -> Error {
    Error::Interrupted(format!(
        "OpenSCAD was stopped after {:.1} s, before it finished; nothing was compared",
        after.as_secs_f64()
    ))
}

/// The OpenSCAD binary: `$TESSERA_OPENSCAD`, else `openscad` on `PATH`.
pub fn find() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os(ENV) {
        let p = PathBuf::from(p);
        return p.is_file().then_some(p);
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("openscad"))
        .find(|p| p.is_file())
}

/// [`find`], or an error that says how to install it.
pub fn require() -> Result<PathBuf> {
    find().ok_or_else(|| {
        tool(
            "OpenSCAD is not installed (not on PATH, and $TESSERA_OPENSCAD is not set)",
            "install it (Debian/Ubuntu: `sudo apt-get install openscad`) or set TESSERA_OPENSCAD to its path",
        )
    })
}

/// `openscad --version`, e.g. "OpenSCAD version 2021.01".
pub fn version(exe: &Path) -> Result<String> {
    let out = Command::new(exe).arg("--version").output().map_err(|e| {
        tool(
            format!("cannot run {}: {e}", exe.display()),
            "check the OpenSCAD install",
        )
    })?;
    // OpenSCAD prints its version on stderr
    let text =
        String::from_utf8_lossy(&out.stderr).to_string() + &String::from_utf8_lossy(&out.stdout);
    Ok(text.lines().next().unwrap_or("").trim().to_string())
}

/// Render `scad` to a binary STL at `stl`, calling `tick` with the time
/// so far about ten times a second while CGAL works; when `tick` answers
/// false, OpenSCAD is stopped and the render ends as interrupted.
/// OpenSCAD's own log is kept and shown if it fails.
pub fn render(
    exe: &Path,
    scad: &Path,
    stl: &Path,
    mut tick: impl FnMut(Duration) -> bool,
) -> Result<Duration> {
    let start = Instant::now();
    let mut child = Command::new(exe)
        .args(["--export-format", "binstl", "-o"])
        .arg(stl)
        .arg(scad)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| {
            tool(
                format!("cannot run {}: {e}", exe.display()),
                "check the OpenSCAD install",
            )
        })?;
    // drain the log on a thread so a full pipe cannot stall OpenSCAD
    let mut err = child.stderr.take();
    let log = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(e) = err.as_mut() {
            let _ = e.read_to_string(&mut s);
        }
        s
    });
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break s,
            Ok(None) => {
                if !tick(start.elapsed()) {
                    let _ = child.kill();
                    let _ = child.wait();
                    return Err(interrupted(start.elapsed()));
                }
                std::thread::sleep(Duration::from_millis(100));
            }
            Err(e) => return Err(tool(format!("waiting for OpenSCAD: {e}"), "try again")),
        }
    };
    let log = log.join().unwrap_or_default();
    // a Ctrl-C reaches OpenSCAD too, which then ends on its own: the
    // caller's last word says whether that was the user
    if !status.success() && !tick(start.elapsed()) {
        return Err(interrupted(start.elapsed()));
    }
    let failed = !status.success() || !stl.is_file() || log.contains("ERROR:");
    if failed {
        let tail: Vec<&str> = log.lines().rev().take(8).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        return Err(tool(
            format!(
                "rendering {} failed ({status}):\n    {}",
                scad.display(),
                tail.join("\n    ")
            ),
            "the SCAD file is kept next to the output; open it in OpenSCAD to see the problem",
        ));
    }
    Ok(start.elapsed())
}

/// About how long OpenSCAD/CGAL takes to render a design whose layout has
/// `vertices` outline vertices (the tiles' and the base plate's), from
/// renders timed on a 2-core machine: CGAL's Nef polyhedra grow faster
/// than the vertex count, and a design can differ from this by half
/// either way.
pub fn estimate(vertices: usize) -> Duration {
    let v = vertices as f64;
    Duration::from_secs_f64(ESTIMATE_BASE_S + ESTIMATE_K * v.powf(ESTIMATE_POWER))
}

/// The fit of [`estimate`]: seconds = base + k · vertices^power.
/// Fitted to six fixtures from 164 to 11,551 vertices (0.5 s to 737 s);
/// a design that needs no 3-D boolean renders far faster.
const ESTIMATE_BASE_S: f64 = 0.3;
const ESTIMATE_K: f64 = 5.7e-5;
const ESTIMATE_POWER: f64 = 1.75;

/// A duration as people read it: "40 s", "3 min", "1 h 20 min".
pub fn rough(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 90.0 {
        format!("{:.0} s", s.max(1.0))
    } else if s < 5400.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{} h {:.0} min", (s / 3600.0) as u64, (s % 3600.0) / 60.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_follows_the_timed_renders() {
        // (vertices, seconds) timed on a 2-core machine
        for (v, s) in [
            (164, 0.5),
            (540, 2.8),
            (772, 3.6),
            (1349, 20.3),
            (5296, 156.2),
            (11551, 737.0),
        ] {
            let e = estimate(v).as_secs_f64();
            assert!(
                e > s * 0.5 && e < s * 2.0,
                "{v} vertices: {e:.1} s against {s} s"
            );
        }
        assert_eq!(rough(Duration::from_secs(40)), "40 s");
        assert_eq!(rough(Duration::from_secs(737)), "12 min");
        assert_eq!(rough(Duration::from_secs(7200)), "2 h 0 min");
    }
}
