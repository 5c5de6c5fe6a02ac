//! Reading a pattern file with located errors, and writing it back.

use std::path::Path;

use toml::de::{DeTable, DeValue};

use super::validate::validate;
use super::{DEFAULT_NAME, DEFAULT_SOURCE, Pattern};
use crate::error::{Diagnostic, Error, Key, Problem, Result, path_string};
use crate::files;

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
        files::line_col(&self.text, offset)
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

    /// Locate a list of problems as one input error; a problem about a
    /// value a command-line flag gave is about the flag.
    pub fn error(&self, problems: &[Problem], pattern: Option<&Pattern>) -> Error {
        Error::Input(
            problems
                .iter()
                .map(|p| {
                    p.flag_diagnostic()
                        .unwrap_or_else(|| self.locate(p, pattern))
                })
                .collect(),
        )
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

/// The hint for a parser message on a pattern: the rule names for a rule
/// that does not exist, else the TOML hint.
fn hint_for(message: &str) -> String {
    if message.contains("unknown variant") && message.contains("replace") {
        return format!("valid rules: {}", super::spec::rule_names().join(", "));
    }
    files::toml_hint(message)
}

/// Parse and validate a pattern from text.
pub fn parse(file: &str, text: &str) -> Result<Loaded> {
    let source = Source::new(file, text);
    let pattern: Pattern = match toml::from_str(text) {
        Ok(p) => p,
        Err(e) => {
            let (offset, message) = files::toml_error(text, &e);
            let help = Some(hint_for(&message));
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

/// The file a pattern names, `name`: relative to `dir` (the pattern's
/// folder) unless it is absolute.
pub fn beside(dir: Option<&Path>, name: &str) -> std::path::PathBuf {
    match dir {
        Some(d) if Path::new(name).is_relative() => d.join(name),
        _ => Path::new(name).to_path_buf(),
    }
}

/// The pieces a garment fabric `f` names, read from `path` and laid
/// out; why not, at the fabric's key (with the index in `pieces`).
fn read_sheet(
    f: &crate::pattern::rule::Region,
    path: &Path,
    tol: f64,
) -> std::result::Result<crate::pattern::piece::Sheet, (crate::pattern::piece::Bad, Option<usize>)>
{
    use crate::pattern::piece::{self, Choice, Format, Sheet, Source};
    use crate::pattern::rule::{PIECE_SPACING, PieceAlign, PieceLine, RegionShape};
    let (format, select) = if f.shape == RegionShape::Dxf {
        (Format::Dxf, f.layer.as_deref())
    } else {
        (Format::Svg, f.id.as_deref())
    };
    let src = Source::open(path, format, f.scale, tol).map_err(|b| (b, None))?;
    let c = Choice {
        select,
        sew: f.outline == Some(PieceLine::Sew),
        grain: f.align == Some(PieceAlign::Grain),
        allowance: f.seam_allowance,
        max: crate::pattern::spec::MAX_MM,
    };
    let names = f.piece_names();
    if names.is_empty() {
        return piece::part(&src, None, &c)
            .map(|p| Sheet::laid_out(vec![p], 0.0))
            .map_err(|b| (b, None));
    }
    let several = f.pieces.is_some();
    let parts = names
        .iter()
        .enumerate()
        .map(|(i, n)| {
            piece::part(&src, Some(n), &c).map_err(|mut b| {
                // a piece of `pieces` is told at its place in the list
                if several && b.key == "piece" {
                    b.key = "pieces";
                    return (b, Some(i));
                }
                (b, None)
            })
        })
        .collect::<std::result::Result<Vec<_>, _>>()?;
    let sheet = Sheet::laid_out(parts, f.spacing.unwrap_or(PIECE_SPACING));
    let span = sheet
        .parts
        .iter()
        .flat_map(|p| p.cut.outer.iter())
        .map(|q| q.abs().max_element())
        .fold(0.0, f64::max);
    if span > c.max {
        return Err((
            piece::Bad {
                key: "pieces",
                message: format!(
                    "the pieces laid side by side reach {span:.0} mm from the origin, beyond the {:.0} mm a fabric may span",
                    c.max
                ),
                help: "print fewer pieces at once, or lay them closer (`spacing`)".into(),
            },
            None,
        ));
    }
    Ok(sheet)
}

/// Read the files the pattern names, each relative to `dir` (the
/// pattern's folder): the pictures of its image fields, and a garment
/// piece's outline for a DXF or SVG fabric. A file that cannot be read,
/// or a piece with no closed outline, is a problem at its key. [`load`]
/// does this; a pattern parsed from text alone has none: its image
/// fields read mid-grey and a piece fabric cannot be tiled.
pub fn read_files(pattern: &mut crate::pattern::Pattern, dir: Option<&Path>) -> Vec<Problem> {
    use crate::error::Key;
    use crate::pattern::sections::Field;
    let at = |name: &str| beside(dir, name);
    let mut problems = Vec::new();
    let tol = pattern.quality.tolerance;
    let f = &mut pattern.tiling.fabric;
    if let (true, Some(name)) = (f.shape.is_piece(), f.file.as_deref()) {
        match read_sheet(f, &at(name), tol) {
            Ok(sheet) => f.piece = crate::pattern::piece::Piece::of(sheet),
            Err((bad, index)) => {
                let mut path = vec![
                    Key::Field("tiling".into()),
                    Key::Field("fabric".into()),
                    Key::Field(bad.key.into()),
                ];
                path.extend(index.map(Key::Index));
                problems.push(Problem::new(path, bad.message).help(bad.help));
            }
        }
    }
    for (i, v) in pattern.tiling.vary.iter_mut().enumerate() {
        let (Field::Image, Some(name)) = (v.field, &v.file) else {
            continue;
        };
        let path = at(name);
        match crate::pattern::picture::Grey::read(&path) {
            Ok(g) => v.image = crate::pattern::picture::Picture::of(g),
            Err(e) => problems.push(
                Problem::new(
                    vec![
                        Key::Field("tiling".into()),
                        Key::Field("vary".into()),
                        Key::Index(i),
                        Key::Field("file".into()),
                    ],
                    format!("cannot read the picture {}: {e}", path.display()),
                )
                .help("a PNG file, its path relative to the pattern's folder"),
            ),
        }
    }
    problems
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
                    "patterns are .toml files; meshes (.stl, binary or ASCII, and .obj) go to info, slice and layers; G-code (.gcode) to layers; garment pieces (.dxf, .svg) to info",
                ));
            }
            let text = files::read_text(p)?;
            let mut l = parse(&p.display().to_string(), &text)?;
            let problems = read_files(&mut l.pattern, p.parent());
            if !problems.is_empty() {
                return Err(l.source.error(&problems, Some(&l.pattern)));
            }
            Ok(l)
        }
    }
}

