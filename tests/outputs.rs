//! No command replaces the user's files: an output that names an input is
//! refused (exit 2), and so is one that would replace another kind of
//! file, unless `--force`.

mod common;

use common::fixture;

use std::path::{Path, PathBuf};

fn tessera() -> assert_cmd::Command {
    common::tessera()
}

/// A small pattern (one tile of the R1 fixture) copied into `dir`.
fn pattern(dir: &Path, name: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::copy(fixture("rule-r1-replace.toml"), &p).unwrap();
    p
}

/// Run and expect exit 2 with a located `error:` line and a `help:` line;
/// return stderr.
fn refused(args: &[&std::ffi::OsStr]) -> String {
    let out = tessera().args(args).assert().code(2).get_output().clone();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(
        err.lines().filter(|l| l.starts_with("error: ")).count(),
        1,
        "{err}"
    );
    assert_eq!(
        err.lines()
            .filter(|l| l.trim_start().starts_with("help: "))
            .count(),
        1,
        "{err}"
    );
    err
}

fn os(s: &str) -> &std::ffi::OsStr {
    std::ffi::OsStr::new(s)
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let d = tempfile::tempdir().unwrap();
    let p = pattern(d.path(), "p.toml");
    let before = std::fs::read(&p).unwrap();
    let m = d.path().join("m.stl");
    tessera()
        .arg("render")
        .arg(&p)
        .arg("-o")
        .arg(&m)
        .assert()
        .success();
    let mesh_before = std::fs::read(&m).unwrap();

    let pp = p.as_os_str();
    let mm = m.as_os_str();
    let cases: Vec<Vec<&std::ffi::OsStr>> = vec![
        vec![os("slice"), mm, os("-o"), mm],
        vec![os("slice"), pp, os("-o"), pp],
        vec![os("export"), pp, os("-o"), pp],
        vec![os("export"), pp, os("--format"), os("scad"), os("-o"), pp],
        vec![os("render"), pp, os("-o"), pp],
        vec![
            os("sweep"),
            pp,
            os("--set"),
            os("tiling.gap=2,3"),
            os("-o"),
            pp,
        ],
    ];
    for args in &cases {
        // --force replaces another kind of file, never an input
        for force in [false, true] {
            let mut a = args.clone();
            if force {
                a.push(os("--force"));
            }
            let err = refused(&a);
            assert!(err.contains("the output is the input file"), "{a:?}: {err}");
            assert_eq!(std::fs::read(&p).unwrap(), before, "{a:?}");
            assert_eq!(std::fs::read(&m).unwrap(), mesh_before, "{a:?}");
        }
    }
    // the help names a file that would do
    let err = refused(&[os("slice"), mm, os("-o"), mm]);
    assert!(err.contains("-o m.gcode"), "{err}");

    // the same file by another name: a relative path, "..", a hard link and
    // a symbolic link
    let sub = d.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let dotted = sub.join("../p.toml");
    let hard = d.path().join("hard.toml");
    std::fs::hard_link(&p, &hard).unwrap();
    let soft = d.path().join("soft.toml");
    std::os::unix::fs::symlink(&p, &soft).unwrap();
    for other in [&dotted, &hard, &soft] {
        refused(&[os("slice"), pp, os("-o"), other.as_os_str()]);
        assert_eq!(std::fs::read(&p).unwrap(), before);
    }
    let out = tessera()
        .current_dir(d.path())
        .args(["export", "p.toml", "-o", "./p.toml"])
        .assert()
        .code(2)
        .get_output()
        .clone();
    assert!(String::from_utf8_lossy(&out.stderr).contains("the output is the input file"));
    assert_eq!(std::fs::read(&p).unwrap(), before);
}

