//! Mesh files: binary STL (through stl_io), ASCII STL and OBJ written here;
//! STL (either kind, read here) and OBJ (through tobj) read back.

use std::io::Write;
use std::path::Path;

use glam::DVec3;

use super::Mesh;
use crate::error::{Error, Result};
use crate::files::write_atomic;

/// Mesh file kinds, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Stl,
    Obj,
}

pub fn kind_of(path: &Path) -> Option<Kind> {
    match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
        "stl" => Some(Kind::Stl),
        "obj" => Some(Kind::Obj),
        _ => None,
    }
}

fn normal(m: &Mesh, t: &[u32; 3]) -> DVec3 {
    let [a, b, c] = m.triangle(t);
    (b - a).cross(c - a).normalize_or_zero()
}

fn v32(p: DVec3) -> stl_io::Vector<f32> {
    stl_io::Vector::new([p.x as f32, p.y as f32, p.z as f32])
}

/// Binary STL bytes.
pub fn stl_binary(m: &Mesh) -> Vec<u8> {
    let tris: Vec<stl_io::Triangle> = m
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = m.triangle(t);
            stl_io::Triangle {
                normal: v32(normal(m, t)),
                vertices: [v32(a), v32(b), v32(c)],
            }
        })
        .collect();
    let mut out = Vec::with_capacity(84 + 50 * tris.len());
    stl_io::write_stl(&mut out, tris.iter()).expect("writing to memory");
    out
}

/// ASCII STL bytes.
pub fn stl_ascii(m: &Mesh, name: &str) -> Vec<u8> {
    let mut s = Vec::with_capacity(m.triangles.len() * 260);
    let _ = writeln!(s, "solid {name}");
    for t in &m.triangles {
        let n = normal(m, t);
        let _ = writeln!(
            s,
            "  facet normal {:e} {:e} {:e}\n    outer loop",
            n.x as f32, n.y as f32, n.z as f32
        );
        for p in m.triangle(t) {
            let _ = writeln!(
                s,
                "      vertex {:e} {:e} {:e}",
                p.x as f32, p.y as f32, p.z as f32
            );
        }
        let _ = writeln!(s, "    endloop\n  endfacet");
    }
    let _ = writeln!(s, "endsolid {name}");
    s
}

