//! Files as the stages read and write them: text that must be UTF-8,
//! TOML documents with their errors located, and writes that never leave
//! a half-written file.

use std::path::Path;

use crate::error::{Diagnostic, Error, Result};

/// 1-based line and column (in characters) of a byte offset in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// A text file (a pattern, a profile, G-code): bytes that are not UTF-8
/// are a located error at the first of them.
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let before = String::from_utf8_lossy(&bytes[..at]);
        let (line, column) = line_col(&before, before.len());
        Error::Input(vec![Diagnostic {
            file: path.display().to_string(),
            line,
            column,
            rule: None,
            key: None,
            message: format!("byte 0x{:02x} is not UTF-8 text", bytes[at]),
            help: Some(
                "save the file as UTF-8 (a text editor's \"save with encoding\"), or remove the character"
                    .into(),
            ),
        }])
    })
}

/// Write `bytes` to `path` through a temporary file in the same folder and
/// a rename, so a failure never leaves a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_parts(path, &[bytes])
}

/// [`write_atomic`] of `parts` one after another.
pub fn write_atomic_parts(path: &Path, parts: &[&[u8]]) -> Result<()> {
    use std::io::Write;
    let werr = |source| Error::Write {
        path: path.to_path_buf(),
        source,
    };
    write_atomic_with(path, |f| -> std::io::Result<()> {
        for b in parts {
            f.write_all(b)?;
        }
        Ok(())
    })
    .map_err(werr)
}

