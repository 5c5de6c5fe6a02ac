//! Reading a pattern file with located errors, and writing it back.

use std::path::Path;

use toml::de::{DeTable, DeValue};

use super::validate::validate;
use super::{DEFAULT_NAME, DEFAULT_SOURCE, Pattern};
use crate::error::{Diagnostic, Error, Key, Problem, Result, path_string};

/// The text a pattern came from, for locating problems found later.
#[derive(Clone, Debug)]
pub struct Source {
    /// File name as shown in messages.
    pub file: String,
    pub text: String,
}

/// A pattern together with its source.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub pattern: Pattern,
    pub source: Source,
}

impl Source {
    pub fn new(file: impl Into<String>, text: impl Into<String>) -> Source {
        Source {
            file: file.into(),
            text: text.into(),
        }
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        (line, before[line_start..].chars().count() + 1)
    }

    /// Byte span of the deepest existing part of a key path.
    fn span_of(&self, path: &[Key]) -> Option<std::ops::Range<usize>> {
        let doc = DeTable::parse(&self.text).ok()?;
        let mut span = None;
        let mut cur: Option<&DeValue> = None;
        let root = doc.get_ref();
        for (depth, k) in path.iter().enumerate() {
            let next = match (k, cur) {
                (Key::Field(f), None) if depth == 0 => find_key(root, f),
                (Key::Field(f), Some(DeValue::Table(t))) => find_key(t, f),
                (Key::Index(i), Some(DeValue::Array(a))) => {
                    a.get(*i).map(|v| (v.span(), v.get_ref()))
                }
                _ => None,
            };
            match next {
                Some((s, v)) => {
                    span = Some(s);
                    cur = Some(v);
                }
                None => break,
            }
        }
        span
    }

    /// Rule index (0-based) whose table contains a byte offset.
    fn rule_at(&self, offset: usize) -> Option<usize> {
        // Tables of `[[rules]]` are found by their headers: the spans that
        // the parser gives array-of-table entries cover the keys only.
        let mut idx: Option<usize> = None;
        let mut count = 0usize;
        let mut pos = 0usize;
        for line in self.text.split_inclusive('\n') {
            let t = line.trim_start();
            if t.starts_with('[') {
                let header: String = t.chars().filter(|c| !c.is_whitespace()).collect();
                let in_rules = header.starts_with("[[rules]]") || header.starts_with("[rules.");
                if pos > offset {
                    break;
                }
                if header.starts_with("[[rules]]") {
                    idx = Some(count);
                    count += 1;
                } else if !in_rules {
                    idx = None;
                }
            }
            pos += line.len();
            if pos > offset {
                break;
            }
        }
        idx
    }

    fn diagnostic(
        &self,
        offset: usize,
        message: String,
        help: Option<String>,
        key: Option<String>,
        pattern: Option<&Pattern>,
        rule: Option<usize>,
    ) -> Diagnostic {
        let (line, column) = self.line_col(offset);
        let rule = rule.or_else(|| self.rule_at(offset)).map(|i| {
            let name = pattern
                .and_then(|p| p.rules.get(i))
                .map(|r| r.name().to_string())
                .or_else(|| self.rule_name_from_text(i))
                .unwrap_or_else(|| "?".into());
            (i + 1, name)
        });
        Diagnostic {
            file: self.file.clone(),
            line,
            column,
            rule,
            key,
            message,
            help,
        }
    }

    fn rule_name_from_text(&self, i: usize) -> Option<String> {
        let doc = DeTable::parse(&self.text).ok()?;
        let (_, rules) = find_key(doc.get_ref(), "rules")?;
        let DeValue::Array(a) = rules else {
            return None;
        };
        let DeValue::Table(t) = a.get(i)?.get_ref() else {
            return None;
        };
        let (_, v) = find_key(t, "rule")?;
        v.as_str().map(str::to_string)
    }

    /// Locate a problem found after parsing.
    pub fn locate(&self, p: &Problem, pattern: Option<&Pattern>) -> Diagnostic {
        let offset = self.span_of(&p.path).map_or(0, |s| s.start);
        let key = if p.path.is_empty() {
            None
        } else {
            Some(path_string(&p.path))
        };
        self.diagnostic(
            offset,
            p.message.clone(),
            p.help.clone(),
            key,
            pattern,
            p.rule_index(),
        )
    }

    /// Locate a list of problems as one input error.
    pub fn error(&self, problems: &[Problem], pattern: Option<&Pattern>) -> Error {
        Error::Input(problems.iter().map(|p| self.locate(p, pattern)).collect())
    }
}