/// OBJ bytes: shared vertices, 1-based faces.
pub fn obj(m: &Mesh, name: &str) -> Vec<u8> {
    let mut s = Vec::with_capacity(m.vertices.len() * 40 + m.triangles.len() * 24);
    let _ = writeln!(s, "# tessera mesh, units mm\no {name}");
    for p in &m.vertices {
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    for t in &m.triangles {
        let _ = writeln!(s, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s
}

/// Write a mesh, the format chosen by the extension.
pub fn write(m: &Mesh, path: &Path, ascii: bool, name: &str) -> Result<()> {
    let bytes = match kind_of(path) {
        Some(Kind::Stl) if ascii => stl_ascii(m, name),
        Some(Kind::Stl) => stl_binary(m),
        Some(Kind::Obj) => obj(m, name),
        None => {
            return Err(Error::BadMesh {
                path: path.to_path_buf(),
                message: "unknown mesh format".into(),
                help: Some("name the output .stl or .obj".into()),
            });
        }
    };
    write_atomic(path, &bytes)
}

fn bad(path: &Path, message: impl Into<String>, help: &str) -> Error {
    Error::BadMesh {
        path: path.to_path_buf(),
        message: message.into(),
        help: Some(help.into()),
    }
}

/// Read an STL (binary or ASCII) or OBJ file. A binary STL is streamed
/// from the file, its triangles taken a block at a time, so that only
/// the mesh is held, never the file's bytes beside it (10 million
/// triangles are 500 MB of file and 120 MB of mesh).
pub fn read(path: &Path) -> Result<Mesh> {
    let read_error = |source| Error::Read {
        path: path.to_path_buf(),
        source,
    };
    match kind_of(path) {
        Some(Kind::Stl) => {
            if let Some(m) = streamed_binary_stl(path).map_err(read_error)? {
                return finish_stl(path, m);
            }
            let bytes = std::fs::read(path).map_err(read_error)?;
            read_stl(path, &bytes)
        }
        Some(Kind::Obj) => read_obj(path),
        None => Err(bad(
            path,
            "not a mesh file",
            "tessera reads .stl (binary or ASCII) and .obj meshes",
        )),
    }
}

fn read_stl(path: &Path, bytes: &[u8]) -> Result<Mesh> {
    let help = STL_HELP;
    // binary when the size is 84 + 50 bytes a triangle, whatever the
    // header says (many CAD exporters start it with "solid"); else ASCII,
    // which may have white space before "solid"
    let count = (bytes.len() >= 84)
        .then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64);
    let binary_size = count.is_some_and(|n| 84 + 50 * n == bytes.len() as u64);
    let body = bytes.trim_ascii_start();
    let ascii = !binary_size && body.len() >= 5 && body[..5].eq_ignore_ascii_case(b"solid");
    let m = if binary_size {
        binary_stl(&mut &bytes[84..], (bytes.len() - 84) / 50)
            .map_err(|e| bad(path, format!("cannot read STL: {e}"), help))?
    } else if ascii {
        ascii_stl(body).map_err(|e| bad(path, format!("cannot read STL: {e}"), help))?
    } else if let Some(n) = count {
        return Err(bad(
            path,
            format!(
                "not ASCII STL, and a binary STL of {n} triangles is {} bytes, this file is {}",
                84 + 50 * n,
                bytes.len()
            ),
            help,
        ));
    } else {
        return Err(bad(
            path,
            format!(
                "{} bytes is too short for a binary STL, and it is not ASCII STL",
                bytes.len()
            ),
            help,
        ));
    };
    finish_stl(path, m)
}

/// What every STL must be once read: some triangles, every corner usable.
fn finish_stl(path: &Path, m: Mesh) -> Result<Mesh> {
    if m.triangles.is_empty() {
        return Err(bad(path, "the STL holds no triangles", STL_HELP));
    }
    usable_corners(path, &m)?;
    Ok(m)
}

const STL_HELP: &str = "an STL file is either ASCII (`solid … facet … endsolid`) or binary (80-byte header, triangle count, 50 bytes a triangle)";

/// The file as a binary STL read block by block, when its size is that of
/// the triangle count its header gives (else `None`: ASCII, or broken).
fn streamed_binary_stl(path: &Path) -> std::io::Result<Option<Mesh>> {
    use std::io::Read;
    let mut f = std::fs::File::open(path)?;
    let len = f.metadata()?.len();
    let mut head = [0u8; 84];
    if len < 84 || f.read_exact(&mut head).is_err() {
        return Ok(None);
    }
    let n = u32::from_le_bytes([head[80], head[81], head[82], head[83]]) as u64;
    if 84 + 50 * n != len {
        return Ok(None);
    }
    binary_stl(
        &mut std::io::BufReader::with_capacity(1 << 16, f),
        n as usize,
    )
    .map(Some)
}

/// The largest coordinate a mesh may have, mm (a kilometre): beyond it the
/// file is in other units or broken.
pub const MAX_COORDINATE: f64 = 1e6;

/// Every corner of every face a finite number within [`MAX_COORDINATE`].
fn usable_corners(path: &Path, m: &Mesh) -> Result<()> {
    let bad_corner = |v: &glam::DVec3| !v.is_finite() || v.abs().max_element() > MAX_COORDINATE;
    if let Some((k, t)) = m
        .triangles
        .iter()
        .enumerate()
        .find(|(_, t)| t.iter().any(|&v| bad_corner(&m.vertices[v as usize])))
    {
        let v = t.map(|i| m.vertices[i as usize]);
        let finite = v.iter().all(|c| c.is_finite());
        return Err(bad(
            path,
            format!(
                "triangle {} has a corner that is {} ({}, {}, {})",
                k + 1,
                if finite {
                    "more than a kilometre from the origin"
                } else {
                    "not a finite number"
                },
                v[0],
                v[1],
                v[2]
            ),
            if finite {
                "export the mesh in millimetres, placed near the origin"
            } else {
                "re-export the mesh from its CAD program; every coordinate must be a number"
            },
        ));
    }
    Ok(())
}

/// A mesh read corner by corner, corners that are the same bits shared
/// (as STL stores every triangle's corners again).
#[derive(Default)]
struct Welded {
    mesh: Mesh,
    index: crate::geom::hash::FastMap<[u32; 3], u32>,
}

impl Welded {
    fn corner(&mut self, v: [f32; 3]) -> u32 {
        let m = &mut self.mesh;
        *self.index.entry(v.map(f32::to_bits)).or_insert_with(|| {
            m.vertices
                .push(DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64));
            (m.vertices.len() - 1) as u32
        })
    }
}

/// The `n` triangles of a binary STL after its header (its size already
/// checked).
fn binary_stl(r: &mut impl std::io::Read, n: usize) -> std::io::Result<Mesh> {
    let mut w = Welded::default();
    w.mesh.triangles.reserve(n);
    let mut rec = [0u8; 50];
    for _ in 0..n {
        r.read_exact(&mut rec)?;
        let f = |o: usize| f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]]);
        let tri = [12, 24, 36].map(|o| w.corner([f(o), f(o + 4), f(o + 8)]));
        w.mesh.triangles.push(tri);
    }
    Ok(w.mesh)
}