/// Write `path` through `fill`, which is given the file to write: to a
/// file beside it first, synced, then renamed over it, so that `path`
/// is either as it was or whole. On any error the file beside it is
/// removed.
pub fn write_atomic_with<T, E: From<std::io::Error>>(
    path: &Path,
    fill: impl FnOnce(&mut std::fs::File) -> std::result::Result<T, E>,
) -> std::result::Result<T, E> {
    let tmp = beside(path);
    let result = (|| {
        let t = write_with(&tmp, fill)?;
        std::fs::rename(&tmp, path)?;
        Ok(t)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// `path` created (or emptied) and written through `fill`, then synced.
pub fn write_with<T, E: From<std::io::Error>>(
    path: &Path,
    fill: impl FnOnce(&mut std::fs::File) -> std::result::Result<T, E>,
) -> std::result::Result<T, E> {
    let mut f = std::fs::File::create(path)?;
    let t = fill(&mut f)?;
    f.sync_all()?;
    Ok(t)
}

/// A file of the temporary folder that is removed when this is dropped:
/// a slice's G-code in the editor, written there as it is made (a
/// garment panel's is hundreds of megabytes, more than the editor should
/// hold), then copied where it is asked for.
#[derive(Debug)]
pub struct Scratch {
    path: std::path::PathBuf,
}

/// The scratch files of this process still held, for [`remove_scratch`].
static LIVE: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());

/// What a scratch file's name starts with.
const SCRATCH_PREFIX: &str = ".tessera-";

impl Scratch {
    /// A new name in the temporary folder, unique to this process and
    /// this call; `ext` is its extension. The file is not made. The first
    /// one of a process clears away the scratch files of processes that
    /// are gone ([`sweep_scratch`]).
    pub fn new(ext: &str) -> Scratch {
        static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        static SWEPT: std::sync::Once = std::sync::Once::new();
        let dir = std::env::temp_dir();
        SWEPT.call_once(|| sweep_scratch(&dir));
        let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let path = dir.join(format!("{SCRATCH_PREFIX}{}-{k}.{ext}", std::process::id()));
        if let Ok(mut live) = LIVE.lock() {
            live.push(path.clone());
        }
        Scratch { path }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Its bytes copied to `path` as [`write_atomic_with`] writes.
    pub fn copy_to(&self, path: &Path) -> Result<()> {
        write_atomic_with(path, |f| -> std::io::Result<()> {
            let mut from = std::fs::File::open(&self.path)?;
            std::io::copy(&mut from, f)?;
            Ok(())
        })
        .map_err(|source| Error::Write {
            path: path.to_path_buf(),
            source,
        })
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
        if let Ok(mut live) = LIVE.lock() {
            live.retain(|p| *p != self.path);
        }
    }
}

/// Every scratch file this process still holds, removed: for a way out
/// that runs no destructors (the editor's exit when its terminal is
/// gone). A Scratch dropped after it finds its file gone.
pub fn remove_scratch() {
    if let Ok(mut live) = LIVE.lock() {
        for p in live.drain(..) {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// The scratch files in `dir` of processes that are no longer running,
/// removed: what a process killed outright (`kill -9`, a crash) left.
/// Only where a process can be looked up (`/proc`); a file whose process
/// is running, or that is another user's, is left alone.
pub fn sweep_scratch(dir: &Path) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(pid) = name
            .to_str()
            .and_then(|n| n.strip_prefix(SCRATCH_PREFIX))
            .and_then(|n| n.split_once('-'))
            .and_then(|(pid, _)| pid.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// A file written from start to end whose pages are handed to the disk
/// as it grows, every [`Writeback::EVERY`] bytes, without waiting: the
/// sync that ends [`write_with`] then waits only for the last of them (a
/// garment panel's G-code is hundreds of megabytes, which a sync at the
/// end alone took most of a second to write out).
pub struct Writeback<'a> {
    file: &'a mut std::fs::File,
    /// Where the next write goes, the end of what is written, and the
    /// end of what was handed on.
    at: u64,
    end: u64,
    handed: u64,
}

impl<'a> Writeback<'a> {
    pub const EVERY: u64 = 32 << 20;

    pub fn new(file: &'a mut std::fs::File) -> Writeback<'a> {
        Writeback {
            file,
            at: 0,
            end: 0,
            handed: 0,
        }
    }

    /// Start writing out the pages from `handed` to `end` (Linux's
    /// `sync_file_range`; elsewhere the sync at the end does it all).
    fn hand_on(&mut self) {
        #[cfg(target_os = "linux")]
        {
            use std::os::fd::AsRawFd;
            let (from, len) = (self.handed as i64, (self.end - self.handed) as i64);
            // SAFETY: the descriptor is the open file's own; the call
            // only starts the write-out of its pages and reads no memory
            // (a failure is left to the sync at the end, which reports it)
            unsafe {
                libc::sync_file_range(
                    self.file.as_raw_fd(),
                    from,
                    len,
                    libc::SYNC_FILE_RANGE_WRITE,
                );
            }
        }
        self.handed = self.end;
    }
}

impl std::io::Write for Writeback<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.at += n as u64;
        self.end = self.end.max(self.at);
        if self.end - self.handed >= Self::EVERY {
            self.hand_on();
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl std::io::Seek for Writeback<'_> {
    /// (what is written again after a seek back is left to the sync at
    /// the end)
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.at = self.file.seek(pos)?;
        self.end = self.end.max(self.at);
        Ok(self.at)
    }
}

/// The file beside `path` that it is written to before it is renamed.
fn beside(path: &Path) -> std::path::PathBuf {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    dir.join(format!(".{name}.tessera-{}.tmp", std::process::id()))
}

/// Parse any TOML document into `T`, with serde's errors located to the
/// file, line and column .
pub fn parse_toml<T: serde::de::DeserializeOwned>(file: &str, text: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let (offset, message) = toml_error(text, &e);
        let (line, column) = line_col(text, offset);
        Error::Input(vec![Diagnostic {
            file: file.to_string(),
            line,
            column,
            rule: None,
            key: None,
            help: Some(toml_hint(&message)),
            message,
        }])
    })
}

/// Where a TOML parser error points (the key itself for an unknown key)
/// and its message.
pub fn toml_error(text: &str, e: &toml::de::Error) -> (usize, String) {
    let span = e.span().unwrap_or(0..0);
    let message = e.message().trim().to_string();
    let offset = key_offset(text, &span, &message).unwrap_or(span.start);
    let message = match (
        message.strip_prefix("unknown field `"),
        table_at(text, offset),
    ) {
        (Some(rest), Some(table)) => match rest.split_once('`') {
            Some((name, tail)) => format!("unknown field `{name}` in {table}{tail}"),
            None => message,
        },
        _ => message,
    };
    (offset, message)
}

/// The table the key at `offset` is in, as the file names it: its header
/// (`[tiling]`, `[[rules]]`), with the inline table's key after it when
/// the key stands in one (`[tiling] fabric = { ... }`), or "the top level".
pub fn table_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    if !text.is_char_boundary(offset) {
        return None;
    }
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let header = before[..line_start]
        .lines()
        .rev()
        .find_map(|l| header_of(l.trim()));
    let here = &before[line_start..];
    let inline = here.rfind('{').and_then(|i| {
        let key = here[..i].trim_end().strip_suffix('=')?.trim();
        let key = key.rsplit([',', '{']).next()?.trim();
        (!key.is_empty()).then(|| key.to_string())
    });
    Some(match (header, inline) {
        (Some(h), Some(k)) => format!("{h} {k} = {{ ... }}"),
        (Some(h), None) => h,
        (None, Some(k)) => format!("{k} = {{ ... }}"),
        (None, None) => "the top level".into(),
    })
}

/// A table header line as written (`[tiling.fabric]`, `[[rules]]`), not a
/// line of a multi-line array (`[0.0, 1.0],`): its name is a key path.
fn header_of(line: &str) -> Option<String> {
    let double = line.starts_with("[[");
    let inner = line.strip_prefix(if double { "[[" } else { "[" })?;
    let end = inner.find(']')?;
    let name = inner[..end].trim();
    let first = name.chars().next()?;
    let keyish = |c: char| c.is_alphanumeric() || "_-.\" ".contains(c);
    if !(first.is_alphabetic() || first == '_' || first == '"') || !name.chars().all(keyish) {
        return None;
    }
    let close = if double { "]]" } else { "]" };
    Some(format!(
        "{}{}{close}",
        if double { "[[" } else { "[" },
        &inner[..end]
    ))
}

/// For "unknown field `x`", the offset of the key `x` inside the span the
/// parser reported (the whole table), so the message points at the typo.
fn key_offset(text: &str, span: &std::ops::Range<usize>, message: &str) -> Option<usize> {
    let name = message.strip_prefix("unknown field `")?.split('`').next()?;
    // the parser's span may be just the table's header: search on to the
    // next header
    let mut pos = span.start.min(text.len());
    for (n, line) in text[pos..].split_inclusive('\n').enumerate() {
        let t = line.trim_start();
        if n > 0 && t.starts_with('[') && pos >= span.end {
            break;
        }
        if let Some(rest) = t.strip_prefix(name)
            && rest.trim_start().starts_with('=')
        {
            return Some(pos + (line.len() - t.len()));
        }
        // inline tables: `{ ..., name = ... }`
        if let Some(i) = line
            .find(&format!(" {name} ="))
            .or_else(|| line.find(&format!("{{{name} =")))
        {
            return Some(pos + i + 1);
        }
        pos += line.len();
    }
    None
}

/// A short hint for a message of the TOML parser or of serde.
pub fn toml_hint(message: &str) -> String {
    // the word between the first pair of backticks
    let quoted = |m: &str| m.split('`').nth(1).unwrap_or("").to_string();
    if let Some(rest) = message.strip_prefix("missing field `") {
        let name = rest.split('`').next().unwrap_or("");
        return format!("add `{name} = ...` to this table (see the file format in the README)");
    }
    if message.starts_with("unknown field") {
        format!(
            "`{}` is not a key of that table: spell it as one of the keys listed, or remove it",
            quoted(message)
        )
    } else if message.starts_with("unknown variant") {
        "use one of the values listed, in quotes".to_string()
    } else if let Some(want) = message
        .strip_prefix("invalid type: ")
        .and_then(|m| m.split(", expected ").nth(1))
    {
        let example = match want.trim() {
            w if w.starts_with('f') || w.contains("float") => "a number, such as 10.0",
            w if w.starts_with('u') || w.starts_with('i') || w.contains("integer") => {
                "a whole number, such as 4"
            }
            w if w.contains("bool") => "true or false",
            w if w.contains("string") || w.contains("variant") => {
                "text in quotes, such as \"square\""
            }
            w if w.contains("sequence") || w.contains("array") => {
                "an array in brackets, such as [1.0, 2.0]"
            }
            _ => "a value of the kind named",
        };
        format!("this key takes {example}")
    } else if message.starts_with("invalid length") {
        "give as many values in the brackets as the message says, such as [2, 3]".to_string()
    } else if message.contains("duplicate key") {
        "a key may appear once in a table: keep one of them".to_string()
    } else {
        "this is not valid TOML here: a value is written key = value, text in quotes (\"...\"), a table header as [name]".to_string()
    }
}

/// Where a user's configuration `name` (a folder or a file) is looked
/// for, in order, later ones winning: `name` in the working directory,
/// then `$XDG_CONFIG_HOME/tessera/name` (or `~/.config/tessera/name`),
/// then the path in the variable `over`.
pub fn config_search(name: &str, over: &str) -> Vec<std::path::PathBuf> {
    use std::path::PathBuf;
    let mut v = vec![PathBuf::from(name)];
    // an empty variable counts as unset (as the XDG spec says), never as
    // a folder relative to the working directory
    let set = |k: &str| std::env::var_os(k).filter(|x| !x.is_empty());
    if let Some(x) = set("XDG_CONFIG_HOME") {
        v.push(PathBuf::from(x).join("tessera").join(name));
    } else if let Some(h) = set("HOME") {
        v.push(PathBuf::from(h).join(".config/tessera").join(name));
    }
    if let Some(x) = set(over) {
        v.push(PathBuf::from(x));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::{Scratch, table_at};

    /// A scratch file goes when its Scratch does (a slice stopped part
    /// way drops its own), two never share a name, and a copy is whole.
    #[test]
    fn a_scratch_file_goes_with_its_scratch() {
        let (a, b) = (Scratch::new("gcode"), Scratch::new("gcode"));
        assert_ne!(a.path(), b.path());
        std::fs::write(a.path(), b"G28\n").unwrap();
        let dir = tempfile::tempdir().unwrap();
        let to = dir.path().join("out.gcode");
        a.copy_to(&to).unwrap();
        assert_eq!(std::fs::read(&to).unwrap(), b"G28\n");
        let kept = a.path().to_path_buf();
        assert!(kept.exists());
        drop(a);
        assert!(!kept.exists(), "the file outlived its Scratch");
        // one whose file was never made goes quietly
        drop(b);
    }

    /// What a process that is gone left is cleared away; what a running
    /// one holds, and what is not a scratch file, stays.
    #[test]
    fn a_gone_process_s_scratch_files_are_swept() {
        let dir = tempfile::tempdir().unwrap();
        // (above the largest process id Linux gives)
        let gone = dir.path().join(".tessera-4194305-0.gcode");
        let running = dir
            .path()
            .join(format!(".tessera-{}-7.gcode", std::process::id()));
        let other = dir.path().join(".tessera-notes.txt");
        for f in [&gone, &running, &other] {
            std::fs::write(f, b"x").unwrap();
        }
        super::sweep_scratch(dir.path());
        if std::path::Path::new("/proc/self").exists() {
            assert!(!gone.exists(), "a gone process's file stayed");
        }
        assert!(running.exists() && other.exists());
    }

    #[test]
    fn an_unknown_key_is_named_with_its_table() {
        let text = "name = \"x\"\nbogus = 1\n[primitive]\nshape = \"polygon\"\nvertices = [\n  [0.0, 0.0],\n  [5.0]\n]\nwhat = 2\n[tiling]\nfabric = { shape = \"rect\", nope = 3 }\n[[rules]]\nrule = \"repeat\"\nodd = 1\n";
        let at = |k: &str| table_at(text, text.find(k).unwrap()).unwrap();
        assert_eq!(at("bogus"), "the top level");
        assert_eq!(at("what"), "[primitive]");
        assert_eq!(at("nope"), "[tiling] fabric = { ... }");
        assert_eq!(at("odd"), "[[rules]]");
    }

    #[test]
    fn the_parser_message_names_the_table() {
        #[derive(serde::Deserialize, Debug)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct T {
            a: Option<u32>,
        }
        #[derive(serde::Deserialize, Debug)]
        #[allow(dead_code)]
        struct Top {
            tiling: T,
        }
        let text = "[tiling]\na = 1\nwhat = 2\n";
        let e = toml::from_str::<Top>(text).unwrap_err();
        let (offset, msg) = super::toml_error(text, &e);
        assert_eq!(&text[offset..offset + 4], "what");
        assert!(
            msg.starts_with("unknown field `what` in [tiling], expected"),
            "{msg}"
        );
    }
}
