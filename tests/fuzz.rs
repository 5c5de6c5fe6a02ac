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
//!
//! The spec-driven fuzzer below takes every number of every fixture (and
//! of the printer and material profiles) to its bounds, past them and to
//! 0, −1, 2³¹, ±1e308, NaN, inf and a string, and runs check, render and
//! slice on each in a child process limited to 2 GB of address space and
//! 10 s (30 s for a test build's unoptimised binary). CI runs 300 pattern
//! cases and 240 profile cases spread over all of them; every case:
//!
//! ```text
//! FUZZ_SPEC_CASES=all cargo test --release --test fuzz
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
    // a failure's seed is kept in tests/fuzz.proptest-regressions (commit
    // it), and re-run first on every later run
    #![proptest_config(ProptestConfig {
        cases: cases(),
        failure_persistence: Some(Box::new(proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions"))),
        .. ProptestConfig::default()
    })]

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
                let mut s = tessera::pipeline::Session::loaded(l.clone());
                match s.located(tessera::pipeline::Session::built) {
                    Err(e) => well_formed(&e, "fuzz.toml")?,
                    Ok(b) => match s.located(tessera::pipeline::Session::mesh) {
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

// ---------------------------------------------------------------------
// The spec-driven fuzzer: every numeric field of every fixture, set to
// each extreme, run through check, render and slice in a child process
// with an address-space limit and a time limit.

/// A place in a pattern's TOML: table keys and array indices.
#[derive(Clone, Debug, PartialEq)]
enum Seg {
    Key(String),
    Idx(usize),
}

fn dotted(loc: &[Seg]) -> String {
    let mut s = String::new();
    for g in loc {
        match g {
            Seg::Key(k) if s.is_empty() => s.push_str(k),
            Seg::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Seg::Idx(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Every number in a TOML document (integers and floats, in tables,
/// inline tables, arrays and arrays of tables), with whether it is an
/// integer.
fn numbers(doc: &toml_edit::DocumentMut) -> Vec<(Vec<Seg>, bool)> {
    fn item(it: &toml_edit::Item, at: &mut Vec<Seg>, out: &mut Vec<(Vec<Seg>, bool)>) {
        match it {
            toml_edit::Item::Value(v) => value(v, at, out),
            toml_edit::Item::Table(t) => {
                for (k, v) in t.iter() {
                    at.push(Seg::Key(k.to_string()));
                    item(v, at, out);
                    at.pop();
                }
            }
            toml_edit::Item::ArrayOfTables(a) => {
                for (i, t) in a.iter().enumerate() {
                    at.push(Seg::Idx(i));
                    for (k, v) in t.iter() {
                        at.push(Seg::Key(k.to_string()));
                        item(v, at, out);
                        at.pop();
                    }
                    at.pop();
                }
            }
            toml_edit::Item::None => {}
        }
    }
    fn value(v: &toml_edit::Value, at: &mut Vec<Seg>, out: &mut Vec<(Vec<Seg>, bool)>) {
        match v {
            toml_edit::Value::Integer(_) => out.push((at.clone(), true)),
            toml_edit::Value::Float(_) => out.push((at.clone(), false)),
            toml_edit::Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    at.push(Seg::Idx(i));
                    value(x, at, out);
                    at.pop();
                }
            }
            toml_edit::Value::InlineTable(t) => {
                for (k, x) in t.iter() {
                    at.push(Seg::Key(k.to_string()));
                    value(x, at, out);
                    at.pop();
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    item(doc.as_item(), &mut Vec::new(), &mut out);
    out
}

/// The document with the number at `loc` replaced by `new`.
fn with_value(doc: &toml_edit::DocumentMut, loc: &[Seg], new: toml_edit::Value) -> String {
    fn in_value(v: &mut toml_edit::Value, loc: &[Seg], new: toml_edit::Value) {
        match (loc.first(), v) {
            (None, v) => {
                let decor = v.decor().clone();
                *v = new;
                *v.decor_mut() = decor;
            }
            (Some(Seg::Idx(i)), toml_edit::Value::Array(a)) => {
                if let Some(x) = a.get_mut(*i) {
                    in_value(x, &loc[1..], new)
                }
            }
            (Some(Seg::Key(k)), toml_edit::Value::InlineTable(t)) => {
                if let Some(x) = t.get_mut(k) {
                    in_value(x, &loc[1..], new)
                }
            }
            _ => {}
        }
    }
    fn in_item(it: &mut toml_edit::Item, loc: &[Seg], new: toml_edit::Value) {
        match (loc.first(), it) {
            (_, toml_edit::Item::Value(v)) => in_value(v, loc, new),
            (Some(Seg::Key(k)), toml_edit::Item::Table(t)) => {
                if let Some(x) = t.get_mut(k) {
                    in_item(x, &loc[1..], new)
                }
            }
            (Some(Seg::Idx(i)), toml_edit::Item::ArrayOfTables(a)) => {
                if let (Some(t), Some(Seg::Key(k))) = (a.get_mut(*i), loc.get(1))
                    && let Some(x) = t.get_mut(k)
                {
                    in_item(x, &loc[2..], new)
                }
            }
            _ => {}
        }
    }
    let mut d = doc.clone();
    in_item(d.as_item_mut(), loc, new);
    d.to_string()
}

/// The editor's bounds of the field at `loc` (its spec), where it has
/// one: min, max and whether it is whole.
fn spec_bounds(p: &tessera::pattern::Pattern, loc: &[Seg]) -> Option<(f64, f64)> {
    use tessera::pattern::spec::{Entry, Kind, all_fields};
    let (entry, rest) = match loc {
        [Seg::Key(k), rest @ ..] if k == "primitive" => (Entry::Primitive, rest),
        [Seg::Key(k), Seg::Idx(i), rest @ ..] if k == "rules" => (Entry::Rule(*i), rest),
        [Seg::Key(k), rest @ ..] if k == "tiling" => (Entry::Tiling, rest),
        [Seg::Key(k), rest @ ..] if k == "relief" => (Entry::Relief, rest),
        [Seg::Key(k), rest @ ..] if k == "print" => (Entry::Print, rest),
        _ => return None,
    };
    let path = rest
        .iter()
        .map(|g| match g {
            Seg::Key(k) => k.clone(),
            Seg::Idx(i) => i.to_string(),
        })
        .collect::<Vec<_>>()
        .join(".");
    all_fields(entry, p).into_iter().find_map(|f| match f.kind {
        Kind::Num { min, max, .. } if f.path == path => Some((min, max)),
        _ => None,
    })
}

/// What the fuzzer puts in a field: its bounds and just past each, 0, −1,
/// 2³¹, ±1e308, NaN, inf, and a value of the wrong type.
fn extremes(bounds: Option<(f64, f64)>, int: bool) -> Vec<(String, toml_edit::Value)> {
    let mut v: Vec<(String, toml_edit::Value)> = Vec::new();
    let num = |x: f64| -> toml_edit::Value {
        if int && x.fract() == 0.0 && x.abs() < 9e18 {
            toml_edit::Value::from(x as i64)
        } else {
            toml_edit::Value::from(x)
        }
    };
    if let Some((lo, hi)) = bounds {
        let step = if int {
            1.0
        } else {
            (hi - lo).abs().max(1e-3) * 1e-3
        };
        for (name, x) in [
            ("min", lo),
            ("max", hi),
            ("below min", lo - step),
            ("above max", hi + step),
        ] {
            v.push((format!("{name} {x}"), num(x)));
        }
    }
    for x in [
        0.0,
        -1.0,
        2147483648.0,
        1e308,
        -1e308,
        f64::NAN,
        f64::INFINITY,
    ] {
        v.push((format!("{x}"), num(x)));
    }
    v.push(("a string".into(), toml_edit::Value::from("x")));
    v
}

/// One spec-fuzzer case: a fixture with one field changed.
struct SpecCase {
    fixture: String,
    field: String,
    value: String,
    text: String,
}

fn spec_cases() -> Vec<SpecCase> {
    let mut per_fixture: Vec<Vec<SpecCase>> = Vec::new();
    for path in common::fixture_paths() {
        let text = std::fs::read_to_string(&path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let doc: toml_edit::DocumentMut = text.parse().unwrap();
        let pattern = tessera::pattern::load::parse(&name, &text).unwrap().pattern;
        let mut cases = Vec::new();
        for (loc, int) in numbers(&doc) {
            for (value, v) in extremes(spec_bounds(&pattern, &loc), int) {
                cases.push(SpecCase {
                    fixture: name.clone(),
                    field: dotted(&loc),
                    value,
                    text: with_value(&doc, &loc, v),
                });
            }
        }
        // a fixed shuffle, so a bounded run meets every field and value
        let mut k = 0x9E37_79B9_7F4A_7C15u64 ^ name.len() as u64;
        for i in (1..cases.len()).rev() {
            k = k
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            cases.swap(i, (k >> 33) as usize % (i + 1));
        }
        per_fixture.push(cases);
    }
    // round robin over the fixtures
    let mut out = Vec::new();
    let longest = per_fixture.iter().map(Vec::len).max().unwrap_or(0);
    let mut iters: Vec<_> = per_fixture.into_iter().map(|v| v.into_iter()).collect();
    for _ in 0..longest {
        for it in &mut iters {
            if let Some(c) = it.next() {
                out.push(c);
            }
        }
    }
    out
}

/// How many spec-fuzzer cases to run: `FUZZ_SPEC_CASES` (all of them
/// with `all`), else a share that fits a CI run.
fn spec_case_count(all: usize) -> usize {
    match std::env::var("FUZZ_SPEC_CASES").ok().as_deref() {
        Some("all") => all,
        Some(n) => n.parse().unwrap_or(all).min(all),
        None => 300.min(all),
    }
}

/// The most one command of a case may take: 10 s for the release binary;
/// a test build's binary is unoptimised, so it has three times that.
fn command_budget() -> f64 {
    if cfg!(debug_assertions) { 30.0 } else { 10.0 }
}

const SPEC_MEMORY_MB: u64 = 2048;

/// Every numeric field of every fixture at its bounds, just past them, at
/// 0, −1, 2³¹, ±1e308, NaN and inf, and as a string: `check`, then (for a
/// design check takes) `render` and `slice`, each in a child process
/// limited to 2 GB of address space and the time budget. Each must finish
/// on its own, and either work or refuse with a located error (the case's
/// file named first, a help line) and exit 2: never a crash, an abort on
/// a refused allocation, or a run killed at the limit.
#[test]
fn every_field_at_every_extreme_is_done_or_refused_within_budget() {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let all = spec_cases();
    let n = spec_case_count(all.len());
    let cases = &all[..n];
    let dir = tempfile::tempdir().unwrap();
    // the fixtures' side files, where the cases look for them
    let fx = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures");
    std::os::unix::fs::symlink(fx.join("pieces"), dir.path().join("pieces")).unwrap();
    std::os::unix::fs::symlink(fx.join("gradient.png"), dir.path().join("gradient.png")).unwrap();
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::<String>::new());
    let stats = Mutex::new((0usize, 0.0f64, String::new(), 0.0f64, String::new()));
    let budget = command_budget();
    std::thread::scope(|s| {
        for w in 0..2 {
            let (next, failures, stats, dir) = (&next, &failures, &stats, dir.path());
            s.spawn(move || {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(c) = cases.get(i) else { break };
                    let file = dir.join(format!("case{w}.toml"));
                    std::fs::write(&file, &c.text).unwrap();
                    let (stl, gcode) = (
                        dir.join(format!("case{w}.stl")),
                        dir.join(format!("case{w}.gcode")),
                    );
                    let about = format!("{} with {} = {}", c.fixture, c.field, c.value);
                    let os = |s: &str| std::ffi::OsString::from(s);
                    let runs: [Vec<std::ffi::OsString>; 3] = [
                        vec![os("check"), file.clone().into()],
                        vec![
                            os("render"),
                            file.clone().into(),
                            os("-o"),
                            stl.clone().into(),
                            os("--force"),
                        ],
                        vec![
                            os("slice"),
                            file.clone().into(),
                            os("-o"),
                            gcode.clone().into(),
                            os("--force"),
                        ],
                    ];
                    for args in &runs {
                        let a: Vec<&std::ffi::OsStr> = args.iter().map(|x| x.as_os_str()).collect();
                        let r = common::limited(&a, SPEC_MEMORY_MB, budget);
                        {
                            let mut st = stats.lock().unwrap();
                            st.0 += 1;
                            let what = format!("{} ({})", about, args[0].to_string_lossy());
                            if r.seconds > st.1 {
                                st.1 = r.seconds;
                                st.2 = what.clone();
                            }
                            if r.peak_mb > st.3 {
                                st.3 = r.peak_mb;
                                st.4 = what;
                            }
                        }
                        let cmd = args[0].to_string_lossy().to_string();
                        let fine = match r.code {
                            Some(0) => true,
                            Some(1) => cmd == "check",
                            Some(2) => {
                                let e = r.stderr.trim_start();
                                e.starts_with(&format!("error: {}", file.display()))
                                    && e.contains("\n  help: ")
                            }
                            _ => false,
                        };
                        if !fine || r.timed_out {
                            failures.lock().unwrap().push(format!(
                                "{about}: {cmd} exit {:?}{} in {:.1} s, {:.0} MB: {}",
                                r.code,
                                if r.timed_out {
                                    " (killed at the time limit)"
                                } else {
                                    ""
                                },
                                r.seconds,
                                r.peak_mb,
                                r.stderr.lines().take(3).collect::<Vec<_>>().join(" / ")
                            ));
                            break;
                        }
                        // a design check refuses is not rendered or sliced
                        if cmd == "check" && r.code == Some(2) {
                            break;
                        }
                    }
                }
            });
        }
    });
    let st = stats.into_inner().unwrap();
    {
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "spec fuzzer: {n} of {} cases, {} commands; slowest {:.2} s ({}); largest {:.0} MB ({})",
            all.len(),
            st.0,
            st.1,
            st.2,
            st.3,
            st.4
        );
    }
    let failures = failures.into_inner().unwrap();
    assert!(
        failures.is_empty(),
        "{} of {n} cases failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(n >= 29.min(all.len()), "every fixture has its cases");
}

/// The G-code's numbers are all numbers, and it ends.
fn finite_gcode(text: &str) -> Result<(), String> {
    for (i, l) in text.lines().enumerate() {
        let code = l.split(';').next().unwrap_or("");
        let low = code.to_ascii_lowercase();
        if low.contains("nan") || low.contains("inf") {
            return Err(format!("line {}: {l}", i + 1));
        }
    }
    Ok(())
}

/// Every number of a printer and a material profile at its range's ends,
/// just past them, 0, −1, 2³¹, ±1e308, NaN, inf and a string, each sliced
/// (the R5 fixture, small) in a child process within 2 GB and the time
/// budget: G-code with every number finite, or a refusal located in the
/// profile's file with a help line.
#[test]
fn every_profile_number_at_every_extreme_is_sliced_or_refused() {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut cases: Vec<(String, String, String)> = Vec::new(); // (kind, what, text)
    for (kind, file, ranges) in [
        ("printers", "klipper.toml", tessera::profile::PRINTER_RANGES),
        (
            "printers",
            "generic-marlin.toml",
            tessera::profile::PRINTER_RANGES,
        ),
        ("materials", "pla.toml", tessera::profile::MATERIAL_RANGES),
    ] {
        let text = std::fs::read_to_string(root.join("profiles").join(kind).join(file)).unwrap();
        let mut doc: toml_edit::DocumentMut = text.parse().unwrap();
        doc["name"] = toml_edit::value("fuzz");
        for (loc, int) in numbers(&doc) {
            let Some(Seg::Key(key)) = loc.first() else {
                continue;
            };
            let bounds = ranges.iter().find(|r| r.0 == key).map(|r| (r.1, r.2));
            for (value, v) in extremes(bounds, int) {
                cases.push((
                    kind.into(),
                    format!("{file} {} = {value}", dotted(&loc)),
                    with_value(&doc, &loc, v),
                ));
            }
        }
    }
    let n = match std::env::var("FUZZ_SPEC_CASES").ok().as_deref() {
        Some("all") => cases.len(),
        _ => cases.len().min(240),
    };
    // an even spread over the list when not all are run
    let step = cases.len() as f64 / n as f64;
    let picked: Vec<&(String, String, String)> =
        (0..n).map(|i| &cases[(i as f64 * step) as usize]).collect();
    let pattern = root.join("fixtures/rule-r5-repeat.toml");
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::<String>::new());
    let budget = command_budget();
    std::thread::scope(|s| {
        for _ in 0..2 {
            let (next, failures, picked, pattern) = (&next, &failures, &picked, &pattern);
            s.spawn(move || {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some((kind, what, text)) = picked.get(i) else {
                        break;
                    };
                    let dir = tempfile::tempdir().unwrap();
                    std::fs::create_dir_all(dir.path().join(kind)).unwrap();
                    let file = dir.path().join(kind).join("fuzz.toml");
                    std::fs::write(&file, text).unwrap();
                    let out = dir.path().join("out.gcode");
                    let flag = if kind == "printers" {
                        "--printer"
                    } else {
                        "--material"
                    };
                    let args: Vec<&std::ffi::OsStr> = vec![
                        "slice".as_ref(),
                        pattern.as_os_str(),
                        flag.as_ref(),
                        "fuzz".as_ref(),
                        "-o".as_ref(),
                        out.as_os_str(),
                    ];
                    let r = common::limited_env(
                        &args,
                        &[("TESSERA_PROFILES", dir.path().as_os_str())],
                        SPEC_MEMORY_MB,
                        budget,
                    );
                    let fine = match r.code {
                        Some(0) => {
                            finite_gcode(&std::fs::read_to_string(&out).unwrap_or_default()).is_ok()
                        }
                        // located in the profile, in the other profile it
                        // meets (the material's heats against the printer's
                        // limits), or at the flag that chose it
                        Some(2) => {
                            let e = r.stderr.trim_start();
                            let at = [
                                format!("error: {}:", file.display()),
                                "error: profiles/".to_string(),
                                format!("error: {flag} fuzz: "),
                            ];
                            at.iter().any(|a| e.starts_with(a.as_str())) && e.contains("\n  help: ")
                        }
                        _ => false,
                    };
                    if !fine || r.timed_out {
                        failures.lock().unwrap().push(format!(
                            "{what}: exit {:?} in {:.1} s, {:.0} MB: {}",
                            r.code,
                            r.seconds,
                            r.peak_mb,
                            r.stderr.lines().take(3).collect::<Vec<_>>().join(" / ")
                        ));
                    }
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    assert!(
        failures.is_empty(),
        "{} of {n} profile cases failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Meshes that lie or reach too far: a binary STL whose triangle count
/// says more or fewer than it holds, or 2³² − 1, and corners at 1e30
/// mm, are refused naming the file with a help line (info and slice
/// alike), within 2 GB and the budget.
#[test]
fn meshes_that_lie_are_refused_within_budget() {
    let d = tempfile::tempdir().unwrap();
    let cube = cube_triangles();
    let mut cases: Vec<(&str, Vec<u8>)> = Vec::new();
    for (name, count) in [
        ("more", cube.len() as u32 + 1000),
        ("fewer", 3),
        ("max", u32::MAX),
        ("none", 0),
    ] {
        let mut b = common::binary("", &cube);
        b[80..84].copy_from_slice(&count.to_le_bytes());
        cases.push((name, b));
    }
    let mut far = cube.clone();
    far[3][1] = [1e30, 0.0, 0.0];
    cases.push(("far", common::binary("", &far)));
    for (name, bytes) in cases {
        let f = d.path().join(format!("{name}.stl"));
        std::fs::write(&f, &bytes).unwrap();
        for cmd in ["info", "slice"] {
            let out = d.path().join("o.gcode");
            let mut args: Vec<&std::ffi::OsStr> = vec![cmd.as_ref(), f.as_os_str()];
            if cmd == "slice" {
                args.extend(["-o".as_ref(), out.as_os_str()]);
            }
            let r = common::limited(&args, SPEC_MEMORY_MB, command_budget());
            assert_eq!(r.code, Some(2), "{name} {cmd}: {r:?}");
            assert!(
                r.stderr.starts_with(&format!("error: {}", f.display()))
                    && r.stderr.contains("help: "),
                "{name} {cmd}: {}",
                r.stderr
            );
        }
    }
}

/// Ten million identical triangles (a 500 MB binary STL) are streamed
/// from the file, not held beside the mesh: `info` reads them within
/// 2 GB and the budget and says what they are (one face, 9,999,999
/// duplicates, open).
#[test]
fn ten_million_identical_triangles_stream_within_budget() {
    use std::io::Write;
    let n: u32 = std::env::var("FUZZ_TRIANGLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000_000);
    let d = tempfile::tempdir().unwrap();
    let f = d.path().join("same.stl");
    {
        let mut w = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(&f).unwrap());
        let mut head = vec![b' '; 80];
        head.extend_from_slice(&n.to_le_bytes());
        w.write_all(&head).unwrap();
        let mut rec = vec![0u8; 12];
        for c in [[0.0f32, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, 10.0, 0.0]] {
            for x in c {
                rec.extend_from_slice(&x.to_le_bytes());
            }
        }
        rec.extend_from_slice(&[0, 0]);
        let block: Vec<u8> = rec
            .iter()
            .copied()
            .cycle()
            .take(rec.len() * 20_000)
            .collect();
        let mut left = n as usize;
        while left > 0 {
            let k = left.min(20_000);
            w.write_all(&block[..k * rec.len()]).unwrap();
            left -= k;
        }
    }
    let r = common::limited(
        &["info".as_ref(), f.as_os_str()],
        SPEC_MEMORY_MB,
        command_budget(),
    );
    assert_eq!(r.code, Some(0), "{r:?}");
    // read as they are, then the duplicates dropped: one face is left
    assert!(
        r.stdout.contains(&format!("{} duplicate faces", n - 1))
            && r.stdout.contains("triangles        1 (3 vertices)"),
        "{}",
        r.stdout
    );
    // what the file weighs is not what the reader holds
    let file_mb = std::fs::metadata(&f).unwrap().len() as f64 / 1048576.0;
    assert!(
        r.peak_mb < file_mb,
        "{:.0} MB held for a {file_mb:.0} MB file",
        r.peak_mb
    );
}

/// Fields whose product decides the work: a tall relief at thin layers on
/// a large printer is refused from the mesh's volume before a layer is
/// cut, at the flag that thinned the layers or at the relief's height in
/// the file, within 2 GB and the budget (2,500 layers of the default once
/// grew past 4 GB and aborted after 40 s).
#[test]
fn a_print_too_long_to_hold_is_refused_before_it_is_sliced() {
    let d = tempfile::tempdir().unwrap();
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("profiles/printers/klipper.toml")).unwrap();
    let mut doc: toml_edit::DocumentMut = text.parse().unwrap();
    doc["name"] = toml_edit::value("big");
    doc["bed"] = toml_edit::value(toml_edit::Array::from_iter([1000.0, 1000.0]));
    doc["max_height"] = toml_edit::value(2000.0);
    std::fs::create_dir_all(d.path().join("printers")).unwrap();
    std::fs::write(d.path().join("printers/big.toml"), doc.to_string()).unwrap();
    let default = std::fs::read_to_string(root.join("fixtures/default.toml")).unwrap();
    assert!(default.contains("\nheight = 2.0\n"));
    for (height, flag, at) in [
        (
            "100.0",
            Some("0.04"),
            "error: --layer-height 0.04: this print would lay about 71 km",
        ),
        ("1000.0", None, "[at relief.height]"),
    ] {
        let p = d.path().join("tall.toml");
        std::fs::write(
            &p,
            default.replace("\nheight = 2.0\n", &format!("\nheight = {height}\n")),
        )
        .unwrap();
        let out = d.path().join("tall.gcode");
        let mut args: Vec<&std::ffi::OsStr> = vec![
            "slice".as_ref(),
            p.as_os_str(),
            "--printer".as_ref(),
            "big".as_ref(),
            "-o".as_ref(),
            out.as_os_str(),
        ];
        if let Some(f) = flag {
            args.extend([
                std::ffi::OsStr::new("--layer-height"),
                std::ffi::OsStr::new(f),
            ]);
        }
        let r = common::limited_env(
            &args,
            &[("TESSERA_PROFILES", d.path().as_os_str())],
            SPEC_MEMORY_MB,
            command_budget(),
        );
        assert_eq!(r.code, Some(2), "{height}: {r:?}");
        assert!(
            r.stderr.contains(at) && r.stderr.contains("help: a lower relief"),
            "{}",
            r.stderr
        );
        assert!(!out.exists());
    }
}
