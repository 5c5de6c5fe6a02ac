//! The recovery file: the pattern as it stands after every change, so a
//! killed session (kill -9, a dropped SSH link) loses nothing.
//!
//! For `dir/name.toml` it is `dir/.name.toml.recover`, beside the file as
//! vim keeps its swap files; for the unsaved default pattern it is
//! `untitled.toml.recover` in the state folder (`$TESSERA_STATE_DIR`, else
//! `$XDG_STATE_HOME/tessera`, else `~/.local/state/tessera`). It is written
//! atomically, removed on save and when changes are discarded on purpose.

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::pattern::Pattern;
use crate::pattern::load::{to_toml, write_atomic};

/// The first line of every recovery file.
pub const HEADER: &str = "# tessera recovery file: unsaved changes";

/// Where unsaved changes to `file` (or to an untitled pattern) are kept.
pub fn path_for(file: Option<&Path>) -> PathBuf {
    match file {
        Some(f) => {
            let name = f
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "pattern.toml".into());
            let dir = f.parent().filter(|d| !d.as_os_str().is_empty());
            dir.unwrap_or(Path::new("."))
                .join(format!(".{name}.recover"))
        }
        None => state_dir().join("untitled.toml.recover"),
    }
}

/// The folder for files that belong to no pattern.
pub fn state_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("TESSERA_STATE_DIR").filter(|d| !d.is_empty()) {
        return PathBuf::from(d);
    }
    if let Some(d) = std::env::var_os("XDG_STATE_HOME").filter(|d| !d.is_empty()) {
        return PathBuf::from(d).join("tessera");
    }
    match std::env::var_os("HOME") {
        Some(h) => PathBuf::from(h).join(".local/state/tessera"),
        None => std::env::temp_dir().join("tessera"),
    }
}

/// Write the recovery file for `pattern`.
pub fn write(path: &Path, pattern: &Pattern) -> Result<()> {
    if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        let _ = std::fs::create_dir_all(d);
    }
    let text = format!("{HEADER}\n{}", to_toml(pattern)?);
    write_atomic(path, text.as_bytes())
}

/// A recovery file's pattern, if there is a readable one.
pub fn read(path: &Path) -> Option<std::result::Result<Pattern, String>> {
    let text = std::fs::read_to_string(path).ok()?;
    Some(
        crate::pattern::load::parse(&path.display().to_string(), &text)
            .map(|l| l.pattern)
            .map_err(|e| e.to_string()),
    )
}

/// Move a recovery file that cannot be offered out of the way (to
/// `NAME.old`), so the next change does not overwrite it. Returns where it
/// went.
pub fn set_aside(path: &Path) -> PathBuf {
    let to = PathBuf::from(format!("{}.old", path.display()));
    match std::fs::rename(path, &to) {
        Ok(()) => to,
        Err(_) => path.to_path_buf(),
    }
}

/// Remove the recovery file (nothing to do when there is none).
pub fn remove(path: &Path) {
    let _ = std::fs::remove_file(path);
}
