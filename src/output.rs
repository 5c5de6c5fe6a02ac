//! Guards on output paths, so that no command replaces the user's work.
//!
//! - An output that is one of the command's inputs is always refused: the
//!   same path, the same file through a link, or the same device and inode.
//! - An output that would replace a file that plainly is another kind
//!   (a `.toml` pattern replaced by G-code, an STL by SVG text) is refused
//!   unless the user says `--force`. A file of the same kind, or one whose
//!   kind cannot be told, is replaced as before.

use std::io::Read;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// What a file holds, as far as the guard cares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A tessera pattern (TOML).
    Pattern,
    /// A mesh: STL (binary or ASCII) or OBJ.
    Mesh,
    /// G-code.
    Gcode,
    /// An SVG drawing.
    Svg,
    /// An OpenSCAD program.
    Scad,
    /// A CSV table.
    Csv,
    /// A 3MF model (a zip package).
    Model3mf,
    /// A PNG picture.
    Png,
}

impl Kind {
    /// The name shown in messages.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Pattern => "a pattern (TOML)",
            Kind::Mesh => "a mesh",
            Kind::Gcode => "G-code",
            Kind::Svg => "an SVG drawing",
            Kind::Scad => "an OpenSCAD program",
            Kind::Csv => "a CSV table",
            Kind::Model3mf => "a 3MF model",
            Kind::Png => "a PNG picture",
        }
    }

    /// The usual file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Kind::Pattern => "toml",
            Kind::Mesh => "stl",
            Kind::Gcode => "gcode",
            Kind::Svg => "svg",
            Kind::Scad => "scad",
            Kind::Csv => "csv",
            Kind::Model3mf => "3mf",
            Kind::Png => "png",
        }
    }
}

/// True when `a` and `b` name the same file: the same device and inode
/// where both exist, else the same canonical path (for a file that is
/// not there yet, its canonical folder and its name).
pub fn same_file(a: &Path, b: &Path) -> bool {
    if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            return ma.dev() == mb.dev() && ma.ino() == mb.ino();
        }
        #[cfg(not(unix))]
        {
            let _ = (ma, mb);
        }
    }
    match (canonical(a), canonical(b)) {
        (Some(x), Some(y)) => x == y,
        _ => false,
    }
}

/// The canonical form of a path that may not exist yet.
fn canonical(p: &Path) -> Option<PathBuf> {
    if let Ok(c) = p.canonicalize() {
        return Some(c);
    }
    let name = p.file_name()?;
    let dir = p.parent().filter(|d| !d.as_os_str().is_empty());
    let dir = dir.unwrap_or(Path::new(".")).canonicalize().ok()?;
    Some(dir.join(name))
}

