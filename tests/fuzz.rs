//! Fuzzing on stable Rust, through proptest: the pattern parser, validator
//! and pipeline, and the mesh reader, fed the fixtures and meshes with
//! random edits, and random bytes. Nothing may panic; every refusal is a
//! located error with a help line; whatever is accepted works on; each
//! case stays within a time and memory budget, so a regression to
//! minutes or gigabytes shows up here.
//!
//! In CI it runs a bounded number of cases (`FUZZ_CASES`, default 256 per
//! target, a few seconds); for a longer run:
//!
//! ```text
//! FUZZ_CASES=20000 cargo test --release --test fuzz
//! ```

use std::time::{Duration, Instant};

use proptest::prelude::*;

mod common;
use common::cube_triangles;

use tessera::pattern::load::{parse, to_toml};

/// The most one case may take, build and all.
const CASE_BUDGET: Duration = Duration::from_secs(20);
/// The most the whole run may hold at its peak (resident memory).
const MEMORY_BUDGET_MB: u64 = 3000;

fn cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

fn fixtures() -> Vec<String> {
    common::fixture_paths()
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect()
}

/// Peak resident memory of this process so far, MB (Linux; 0 elsewhere).
fn peak_mb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok())
        })
        .map_or(0, |kb| kb / 1024)
}

/// One edit of a text: replace, insert or delete at a place, with pieces
/// that matter to TOML and to the schema.
#[derive(Clone, Debug)]
enum Edit {
    Replace(usize, String),
    Insert(usize, String),
    Delete(usize, usize),
}

fn piece() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("500".to_string()),
        Just("0.0001".to_string()),
        Just("\"".to_string()),
        Just("[".to_string()),
        Just("]".to_string()),
        Just("=".to_string()),
        Just("\n".to_string()),
        Just("\n[[rules]]\nrule = \"repeat\"\ncount = 40\n".to_string()),
        Just("\n[[rules]]\nrule = \"mirror\"\naxis = \"x\"\n".to_string()),
        Just("\n[[rules]]\nrule = \"bezier\"\nmode = \"bend\"\n".to_string()),
        Just("\n[tiling]\ncount = [3, 3]\n".to_string()),
        Just("\n[relief]\nkind = \"hollow\"\n".to_string()),
        "[a-z_]{1,12}",
        "[0-9.eE+-]{1,8}",
        any::<char>().prop_map(|c| c.to_string()),
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), piece()).prop_map(|(i, s)| Edit::Replace(i, s)),
        (any::<usize>(), piece()).prop_map(|(i, s)| Edit::Insert(i, s)),
        (any::<usize>(), 1usize..20).prop_map(|(i, n)| Edit::Delete(i, n)),
    ]
}

/// `text` with the edits applied, each at a char boundary.
fn apply(text: &str, edits: &[Edit]) -> String {
    let mut t = text.to_string();
    let at = |t: &str, i: usize| {
        let mut k = i % (t.len() + 1);
        while !t.is_char_boundary(k) {
            k -= 1;
        }
        k
    };
    for e in edits {
        match e {
            Edit::Replace(i, s) => {
                let a = at(&t, *i);
                let b = at(&t, a + s.len().min(4)).max(a);
                t.replace_range(a..b, s);
            }
            Edit::Insert(i, s) => {
                let a = at(&t, *i);
                t.insert_str(a, s);
            }
            Edit::Delete(i, n) => {
                let a = at(&t, *i);
                let b = at(&t, a + n).max(a);
                t.replace_range(a..b, "");
            }
        }
    }
    t
}