/// The pattern as TOML, as the editor saves it. Loading it back gives an
/// equal pattern.
pub fn to_toml(p: &Pattern) -> Result<String> {
    toml::to_string(p).map_err(|e| Error::Internal(format!("cannot write pattern as TOML: {e}")))
}

/// The pattern as canonical TOML with every default written out, also
/// those that [`to_toml`] leaves out because their absence means the
/// default (the material and printer, the island area, the paint
/// stage's openings): what `tessera fmt` writes. It loads back as the
/// same design. Rounding (`paint.round`) has no value for "off", so an
/// absent one stays absent.
pub fn to_toml_spelt_out(p: &Pattern) -> Result<String> {
    use toml::{Table, Value};
    let internal =
        |e: &dyn std::fmt::Display| Error::Internal(format!("cannot write pattern as TOML: {e}"));
    let mut full = p.clone();
    let pr = &mut full.print;
    pr.material
        .get_or_insert_with(|| crate::pattern::sections::DEFAULT_MATERIAL.into());
    pr.printer
        .get_or_insert_with(|| crate::pattern::sections::DEFAULT_PRINTER.into());
    pr.min_island_area
        .get_or_insert(crate::pattern::sections::DEFAULT_ISLAND);
    let Value::Table(t) = Value::try_from(&full).map_err(|e| internal(&e))? else {
        return Err(internal(&"not a table"));
    };
    // [paint] is left out while rounding is off, and its openings while
    // they are the default: both go in, the table where it belongs
    let Value::Table(mut paint) = Value::try_from(&full.paint).map_err(|e| internal(&e))? else {
        return Err(internal(&"paint is not a table"));
    };
    if !paint.contains_key("openings") {
        let o = Value::try_from(full.paint.openings).map_err(|e| internal(&e))?;
        paint.insert("openings".into(), o);
    }
    let mut paint = Some(Value::Table(paint));
    let mut out = Table::new();
    for (k, v) in t {
        if k == "paint" {
            continue;
        }
        if k == "tiling"
            && let Some(p) = paint.take()
        {
            out.insert("paint".into(), p);
        }
        out.insert(k, v);
    }
    toml::to_string(&out).map_err(|e| internal(&e))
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
