//! The relief as a 3MF model, for printing from another slicer
//! (PrusaSlicer reads every part of it; any 3MF reader reads the mesh).
//!
//! The package holds, beside the 3MF core parts (`[Content_Types].xml`,
//! `_rels/.rels`, `3D/3dmodel.model` in millimetres):
//!
//! - the pattern's name, tessera's version and the fabric settings as the
//!   model's metadata;
//! - the textile pauses in PrusaSlicer's own file for custom G-code per
//!   print height, `Metadata/Prusa_Slicer_custom_gcode_per_print_z.xml`:
//!   one "pause print" item per pause height (the adhesion height and
//!   every `pause_at`), which PrusaSlicer turns into its printer's pause
//!   command (`M601` by default) with the message before it.
//!
//! The relief is one object: where tiles touch, or stand on a base plate,
//! they are one solid, and splitting it would give the slicer objects
//! that share faces. One object also keeps the layout where tessera put
//! it, as PrusaSlicer moves objects one by one when it arranges them.
//!
//! PrusaSlicer applies an item at height z to the first layer whose top is
//! above z, before that layer prints. Each pause is written 1 µm above its
//! height, so it comes after the last layer at or below the height, as in
//! tessera's own G-code, whatever the other slicer's layer heights are.
//! What that route cannot do is raise the layers above the fabric by the
//! fabric's thickness: PrusaSlicer prints them at the model's heights.

use std::io::{Cursor, Write};

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesText, Event};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::mesh::Mesh;

/// PrusaSlicer's file of custom G-code per print height.
pub const PRUSA_PAUSES: &str = "Metadata/Prusa_Slicer_custom_gcode_per_print_z.xml";

/// The namespace of tessera's own metadata (`tessera:…` names).
pub const METADATA_NAMESPACE: &str = "urn:tessera:3mf:metadata";

/// How far above its height a pause is written, mm (see the module's notes).
pub const PAUSE_ABOVE: f64 = 0.001;

/// A textile pause: after the last layer at or below `height` mm.
#[derive(Clone, Debug, PartialEq)]
pub struct Pause {
    pub height: f64,
    /// Shown on the printer's screen before the pause.
    pub message: String,
}

/// What the 3MF says of the design beside its mesh.
#[derive(Clone, Debug, Default)]
pub struct About {
    /// The pattern's name (the model's title).
    pub title: String,
    /// More metadata, name and value, written as given; names of
    /// tessera's own start `tessera:` (see [`METADATA_NAMESPACE`]).
    pub metadata: Vec<(String, String)>,
    pub pauses: Vec<Pause>,
}

/// A coordinate in mm to the nearest 0.1 µm, shortest form.
fn coord(v: f64) -> String {
    let r = (v * 1e4).round() / 1e4;
    // no "-0"
    format!("{}", if r == 0.0 { 0.0 } else { r })
}

/// The 3MF package of `mesh`, as bytes. The same mesh and `about` give the
/// same bytes (entries are stamped 1980-01-01, the zip format's zero).
pub fn package(mesh: &Mesh, about: &About) -> std::io::Result<Vec<u8>> {
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let opts = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default());
    let mut put = |name: &str, bytes: &[u8]| -> std::io::Result<()> {
        zip.start_file(name, opts).map_err(std::io::Error::other)?;
        zip.write_all(bytes)
    };
    put("[Content_Types].xml", &content_types()?)?;
    put("_rels/.rels", &relationships()?)?;
    put("3D/3dmodel.model", &model(mesh, about)?)?;
    if !about.pauses.is_empty() {
        put(PRUSA_PAUSES, &pauses(&about.pauses)?)?;
    }
    let out = zip.finish().map_err(std::io::Error::other)?;
    Ok(out.into_inner())
}

fn document() -> std::io::Result<Writer<Vec<u8>>> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 1);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    Ok(w)
}