/// The most of a line an error about an ASCII STL shows.
const SHOWN_CHARS: usize = 60;

/// What an error about an ASCII STL shows for a line that is no text.
const NOT_TEXT: &str =
    "bytes that are not text (a binary STL whose size is not its triangle count's?)";

/// An ASCII STL's triangles: `solid [name]`, then facets (`facet normal
/// …`, `outer loop`, three `vertex x y z`, `endloop`, `endfacet`) up to
/// `endsolid`, and maybe more solids after it. Words may be spaced and
/// cased as exporters do; a normal is not read (it is worked out from
/// the corners). A line that breaks the form is named by its number.
fn ascii_stl(text: &[u8]) -> std::result::Result<Mesh, String> {
    #[derive(Clone, Copy, PartialEq)]
    enum Want {
        Solid,
        Facet,
        Loop,
        Vertex(usize),
        EndLoop,
        EndFacet,
    }
    let mut w = Welded::default();
    let mut want = Want::Solid;
    let mut tri = [0u32; 3];
    for (n, line) in text.split(|&b| b == b'\n').enumerate() {
        let mut words = line
            .split(u8::is_ascii_whitespace)
            .filter(|t| !t.is_empty());
        let Some(first) = words.next() else {
            continue;
        };
        let is = |k: &str| first.eq_ignore_ascii_case(k.as_bytes());
        let expected = match want {
            Want::Solid if is("solid") => {
                want = Want::Facet;
                continue;
            }
            Want::Solid => "`solid`",
            Want::Facet if is("facet") => {
                want = Want::Loop;
                continue;
            }
            Want::Facet if is("endsolid") => {
                want = Want::Solid;
                continue;
            }
            Want::Facet => "`facet normal nx ny nz` or `endsolid`",
            Want::Loop if is("outer") => {
                want = Want::Vertex(0);
                continue;
            }
            Want::Loop => "`outer loop`",
            Want::Vertex(k) if is("vertex") => {
                let Some(xyz) = three_numbers(words) else {
                    return Err(format!(
                        "line {}: a vertex is three numbers, found {}",
                        n + 1,
                        shown(line)
                    ));
                };
                tri[k] = w.corner(xyz);
                want = if k == 2 {
                    Want::EndLoop
                } else {
                    Want::Vertex(k + 1)
                };
                continue;
            }
            Want::Vertex(_) => "`vertex x y z` (a facet has three)",
            Want::EndLoop if is("endloop") => {
                want = Want::EndFacet;
                continue;
            }
            Want::EndLoop => "`endloop` (a facet has three vertices)",
            Want::EndFacet if is("endfacet") => {
                w.mesh.triangles.push(tri);
                want = Want::Facet;
                continue;
            }
            Want::EndFacet => "`endfacet`",
        };
        return Err(format!(
            "line {}: expected {expected}, found {}",
            n + 1,
            shown(line)
        ));
    }
    if want != Want::Solid {
        return Err(format!(
            "the file ends before `endsolid`, after {} whole facets: it may be cut short",
            w.mesh.triangles.len()
        ));
    }
    Ok(w.mesh)
}

/// Exactly three numbers, the rest of a `vertex` line.
fn three_numbers<'a>(mut words: impl Iterator<Item = &'a [u8]>) -> Option<[f32; 3]> {
    let mut xyz = [0f32; 3];
    for slot in &mut xyz {
        *slot = std::str::from_utf8(words.next()?).ok()?.parse().ok()?;
    }
    words.next().is_none().then_some(xyz)
}

/// An ASCII STL's line as its errors show it: as far as fits a line; a
/// line that is no text (a binary file that starts with "solid") not
/// at all.
fn shown(line: &[u8]) -> String {
    match std::str::from_utf8(line.trim_ascii()) {
        Ok(text) if !text.chars().any(char::is_control) => {
            let mut s: String = text.chars().take(SHOWN_CHARS).collect();
            if text.chars().count() > SHOWN_CHARS {
                s.push('…');
            }
            format!("`{s}`")
        }
        _ => NOT_TEXT.into(),
    }
}