/// Every error line is located in `file` and has a help line.
fn well_formed(e: &tessera::error::Error, file: &str) -> Result<(), TestCaseError> {
    let text = e.to_string();
    prop_assert!(e.exit_code() == 2, "exit {} for {}", e.exit_code(), text);
    let errors = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("help:"))
        .count();
    let helps = text
        .lines()
        .filter(|l| l.trim_start().starts_with("help:"))
        .count();
    prop_assert!(text.starts_with(file), "not located: {}", text);
    prop_assert!(
        helps >= 1 && helps == errors,
        "{} errors, {} help lines: {}",
        errors,
        helps,
        text
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, .. ProptestConfig::default() })]

    /// A fixture with random edits: refused with a located error and a
    /// help line, or built, meshed and checked, within the budget; what
    /// is accepted saves and loads back equal.
    #[test]
    fn patterns_are_refused_clearly_or_work_on(which in any::<usize>(), edits in proptest::collection::vec(edit(), 1..4)) {
        let all = fixtures();
        let text = apply(&all[which % all.len()], &edits);
        let started = Instant::now();
        match parse("fuzz.toml", &text) {
            Err(e) => well_formed(&e, "fuzz.toml")?,
            Ok(l) => {
                let back = parse("saved.toml", &to_toml(&l.pattern).unwrap()).unwrap();
                prop_assert_eq!(&back.pattern, &l.pattern);
                match tessera::design::build(&l) {
                    Err(e) => well_formed(&e, "fuzz.toml")?,
                    Ok(b) => match tessera::pipeline::mesh(&l, &b) {
                        Err(e) => well_formed(&e, "fuzz.toml")?,
                        Ok(m) => {
                            prop_assert!(m.vertices.iter().all(|v| v.is_finite()));
                            if let Ok(limits) = tessera::check::Limits::of(&l.pattern) {
                                let _ = tessera::check::check(&l.pattern, &b, Some(&m), &limits);
                            }
                        }
                    },
                }
            }
        }
        prop_assert!(started.elapsed() < CASE_BUDGET, "{:?} for\n{}", started.elapsed(), text);
        prop_assert!(peak_mb() < MEMORY_BUDGET_MB, "{} MB at the peak", peak_mb());
    }

    /// Mesh files: a valid binary or ASCII STL or OBJ with random byte
    /// edits, or random bytes, under each name. Read with finite
    /// coordinates, or refused naming the file with a help line.
    #[test]
    fn meshes_are_read_or_refused_clearly(
        kind in 0usize..3,
        flips in proptest::collection::vec((any::<usize>(), any::<u8>()), 0..6),
        cut in proptest::option::of(any::<usize>()),
        noise in proptest::option::of(proptest::collection::vec(any::<u8>(), 0..300)),
    ) {
        let d = tempfile::tempdir().unwrap();
        let (name, mut bytes) = match kind {
            0 => ("m.stl", binary_cube()),
            1 => ("m.stl", common::ascii_cube("").into_bytes()),
            _ => ("m.obj", obj_cube().into_bytes()),
        };
        if let Some(n) = noise {
            bytes = n;
        }
        for (i, b) in &flips {
            if !bytes.is_empty() {
                let k = i % bytes.len();
                bytes[k] = *b;
            }
        }
        if let Some(c) = cut {
            bytes.truncate(c % (bytes.len() + 1));
        }
        let p = d.path().join(name);
        std::fs::write(&p, &bytes).unwrap();
        let started = Instant::now();
        match tessera::mesh::io::import(&p) {
            Ok((m, _)) => prop_assert!(m.vertices.iter().all(|v| v.is_finite())),
            Err(e) => {
                let text = e.to_string();
                prop_assert!(e.exit_code() == 2, "{}", text);
                prop_assert!(text.contains(&p.display().to_string()), "{}", text);
                prop_assert!(text.contains("help:"), "{}", text);
            }
        }
        prop_assert!(started.elapsed() < CASE_BUDGET);
    }
}

fn binary_cube() -> Vec<u8> {
    common::binary("", &cube_triangles())
}

fn obj_cube() -> String {
    let mut s = String::new();
    for i in 0..8 {
        let c = common::corner(glam::DVec3::ZERO, glam::DVec3::splat(10.0), i);
        s.push_str(&format!("v {} {} {}\n", c.x, c.y, c.z));
    }
    for [a, b, c] in common::CUBE_FACES {
        s.push_str(&format!("f {} {} {}\n", a + 1, b + 1, c + 1));
    }
    s
}
