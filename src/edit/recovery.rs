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
use crate::files::write_atomic;
use crate::pattern::Pattern;
use crate::pattern::load::to_toml;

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
    // beside the pattern, so its pictures and pieces are where the pattern's are
    let read = crate::pattern::load::parse(&path.display().to_string(), &text).and_then(|mut l| {
        let problems = crate::pattern::load::read_files(&mut l.pattern, path.parent());
        if problems.is_empty() {
            Ok(l.pattern)
        } else {
            Err(l.source.error(&problems, Some(&l.pattern)))
        }
    });
    Some(read.map_err(|e| e.to_string()))
}

/// Move a recovery file that cannot be offered out of the way, so the
/// next change does not overwrite it: to `NAME.old`, or, when that is
/// taken by an earlier one, the first free `NAME.old.1`, `NAME.old.2`, ….
/// Nothing set aside before is replaced. Returns where it went.
pub fn set_aside(path: &Path) -> PathBuf {
    match keep_copy(path) {
        Some(to) => {
            let _ = std::fs::remove_file(path);
            to
        }
        None => path.to_path_buf(),
    }
}

/// A second name for the file at `path`, as [`set_aside`] chooses it, so
/// that what is written over `path` next leaves this content there.
pub fn keep_copy(path: &Path) -> Option<PathBuf> {
    let base = format!("{}.old", path.display());
    let to = std::iter::once(PathBuf::from(&base))
        .chain((1..10_000).map(|k| PathBuf::from(format!("{base}.{k}"))))
        .find(|p| std::fs::symlink_metadata(p).is_err())?;
    // a hard link fails if `to` appeared meanwhile, where a rename would
    // replace it
    std::fs::hard_link(path, &to).ok().map(|()| to)
}

/// Remove the recovery file (nothing to do when there is none).
pub fn remove(path: &Path) {
    let _ = std::fs::remove_file(path);
}

#[cfg(test)]
mod tests {
    use super::set_aside;

    #[test]
    fn setting_aside_never_replaces_an_earlier_one() {
        let d = tempfile::tempdir().unwrap();
        let rec = d.path().join(".p.toml.recover");
        let mut went = Vec::new();
        for k in 0..3 {
            std::fs::write(&rec, format!("broken {k}")).unwrap();
            went.push(set_aside(&rec));
            assert!(!rec.exists());
        }
        let names: Vec<String> = went
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                ".p.toml.recover.old",
                ".p.toml.recover.old.1",
                ".p.toml.recover.old.2"
            ]
        );
        for (k, p) in went.iter().enumerate() {
            assert_eq!(std::fs::read_to_string(p).unwrap(), format!("broken {k}"));
        }
    }
}