/// What an existing file plainly is, from its first bytes and size (and
/// its extension where the content says nothing either way). `None` for a
/// file that is not there, is empty, or is of no kind tessera knows.
pub fn sniff(path: &Path) -> Option<Kind> {
    let meta = std::fs::metadata(path).ok()?;
    if !meta.is_file() || meta.len() == 0 {
        return None;
    }
    let mut head = Vec::with_capacity(4096);
    std::fs::File::open(path)
        .ok()?
        .take(4096)
        .read_to_end(&mut head)
        .ok()?;
    // a binary STL: an 80-byte header, a count and 50 bytes a triangle
    if head.len() >= 84 {
        let n = u32::from_le_bytes([head[80], head[81], head[82], head[83]]) as u64;
        if 84 + 50 * n == meta.len() {
            return Some(Kind::Mesh);
        }
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    if head.starts_with(b"\x89PNG\r\n\x1a\n") {
        return Some(Kind::Png);
    }
    // a zip package that names a 3D model part in its first entries
    if head.starts_with(b"PK\x03\x04") {
        let model = head
            .windows(8)
            .any(|w| w == b"3dmodel." || w == b".3dmodel");
        return if model || ext.as_deref() == Some("3mf") {
            Some(Kind::Model3mf)
        } else {
            None
        };
    }
    let text = std::str::from_utf8(&head).ok().or_else(|| {
        // a multi-byte character cut at the 4 KiB mark
        let valid = std::str::from_utf8(&head).err()?.valid_up_to();
        (head.len() - valid < 4).then(|| std::str::from_utf8(&head[..valid]).ok())?
    });
    let Some(text) = text else {
        // binary, not an STL: a known extension still tells
        return ext.as_deref().and_then(by_extension);
    };
    let body = text.trim_start_matches('\u{feff}').trim_start();
    if body.starts_with("solid") && text.contains("facet") {
        return Some(Kind::Mesh);
    }
    if body.starts_with("<?xml") || body.starts_with("<svg") {
        return Some(if text.contains("<svg") {
            Kind::Svg
        } else {
            ext.as_deref().and_then(by_extension)?
        });
    }
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .take(200)
        .collect();
    let gcode = lines
        .iter()
        .filter(|l| {
            let b = l.as_bytes();
            b.len() >= 2 && matches!(b[0], b'G' | b'M' | b'T') && b[1].is_ascii_digit()
        })
        .count();
    if gcode >= 3 {
        return Some(Kind::Gcode);
    }
    let obj = lines
        .iter()
        .filter(|l| l.starts_with("v ") || l.starts_with("f ") || l.starts_with("vn "))
        .count();
    if obj >= 3 && ext.as_deref() != Some("toml") {
        return Some(Kind::Mesh);
    }
    ext.as_deref().and_then(by_extension)
}

fn by_extension(ext: &str) -> Option<Kind> {
    Some(match ext {
        "toml" => Kind::Pattern,
        "stl" | "obj" => Kind::Mesh,
        "gcode" | "gco" | "g" => Kind::Gcode,
        "svg" => Kind::Svg,
        "scad" => Kind::Scad,
        "csv" => Kind::Csv,
        "3mf" => Kind::Model3mf,
        "png" => Kind::Png,
        _ => return None,
    })
}

/// Check that writing `kind` to `output` loses nothing the user made:
/// `output` is none of `inputs`, and, unless `force`, it does not hold a
/// file of another kind. `-` (standard output) always passes.
pub fn guard(output: &Path, inputs: &[&Path], kind: Kind, force: bool) -> Result<()> {
    if output == Path::new("-") {
        return Ok(());
    }
    let shown = output.display().to_string();
    // the output's name with the kind's extension, or "new-NAME" when it
    // has that extension already
    let other = |k: Kind| {
        let named = output.with_extension(k.extension());
        let name = named
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| format!("out.{}", k.extension()));
        if named == output {
            format!("new-{name}")
        } else {
            name
        }
    };
    if let Some(input) = inputs.iter().find(|i| same_file(output, i)) {
        let is = if Path::new(&shown) == *input {
            "the output is the input file".to_string()
        } else {
            format!("the output is the input file {}", input.display())
        };
        return Err(Error::usage(
            shown.clone(),
            format!("{is}: writing {} there would replace it", kind.name()),
            format!("write the output to another file, e.g. -o {}", other(kind)),
        ));
    }
    if !force
        && let Some(there) = sniff(output)
        && there != kind
    {
        return Err(Error::usage(
            shown,
            format!(
                "the file exists and holds {}: writing {} there would replace it",
                there.name(),
                kind.name()
            ),
            format!(
                "write to another file (e.g. -o {}), or pass --force to replace it",
                other(kind)
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir() -> tempfile::TempDir {
        tempfile::tempdir().unwrap()
    }

    #[test]
    fn the_same_file_by_path_link_and_inode() {
        let d = dir();
        let a = d.path().join("a.stl");
        std::fs::write(&a, b"x").unwrap();
        assert!(same_file(&a, &a));
        // through "." and ".."
        let b = d.path().join("sub/../a.stl");
        std::fs::create_dir(d.path().join("sub")).unwrap();
        assert!(same_file(&a, &b));
        // a hard link is the same inode
        let h = d.path().join("h.stl");
        std::fs::hard_link(&a, &h).unwrap();
        assert!(same_file(&a, &h));
        // a symbolic link resolves to it
        #[cfg(unix)]
        {
            let s = d.path().join("s.stl");
            std::os::unix::fs::symlink(&a, &s).unwrap();
            assert!(same_file(&s, &a));
        }
        // a file that is not there is not the same as one that is
        assert!(!same_file(&a, &d.path().join("new.stl")));
        let other = d.path().join("b.stl");
        std::fs::write(&other, b"x").unwrap();
        assert!(!same_file(&a, &other));
    }

    #[test]
    fn sniffs_by_content_before_extension() {
        let d = dir();
        let w = |name: &str, bytes: &[u8]| {
            let p = d.path().join(name);
            std::fs::write(&p, bytes).unwrap();
            p
        };
        // a binary STL with one triangle, whose header starts with "solid"
        let mut stl = b"solid by a CAD exporter".to_vec();
        stl.resize(80, b' ');
        stl.extend_from_slice(&1u32.to_le_bytes());
        stl.extend_from_slice(&[0u8; 50]);
        assert_eq!(sniff(&w("m.bin", &stl)), Some(Kind::Mesh));
        assert_eq!(
            sniff(&w("a.txt", b"  solid x\n facet normal 0 0 1\n")),
            Some(Kind::Mesh)
        );
        assert_eq!(
            sniff(&w("p.txt", b"G21\nG90\nM82\nG1 X1 Y1\n")),
            Some(Kind::Gcode)
        );
        assert_eq!(
            sniff(&w("d.txt", b"<?xml version=\"1.0\"?>\n<svg></svg>\n")),
            Some(Kind::Svg)
        );
        assert_eq!(
            sniff(&w("o.txt", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")),
            Some(Kind::Mesh)
        );
        assert_eq!(
            sniff(&w("mine.toml", b"# a comment\nname = \"x\"\n")),
            Some(Kind::Pattern)
        );
        assert_eq!(sniff(&w("notes.txt", b"shopping list\n")), None);
        assert_eq!(sniff(&w("empty.toml", b"")), None);
        assert_eq!(sniff(&d.path().join("missing.stl")), None);
    }

    #[test]
    fn guard_refuses_inputs_always_and_other_kinds_without_force() {
        let d = dir();
        let p = d.path().join("p.toml");
        std::fs::write(&p, b"name = \"x\"\n").unwrap();
        let g = d.path().join("out.gcode");
        std::fs::write(&g, b"G21\nG90\nG1 X1\n").unwrap();

        // the input itself, with or without --force
        for force in [false, true] {
            let e = guard(&p, &[&p], Kind::Gcode, force).unwrap_err();
            assert_eq!(e.exit_code(), 2);
            let s = e.to_string();
            assert!(s.contains("the output is the input file"), "{s}");
            assert!(s.contains("help: write the output to another file"), "{s}");
        }
        // a pattern replaced by G-code: refused, unless forced
        let q = d.path().join("q.toml");
        std::fs::write(&q, b"name = \"y\"\n").unwrap();
        let e = guard(&q, &[&p], Kind::Gcode, false).unwrap_err();
        assert!(e.to_string().contains("holds a pattern (TOML)"), "{e}");
        assert!(e.to_string().contains("--force"), "{e}");
        assert!(guard(&q, &[&p], Kind::Gcode, true).is_ok());
        // G-code over G-code, a new file and standard output pass
        assert!(guard(&g, &[&p], Kind::Gcode, false).is_ok());
        assert!(guard(&d.path().join("new.gcode"), &[&p], Kind::Gcode, false).is_ok());
        assert!(guard(Path::new("-"), &[&p], Kind::Gcode, false).is_ok());
    }
}
