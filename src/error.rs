//! Errors. Bad input ([`Error::Input`]) carries diagnostics that name the
//! file, line and column, the rule in the stack and what would be valid;
//! the binary maps it to exit code 2. Internal faults are a separate variant.

use std::fmt;
use std::path::PathBuf;

/// One step of a path into the pattern file: a key or an array index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Key {
    Field(String),
    Index(usize),
}

/// Build a key path: `path!["rules", 2, "count"]`.
#[macro_export]
macro_rules! path {
    ($($k:expr),* $(,)?) => { vec![$($crate::error::Key::from($k)),*] };
}

impl From<&str> for Key {
    fn from(s: &str) -> Key {
        Key::Field(s.to_string())
    }
}
impl From<String> for Key {
    fn from(s: String) -> Key {
        Key::Field(s)
    }
}
impl From<usize> for Key {
    fn from(i: usize) -> Key {
        Key::Index(i)
    }
}

/// Render a key path as `rules[2].count`.
pub fn path_string(p: &[Key]) -> String {
    let mut s = String::new();
    for k in p {
        match k {
            Key::Field(f) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(f);
            }
            Key::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// A fault in the input found after parsing, located by key path.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub path: Vec<Key>,
    pub message: String,
    /// What would be valid.
    pub help: Option<String>,
    /// The command-line flag that gave the value at fault, as typed
    /// (`--pause-at 50`): the message is then about the flag, not the
    /// file, which may not hold the key at all.
    pub flag: Option<String>,
}

impl Problem {
    pub fn new(path: Vec<Key>, message: impl Into<String>) -> Problem {
        Problem {
            path,
            message: message.into(),
            help: None,
            flag: None,
        }
    }

    /// A problem with `section.key`, and what would be valid there.
    pub fn field(
        section: &str,
        key: &str,
        message: impl Into<String>,
        help: impl Into<String>,
    ) -> Problem {
        Problem::new(vec![Key::from(section), Key::from(key)], message).help(help)
    }

    /// The same problem, about the value `flag` gave, where one did.
    pub fn from_flag(mut self, flag: Option<&str>) -> Problem {
        self.flag = flag.map(str::to_string);
        self
    }

    /// The problem as a message about its flag, where a flag gave the
    /// value at fault: the flag stands where a file would, with no line.
    pub fn flag_diagnostic(&self) -> Option<Diagnostic> {
        Some(Diagnostic {
            file: self.flag.clone()?,
            line: 0,
            column: 0,
            rule: None,
            key: None,
            message: self.message.clone(),
            help: self.help.clone(),
        })
    }

    /// [`Problem::flag_diagnostic`] as an input error.
    pub fn flag_error(&self) -> Option<Error> {
        self.flag_diagnostic().map(|d| Error::Input(vec![d]))
    }

    pub fn help(mut self, h: impl Into<String>) -> Problem {
        self.help = Some(h.into());
        self
    }

    /// The rule index (0-based) this problem is in, if any.
    pub fn rule_index(&self) -> Option<usize> {
        match self.path.as_slice() {
            [Key::Field(f), Key::Index(i), ..] if f == "rules" => Some(*i),
            _ => None,
        }
    }
}

/// A located message about bad input.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    pub file: String,
    pub line: usize,
    pub column: usize,
    /// Rule number in the stack (1-based, as shown to users) and its name.
    pub rule: Option<(usize, String)>,
    /// Key path such as `rules[2].count`, when known.
    pub key: Option<String>,
    pub message: String,
    pub help: Option<String>,
}

/// A rule as users see it named: `rule 2 (repeat)`, numbered from 1.
pub fn rule_title(number: usize, name: &str) -> String {
    format!("rule {number} ({name})")
}

