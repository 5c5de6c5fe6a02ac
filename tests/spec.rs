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