fn read_obj(path: &Path) -> Result<Mesh> {
    let help = "an OBJ mesh needs `v x y z` vertex lines and `f a b c` faces";
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj(path, &opts)
        .map_err(|e| bad(path, format!("cannot read OBJ: {e}"), help))?;
    let mut m = Mesh::default();
    for model in models {
        let base = m.vertices.len() as u32;
        let p = &model.mesh.positions;
        m.vertices.extend(
            p.chunks_exact(3)
                .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)),
        );
        m.triangles.extend(
            model
                .mesh
                .indices
                .chunks_exact(3)
                .map(|c| [base + c[0], base + c[1], base + c[2]]),
        );
    }
    if m.triangles.is_empty() {
        return Err(bad(path, "the OBJ holds no faces", help));
    }
    if m.triangles
        .iter()
        .flatten()
        .any(|&i| i as usize >= m.vertices.len())
    {
        return Err(bad(
            path,
            "a face refers to a vertex that is not there",
            help,
        ));
    }
    usable_corners(path, &m)?;
    Ok(m)
}

/// What importing a foreign mesh found and did.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Import {
    /// The check of the file as read.
    pub as_read: super::check::Report,
    pub repairs: super::repair::Repairs,
    /// The check after the repairs.
    pub repaired: super::check::Report,
}

/// Read a mesh and repair what is safe to repair.
pub fn import(path: &Path) -> Result<(Mesh, Import)> {
    Ok(import_read(read(path)?))
}

/// [`import`] of a mesh already read.
pub fn import_read(m: Mesh) -> (Mesh, Import) {
    // the mesh as read is checked beside its repair
    let (as_read, (m, repairs)) = rayon::join(
        || super::check::check(&m),
        || {
            let mut r = m.clone();
            let repairs = super::repair::repair(&mut r);
            (r, repairs)
        },
    );
    // nothing repaired leaves the mesh as it was read, face for face
    let repaired = if repairs.any() {
        super::check::check(&m)
    } else {
        as_read.clone()
    };
    (
        m,
        Import {
            as_read,
            repairs,
            repaired,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::{NOT_TEXT, ascii_stl};

    const FACET: &str = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";

    /// Two facets that share an edge share its corners; spacing, case,
    /// carriage returns and a second solid are read as exporters write them.
    #[test]
    fn an_ascii_stl_is_read_with_its_corners_shared() {
        let second = FACET.replace("vertex 0 0 0", "vertex 1 1 0");
        let text =
            format!("solid a\n{FACET}  \r\n{second}endsolid a\r\nSOLID b\n{FACET}ENDSOLID\n");
        let m = ascii_stl(text.as_bytes()).unwrap();
        assert_eq!(m.triangles.len(), 3);
        assert_eq!(m.vertices.len(), 4);
        assert_eq!(m.triangles[0], m.triangles[2]);
    }

    /// A broken file is refused with the line that breaks it, and one cut
    /// short is not taken for a whole one.
    #[test]
    fn a_broken_ascii_stl_names_its_line() {
        let err = |t: String| ascii_stl(t.as_bytes()).unwrap_err();
        let e = err(format!(
            "solid a\n{}",
            FACET.replace("vertex 1 0 0", "vertex 1 zero 0")
        ));
        assert!(
            e.starts_with("line 5: a vertex is three numbers, found `vertex 1 zero 0`"),
            "{e}"
        );
        let e = err(format!("solid a\n{}", FACET.replace("vertex 0 1 0\n", "")));
        assert!(e.starts_with("line 6: expected `vertex x y z`"), "{e}");
        let cut: String = FACET.lines().take(4).map(|l| format!("{l}\n")).collect();
        let e = err(format!("solid a\n{FACET}{cut}"));
        assert!(
            e.contains("ends before `endsolid`, after 1 whole facets"),
            "{e}"
        );
        let e = err(format!("solid a\n{}\n", "x".repeat(100)));
        assert!(e.starts_with("line 2: expected `facet normal"), "{e}");
        assert!(e.ends_with(&format!("`{}…`", "x".repeat(60))), "{e}");
        let e = err("solid a\n\x1b[2J\u{7}\n".into());
        assert!(e.ends_with(&format!("found {NOT_TEXT}")), "{e}");
        let mut bytes = b"solid a\n".to_vec();
        bytes.extend([0xff, 0xfe, 0x80]);
        let e = ascii_stl(&bytes).unwrap_err();
        assert!(e.ends_with(&format!("found {NOT_TEXT}")), "{e}");
        let e = err(format!("solid a\n{FACET}endsolid\nnot a solid\n"));
        assert!(e.starts_with("line 10: expected `solid`"), "{e}");
    }
}
