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

/// The command line [`render`] runs, for manifests and messages.
pub fn command_line(exe: &Path, scad: &Path, stl: &Path) -> String {
    format!(
        "{} --export-format binstl -o {} {}",
        exe.display(),
        stl.display(),
        scad.display()
    )
}

/// Render `scad` to a binary STL at `stl`, calling `tick` with the time
/// so far about ten times a second while CGAL works. OpenSCAD's own log is
/// kept and shown if it fails.
pub fn render(
    exe: &Path,
    scad: &Path,
    stl: &Path,
    mut tick: impl FnMut(Duration),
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
                tick(start.elapsed());
                std::thread::sleep(Duration::from_millis(100));
            }
            Err(e) => return Err(tool(format!("waiting for OpenSCAD: {e}"), "try again")),
        }
    };
    let log = log.join().unwrap_or_default();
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