fn find_key<'a, 'i>(
    t: &'a DeTable<'i>,
    name: &str,
) -> Option<(std::ops::Range<usize>, &'a DeValue<'i>)> {
    t.iter()
        .find(|(k, _)| k.get_ref().as_ref() == name)
        .map(|(k, v)| (k.span().start..v.span().end, v.get_ref()))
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

/// A short hint for common serde messages.
fn hint_for(message: &str) -> Option<String> {
    // the word between the first pair of backticks
    let quoted = |m: &str| m.split('`').nth(1).unwrap_or("").to_string();
    if let Some(rest) = message.strip_prefix("missing field `") {
        let name = rest.split('`').next().unwrap_or("");
        return Some(format!(
            "add `{name} = ...` to this table (see the file format in the README)"
        ));
    }
    if message.contains("unknown variant") && message.contains("replace") {
        return Some(format!(
            "valid rules: {}",
            super::rule::RULE_NAMES.join(", ")
        ));
    }
    if message.contains("missing field `rule`") {
        return Some(format!(
            "every [[rules]] entry needs rule = one of: {}",
            super::rule::RULE_NAMES.join(", ")
        ));
    }
    Some(if message.starts_with("unknown field") {
        format!(
            "`{}` is not a key of this table: spell it as one of the keys listed, or remove it",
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
    })
}

/// Parse any TOML document into `T`, with serde's errors located to the
/// file, line and column (used for profiles too).
pub fn parse_toml<T: serde::de::DeserializeOwned>(file: &str, text: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        let message = e.message().trim().to_string();
        let offset = key_offset(text, &span, &message).unwrap_or(span.start);
        let help = hint_for(&message);
        Error::Input(vec![
            Source::new(file, text).diagnostic(offset, message, help, None, None, None),
        ])
    })
}

/// Parse and validate a pattern from text.
pub fn parse(file: &str, text: &str) -> Result<Loaded> {
    let source = Source::new(file, text);
    let pattern: Pattern = match toml::from_str(text) {
        Ok(p) => p,
        Err(e) => {
            let span = e.span().unwrap_or(0..0);
            let message = e.message().trim().to_string();
            let offset = key_offset(text, &span, &message).unwrap_or(span.start);
            let help = hint_for(&message);
            return Err(Error::Input(vec![
                source.diagnostic(offset, message, help, None, None, None),
            ]));
        }
    };
    let problems = validate(&pattern);
    if !problems.is_empty() {
        return Err(source.error(&problems, Some(&pattern)));
    }
    Ok(Loaded { pattern, source })
}

/// Load a pattern file, or the embedded default when `path` is `None`.
pub fn load(path: Option<&Path>) -> Result<Loaded> {
    match path {
        None => parse(DEFAULT_NAME, DEFAULT_SOURCE),
        Some(p) => {
            // a file named for another format is not read as a pattern
            if let Some(ext) = p
                .extension()
                .map(|e| e.to_string_lossy().to_ascii_lowercase())
                && ext != "toml"
            {
                return Err(Error::usage(
                    p.display().to_string(),
                    format!("a .{ext} file is not a pattern"),
                    "patterns are .toml files; meshes (.stl, binary or ASCII, and .obj) go to info, slice and layers; G-code (.gcode) to layers",
                ));
            }
            let text = read_text(p)?;
            parse(&p.display().to_string(), &text)
        }
    }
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
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Error::Input(vec![crate::error::Diagnostic {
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

/// The pattern as TOML, as the editor saves it. Loading it back gives an
/// equal pattern.
pub fn to_toml(p: &Pattern) -> Result<String> {
    toml::to_string(p).map_err(|e| Error::Internal(format!("cannot write pattern as TOML: {e}")))
}

/// Write `bytes` to `path` through a temporary file in the same folder and
/// a rename, so a failure never leaves a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let werr = |source| Error::Write {
        path: path.to_path_buf(),
        source,
    };
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tessera-{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(werr(e));
    }
    Ok(())
}

/// The 1-based numbers of the lines of a TOML text that hold a comment: a
/// `#` outside a string. Multi-line strings are followed across lines.
pub fn comment_lines(text: &str) -> Vec<usize> {
    #[derive(PartialEq)]
    enum In {
        Code,
        Basic,
        Literal,
        MultiBasic,
        MultiLiteral,
    }
    let mut state = In::Code;
    let mut found = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let b = line.as_bytes();
        let mut i = 0;
        while i < b.len() {
            let rest = &b[i..];
            match state {
                In::Code => {
                    if rest.starts_with(b"\"\"\"") {
                        state = In::MultiBasic;
                        i += 3;
                        continue;
                    } else if rest.starts_with(b"'''") {
                        state = In::MultiLiteral;
                        i += 3;
                        continue;
                    }
                    match b[i] {
                        b'#' => {
                            found.push(n + 1);
                            break;
                        }
                        b'"' => state = In::Basic,
                        b'\'' => state = In::Literal,
                        _ => {}
                    }
                }
                In::Basic => match b[i] {
                    b'\\' => i += 1,
                    b'"' => state = In::Code,
                    _ => {}
                },
                In::Literal => {
                    if b[i] == b'\'' {
                        state = In::Code;
                    }
                }
                In::MultiBasic => {
                    if b[i] == b'\\' {
                        i += 1;
                    } else if rest.starts_with(b"\"\"\"") {
                        state = In::Code;
                        i += 3;
                        continue;
                    }
                }
                In::MultiLiteral => {
                    if rest.starts_with(b"'''") {
                        state = In::Code;
                        i += 3;
                        continue;
                    }
                }
            }
            i += 1;
        }
        // single-line strings end with their line
        if matches!(state, In::Basic | In::Literal) {
            state = In::Code;
        }
    }
    found
}

#[cfg(test)]
mod comment_tests {
    use super::comment_lines;

    #[test]
    fn finds_comments_outside_strings_only() {
        let t = "# top\nname = \"a # b\" # tail\nx = 'c # d'\ns = \"\"\"\n# in a string\n\"\"\"\ny = 1\n  # indented\n";
        assert_eq!(comment_lines(t), vec![1, 2, 8]);
        assert!(comment_lines("name = \"x\"\n").is_empty());
        assert_eq!(comment_lines("a = \"q\\\"#\" # c\n"), vec![1]);
    }
}