impl Diagnostic {
    /// The message after the rule it is in, as the command line and the
    /// editor's status line both say it: `rule 2 (repeat): count must be…`.
    pub fn in_rule(&self) -> String {
        match &self.rule {
            Some((n, name)) => format!("{}: {}", rule_title(*n, name), self.message),
            None => self.message.clone(),
        }
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // a diagnostic about an option, or a file without lines (a binary
        // mesh), has no position (line 0): none is made up
        if self.line == 0 {
            write!(f, "{}: ", self.file)?;
        } else {
            write!(f, "{}:{}:{}: ", self.file, self.line, self.column)?;
        }
        write!(f, "{}", self.in_rule())?;
        if let Some(k) = &self.key {
            write!(f, " [at {k}]")?;
        }
        if let Some(h) = &self.help {
            write!(f, "\n  help: {h}")?;
        }
        Ok(())
    }
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The input is wrong; every diagnostic says where and why.
    #[error("{}", .0.iter().map(|d| d.to_string()).collect::<Vec<_>>().join("\n"))]
    Input(Vec<Diagnostic>),
    /// A file that is not there or not readable (bad input too).
    #[error("cannot read {}: {source}\n  help: {}", path.display(), io_help(source, false))]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file that is not a usable mesh.
    #[error("{}: {message}{}", path.display(), help.as_ref().map(|h| format!("\n  help: {h}")).unwrap_or_default())]
    BadMesh {
        path: PathBuf,
        message: String,
        help: Option<String>,
    },
    /// An output that could not be written.
    #[error("cannot write {}: {source}\n  help: {}", path.display(), io_help(source, true))]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// An outside program (OpenSCAD) that is missing or failed.
    #[error("{tool}: {message}{}", help.as_ref().map(|h| format!("\n  help: {h}")).unwrap_or_default())]
    Tool {
        tool: String,
        message: String,
        help: Option<String>,
    },
    /// A fault of tessera's own, not of the input.
    #[error("internal error: {0}")]
    Internal(String),
    /// The user stopped the command (Ctrl-C): what was under way and what
    /// was left as it was.
    #[error("interrupted: {0}")]
    Interrupted(String),
}

/// What to do about a file that could not be read or written.
fn io_help(e: &std::io::Error, writing: bool) -> &'static str {
    use std::io::ErrorKind as K;
    match (e.kind(), writing) {
        (K::NotFound, false) => {
            "check the file's name and folder (the path is relative to where tessera runs)"
        }
        (K::NotFound, true) => "the folder must exist: create it first, or write somewhere else",
        (K::PermissionDenied, false) => "the file is not readable by you: check its permissions",
        (K::PermissionDenied, true) => {
            "the folder or file is not writable by you: check the permissions, or write somewhere else"
        }
        (K::IsADirectory, _) => "name a file, not a folder",
        (K::InvalidData, _) => "the file is not text that tessera can read",
        (_, true) => "check that the disk has room and the folder is writable",
        (_, false) => "check that the file exists and can be read",
    }
}

impl Error {
    /// True when the fault lies in what the user gave: the input, or an
    /// output path that cannot be written (exit code 2).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            Error::Input(_) | Error::Read { .. } | Error::BadMesh { .. } | Error::Write { .. }
        )
    }
}

impl Error {
    /// Bad input that is not in a file (a command-line value, a profile
    /// name): `what` stands where the file name would.
    pub fn usage(
        what: impl Into<String>,
        message: impl Into<String>,
        help: impl Into<String>,
    ) -> Error {
        Error::Input(vec![Diagnostic {
            file: what.into(),
            line: 0,
            column: 0,
            rule: None,
            key: None,
            message: message.into(),
            help: Some(help.into()),
        }])
    }

    /// The exit code of the binary: 2 for bad input, 3 when an outside
    /// program is missing or failed, 130 when the user interrupted it (as
    /// a shell reports Ctrl-C), 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        if self.is_bad_input() {
            2
        } else if matches!(self, Error::Tool { .. }) {
            3
        } else if matches!(self, Error::Interrupted(_)) {
            130
        } else {
            1
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