fn content_types() -> std::io::Result<Vec<u8>> {
    let mut w = document()?;
    w.create_element("Types")
        .with_attribute((
            "xmlns",
            "http://schemas.openxmlformats.org/package/2006/content-types",
        ))
        .write_inner_content(|w| {
            w.create_element("Default")
                .with_attributes([
                    ("Extension", "rels"),
                    (
                        "ContentType",
                        "application/vnd.openxmlformats-package.relationships+xml",
                    ),
                ])
                .write_empty()?;
            w.create_element("Default")
                .with_attributes([
                    ("Extension", "model"),
                    (
                        "ContentType",
                        "application/vnd.ms-package.3dmanufacturing-3dmodel+xml",
                    ),
                ])
                .write_empty()?;
            // PrusaSlicer's pause file is plain XML
            w.create_element("Default")
                .with_attributes([("Extension", "xml"), ("ContentType", "application/xml")])
                .write_empty()?;
            Ok(())
        })?;
    Ok(w.into_inner())
}

fn relationships() -> std::io::Result<Vec<u8>> {
    let mut w = document()?;
    w.create_element("Relationships")
        .with_attribute((
            "xmlns",
            "http://schemas.openxmlformats.org/package/2006/relationships",
        ))
        .write_inner_content(|w| {
            w.create_element("Relationship")
                .with_attributes([
                    ("Target", "/3D/3dmodel.model"),
                    ("Id", "rel0"),
                    (
                        "Type",
                        "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel",
                    ),
                ])
                .write_empty()?;
            Ok(())
        })?;
    Ok(w.into_inner())
}

fn model(mesh: &Mesh, about: &About) -> std::io::Result<Vec<u8>> {
    let mut w = document()?;
    w.create_element("model")
        .with_attributes([
            ("unit", "millimeter"),
            ("xml:lang", "en-US"),
            (
                "xmlns",
                "http://schemas.microsoft.com/3dmanufacturing/core/2015/02",
            ),
            // metadata of its own must be in a namespace of its own
            ("xmlns:tessera", METADATA_NAMESPACE),
        ])
        .write_inner_content(|w| {
            let meta = std::iter::once(("Title".to_string(), about.title.clone()))
                .chain(std::iter::once((
                    "Application".to_string(),
                    format!("tessera {}", env!("CARGO_PKG_VERSION")),
                )))
                .chain(about.metadata.iter().cloned());
            for (name, value) in meta {
                w.create_element("metadata")
                    .with_attribute(("name", name.as_str()))
                    .write_text_content(BytesText::new(&value))?;
            }
            w.create_element("resources").write_inner_content(|w| {
                w.create_element("object")
                    .with_attributes([
                        ("id", "1"),
                        ("type", "model"),
                        ("name", about.title.as_str()),
                    ])
                    .write_inner_content(|w| {
                        w.create_element("mesh").write_inner_content(|w| {
                            w.create_element("vertices").write_inner_content(|w| {
                                for v in &mesh.vertices {
                                    let (x, y, z) = (coord(v.x), coord(v.y), coord(v.z));
                                    w.create_element("vertex")
                                        .with_attributes([
                                            ("x", x.as_str()),
                                            ("y", y.as_str()),
                                            ("z", z.as_str()),
                                        ])
                                        .write_empty()?;
                                }
                                Ok(())
                            })?;
                            w.create_element("triangles").write_inner_content(|w| {
                                for t in &mesh.triangles {
                                    let [a, b, c] = t.map(|i| i.to_string());
                                    w.create_element("triangle")
                                        .with_attributes([
                                            ("v1", a.as_str()),
                                            ("v2", b.as_str()),
                                            ("v3", c.as_str()),
                                        ])
                                        .write_empty()?;
                                }
                                Ok(())
                            })?;
                            Ok(())
                        })?;
                        Ok(())
                    })?;
                Ok(())
            })?;
            w.create_element("build").write_inner_content(|w| {
                w.create_element("item")
                    .with_attribute(("objectid", "1"))
                    .write_empty()?;
                Ok(())
            })?;
            Ok(())
        })?;
    Ok(w.into_inner())
}