#[test]
fn another_kind_of_file_is_replaced_only_with_force() {
    let d = tempfile::tempdir().unwrap();
    let p = pattern(d.path(), "p.toml");
    let q = pattern(d.path(), "q.toml");
    let q_before = std::fs::read(&q).unwrap();
    // G-code over a pattern that is not the input
    let err = refused(&[os("slice"), p.as_os_str(), os("-o"), q.as_os_str()]);
    assert!(err.contains("holds a pattern (TOML)"), "{err}");
    assert!(err.contains("--force"), "{err}");
    assert_eq!(std::fs::read(&q).unwrap(), q_before);
    // an STL replaced by text (SVG), or a mesh file that holds G-code
    let m = d.path().join("m.stl");
    tessera()
        .arg("render")
        .arg(&p)
        .arg("-o")
        .arg(&m)
        .assert()
        .success();
    let m_before = std::fs::read(&m).unwrap();
    let err = refused(&[os("export"), p.as_os_str(), os("-o"), m.as_os_str()]);
    assert!(err.contains("holds a mesh"), "{err}");
    assert_eq!(std::fs::read(&m).unwrap(), m_before);
    let g = d.path().join("g.stl");
    std::fs::write(&g, "G21\nG90\nM82\nG1 X1 Y1 E1\n").unwrap();
    let err = refused(&[os("render"), p.as_os_str(), os("-o"), g.as_os_str()]);
    assert!(err.contains("holds G-code"), "{err}");
    // the same kind is replaced as before, and --force replaces another
    let out = d.path().join("out.gcode");
    for _ in 0..2 {
        tessera()
            .arg("slice")
            .arg(&p)
            .arg("-o")
            .arg(&out)
            .assert()
            .success();
    }
    tessera()
        .arg("slice")
        .arg(&p)
        .arg("-o")
        .arg(&q)
        .arg("--force")
        .assert()
        .success();
    assert!(std::fs::read_to_string(&q).unwrap().contains("G1 "));
}

#[test]
fn sweep_each_never_writes_over_its_source() {
    let d = tempfile::tempdir().unwrap();
    let each = d.path().join("variants");
    std::fs::create_dir(&each).unwrap();
    // the source is linked where the first variant's pattern would go
    let p = pattern(d.path(), "p.toml");
    let before = std::fs::read(&p).unwrap();
    std::fs::hard_link(&p, each.join("p-0000.toml")).unwrap();
    let csv = d.path().join("r.csv");
    let err = refused(&[
        os("sweep"),
        p.as_os_str(),
        os("--set"),
        os("tiling.gap=2,3"),
        os("-o"),
        csv.as_os_str(),
        os("--each"),
        each.as_os_str(),
    ]);
    assert!(err.contains("the output is the input file"), "{err}");
    assert_eq!(std::fs::read(&p).unwrap(), before);
    assert!(!csv.exists(), "nothing is written when a check fails");
    let listed: Vec<_> = std::fs::read_dir(&each).unwrap().collect();
    assert_eq!(listed.len(), 1, "only the link is in the folder");
    // nor over the CSV it writes
    std::fs::remove_file(each.join("p-0000.toml")).unwrap();
    let csv = each.join("p-0001.svg");
    let err = refused(&[
        os("sweep"),
        p.as_os_str(),
        os("--set"),
        os("tiling.gap=2,3"),
        os("-o"),
        csv.as_os_str(),
        os("--each"),
        each.as_os_str(),
    ]);
    assert!(err.contains("the output is the input file"), "{err}");
    assert_eq!(std::fs::read_dir(&each).unwrap().count(), 0);
}

#[test]
fn fmt_in_place_keeps_comments_unless_forced() {
    let d = tempfile::tempdir().unwrap();
    let p = pattern(d.path(), "p.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains('#'), "the fixture has comments");
    let err = refused(&[os("fmt"), p.as_os_str(), os("-o"), p.as_os_str()]);
    assert!(err.contains("comment line(s)"), "{err}");
    assert_eq!(std::fs::read_to_string(&p).unwrap(), text);
    // to standard output, it says that the comments are not kept
    let out = tessera()
        .arg("fmt")
        .arg(&p)
        .assert()
        .success()
        .get_output()
        .clone();
    assert!(String::from_utf8_lossy(&out.stderr).contains("are not kept"));
    // forced, it rewrites the file; a file with no comments needs no force
    tessera()
        .arg("fmt")
        .arg(&p)
        .arg("-o")
        .arg(&p)
        .arg("--force")
        .assert()
        .success();
    let canonical = std::fs::read_to_string(&p).unwrap();
    assert!(!canonical.contains('#'));
    assert_eq!(canonical.as_bytes(), &out.stdout[..]);
    tessera()
        .arg("fmt")
        .arg(&p)
        .arg("-o")
        .arg(&p)
        .assert()
        .success();
    assert_eq!(std::fs::read_to_string(&p).unwrap(), canonical);
}
