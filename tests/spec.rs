//! The field spec and the validator agree: every number the editor can
//! step a field to, from its least to its most, is one the validator
//! accepts as a value, for every field of every entry of each fixture.

use tessera::edit::fields::{Entry, Kind, fields, set};
use tessera::error::path_string;
use tessera::pattern::validate::validate;

mod common;

#[test]
fn every_field_accepts_its_own_range() {
    let (mut checked, mut wrong) = (0, Vec::new());
    for path in common::fixture_paths() {
        let p = tessera::pattern::load::load(Some(&path)).unwrap().pattern;
        for e in Entry::all(&p) {
            for f in fields(e, &p) {
                let Kind::Num { min, max, int, .. } = f.kind else {
                    continue;
                };
                for v in [min, max] {
                    let mut t = e.table(&p);
                    let value = if int {
                        toml::Value::Integer(v as i64)
                    } else {
                        toml::Value::Float(v)
                    };
                    // an array element needs the array's other elements
                    let fill = [toml::Value::Float(1.0), toml::Value::Float(1.0)];
                    set(&mut t, f.path, Some(value), &fill);
                    let mut q = p.clone();
                    if e.store(&mut q, t).is_err() {
                        continue;
                    }
                    let key = f.path.split('.').next().unwrap_or("");
                    // refusals of the value itself (a key that does not
                    // apply to the shape or mode, or conflicts with
                    // another, is the parameter panel's to show, not a range)
                    let refused: Vec<String> = validate(&q)
                        .iter()
                        .filter(|x| {
                            [
                                "out of range",
                                "must be greater than",
                                "negative",
                                "collapse",
                            ]
                            .iter()
                            .any(|w| x.message.contains(w))
                        })
                        .map(|x| path_string(&x.path))
                        .filter(|s| s.ends_with(key) || s.contains(&format!(".{key}.")))
                        .collect();
                    if !refused.is_empty() {
                        wrong.push(format!(
                            "{}: {:?} {} = {v} is inside the editor's range but refused at {refused:?}",
                            path.file_name().unwrap().display(),
                            e,
                            f.path
                        ));
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    assert!(checked > 500, "only {checked} values checked");
}

/// What the editor shows for an absent key (its spec default) is what the
/// build uses: the value serde fills in for the key, or, for a key the
/// build resolves itself, the build's own default. `base_thickness` once
/// showed 0.6 mm while the relief built 1.0 mm.
#[test]
fn every_spec_default_is_what_the_build_uses() {
    use tessera::edit::fields::get;
    // the keys whose absence the build resolves (an Option in the file)
    let resolved = [("base_thickness", tessera::relief::DEFAULT_BASE)];
    let mut compared = 0;
    let mut wrong = Vec::new();
    for kind in ["extrude", "loft", "hollow"] {
        // every section empty but what the relief kind and a plate need
        let empty = tessera::pattern::load::parse(
            "empty.toml",
            &format!("[primitive]\nshape = \"square\"\nsize = 10.0\n\n[relief]\nkind = \"{kind}\"\nbase = \"region\"\n"),
        )
        .unwrap()
        .pattern;
        for e in [Entry::Tiling, Entry::Relief, Entry::Print] {
            let t = e.table(&empty);
            for f in fields(e, &empty) {
                let Kind::Num { .. } = f.kind else { continue };
                let Some(want) = f.default.number() else {
                    continue;
                };
                let got = match get(&t, f.path) {
                    Some(v) => v.as_float().or(v.as_integer().map(|i| i as f64)),
                    None => resolved.iter().find(|r| r.0 == f.path).map(|r| r.1),
                };
                if let Some(got) = got {
                    compared += 1;
                    if (got - want).abs() > 1e-9 {
                        wrong.push(format!(
                            "{e:?} {}: the editor shows {want}, the build uses {got}",
                            f.path
                        ));
                    }
                }
            }
        }
    }
    wrong.sort();
    wrong.dedup();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    assert!(compared > 20, "only {compared} defaults compared");
}

/// An enum's words (`words!`) are the ones serde reads and writes, each
/// value's own: the spec's choices and the editor offer only words a file
/// takes.
fn words_are_serdes<T>(what: &str, all: &[T], names: &[&str], wrong: &mut Vec<String>)
where
    T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + Copy + std::fmt::Debug,
{
    #[derive(serde::Serialize, serde::Deserialize)]
    struct One<T> {
        v: T,
    }
    if all.len() != names.len() {
        wrong.push(format!(
            "{what}: {} values, {} words",
            all.len(),
            names.len()
        ));
    }
    for (v, w) in all.iter().zip(names) {
        let written = toml::to_string(&One { v: *v }).unwrap_or_default();
        if written.trim() != format!("v = \"{w}\"") {
            wrong.push(format!(
                "{what}: {v:?} is written {written:?}, its word is {w:?}"
            ));
        }
        match toml::from_str::<One<T>>(&format!("v = \"{w}\"")) {
            Ok(o) if o.v == *v => {}
            Ok(o) => wrong.push(format!("{what}: {w:?} reads as {:?}, not {v:?}", o.v)),
            Err(e) => wrong.push(format!("{what}: {w:?} does not read: {e}")),
        }
    }
}

#[test]
fn every_enums_words_are_the_ones_files_take() {
    use tessera::geom::clip::Join;
    use tessera::pattern::rule::{Anchor, BezierMode, MirrorAxis, ScreenTest};
    use tessera::pattern::sections::{Alternate, BaseMode, Lattice, ReliefKind, Trim};
    use tessera::pattern::{PaintMode, ShapeKind};
    let mut wrong = Vec::new();
    words_are_serdes("ShapeKind", ShapeKind::ALL, ShapeKind::NAMES, &mut wrong);
    words_are_serdes("PaintMode", PaintMode::ALL, PaintMode::NAMES, &mut wrong);
    words_are_serdes("Join", Join::ALL, Join::NAMES, &mut wrong);
    words_are_serdes("Anchor", Anchor::ALL, Anchor::NAMES, &mut wrong);
    words_are_serdes("MirrorAxis", MirrorAxis::ALL, MirrorAxis::NAMES, &mut wrong);
    words_are_serdes("ScreenTest", ScreenTest::ALL, ScreenTest::NAMES, &mut wrong);
    words_are_serdes("BezierMode", BezierMode::ALL, BezierMode::NAMES, &mut wrong);
    words_are_serdes("Lattice", Lattice::ALL, Lattice::NAMES, &mut wrong);
    words_are_serdes("Alternate", Alternate::ALL, Alternate::NAMES, &mut wrong);
    words_are_serdes("Trim", Trim::ALL, Trim::NAMES, &mut wrong);
    words_are_serdes("ReliefKind", ReliefKind::ALL, ReliefKind::NAMES, &mut wrong);
    words_are_serdes("BaseMode", BaseMode::ALL, BaseMode::NAMES, &mut wrong);
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