/// PrusaSlicer's custom G-code file: one "pause print" item (type 1) per
/// pause, for a single-extruder printer. `gcode` repeats the command for
/// readers older than PrusaSlicer 2.3, which knew no `type`.
fn pauses(pauses: &[Pause]) -> std::io::Result<Vec<u8>> {
    let mut w = document()?;
    w.create_element("custom_gcodes_per_print_z")
        .write_inner_content(|w| {
            for p in pauses {
                let z = coord(p.height + PAUSE_ABOVE);
                w.create_element("code")
                    .with_attributes([
                        ("print_z", z.as_str()),
                        ("type", "1"),
                        ("extruder", "1"),
                        ("color", ""),
                        ("extra", p.message.as_str()),
                        ("gcode", "M601"),
                    ])
                    .write_empty()?;
            }
            w.create_element("mode")
                .with_attribute(("value", "SingleExtruder"))
                .write_empty()?;
            Ok(())
        })?;
    Ok(w.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use std::io::Read;

    fn tetra() -> Mesh {
        Mesh {
            vertices: vec![
                DVec3::ZERO,
                DVec3::new(10.0, 0.0, 0.0),
                DVec3::new(0.0, 10.0, 0.0),
                DVec3::new(0.0, 0.0, 1.25),
            ],
            triangles: vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
        }
    }

    fn entry(bytes: &[u8], name: &str) -> String {
        let mut z = zip::ZipArchive::new(Cursor::new(bytes)).unwrap();
        let mut s = String::new();
        z.by_name(name).unwrap().read_to_string(&mut s).unwrap();
        s
    }

    #[test]
    fn the_package_holds_the_mesh_the_metadata_and_the_pauses() {
        let about = About {
            title: "swirl & co".into(),
            metadata: vec![("tessera:fabric_thickness".into(), "0.5".into())],
            pauses: vec![
                Pause {
                    height: 1.0,
                    message: "Lay the fabric".into(),
                },
                Pause {
                    height: 2.4,
                    message: "Lay the second fabric".into(),
                },
            ],
        };
        let bytes = package(&tetra(), &about).unwrap();
        let names: Vec<String> = zip::ZipArchive::new(Cursor::new(&bytes[..]))
            .unwrap()
            .file_names()
            .map(|n| n.unwrap().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "[Content_Types].xml",
                "_rels/.rels",
                "3D/3dmodel.model",
                PRUSA_PAUSES
            ]
        );
        let m = entry(&bytes, "3D/3dmodel.model");
        assert!(m.contains(r#"unit="millimeter""#), "{m}");
        assert!(m.contains(r#"<metadata name="Title">swirl &amp; co</metadata>"#));
        assert!(m.contains(&format!(
            r#"<metadata name="Application">tessera {}</metadata>"#,
            env!("CARGO_PKG_VERSION")
        )));
        assert!(m.contains(r#"<metadata name="tessera:fabric_thickness">0.5</metadata>"#));
        assert_eq!(m.matches("<vertex ").count(), 4);
        assert!(m.contains(r#"<vertex x="0" y="0" z="1.25"/>"#), "{m}");
        assert!(m.contains(r#"<triangle v1="1" v2="2" v3="3"/>"#));
        assert_eq!(m.matches("<triangle ").count(), 4);
        let p = entry(&bytes, PRUSA_PAUSES);
        // 1 µm above each pause height, in order
        let codes: Vec<&str> = p.lines().filter(|l| l.contains("<code ")).collect();
        assert_eq!(codes.len(), 2, "{p}");
        assert!(codes[0].contains(r#"print_z="1.001""#), "{p}");
        assert!(codes[0].contains(r#"type="1""#));
        assert!(codes[0].contains(r#"extra="Lay the fabric""#));
        assert!(codes[1].contains(r#"print_z="2.401""#), "{p}");
        assert!(p.contains(r#"<mode value="SingleExtruder"/>"#));
        // reproducible: the same input, the same bytes
        assert_eq!(bytes, package(&tetra(), &about).unwrap());
    }

    #[test]
    fn no_pauses_no_pause_file() {
        let bytes = package(&tetra(), &About::default()).unwrap();
        let z = zip::ZipArchive::new(Cursor::new(&bytes[..])).unwrap();
        assert!(z.index_for_name(PRUSA_PAUSES).is_none());
    }
}
