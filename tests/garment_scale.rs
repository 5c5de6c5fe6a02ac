//! A garment panel slices in bounded memory: the G-code is written as the
//! layers are planned, a batch at a time, never held whole.

mod common;

use std::ffi::OsStr;

/// The lines of the totals, as the writer writes them.
fn totals(lines: &[&str]) -> Vec<String> {
    lines
        .iter()
        .filter(|l| {
            l.starts_with("; estimated printing time")
                || l.starts_with(";TIME:")
                || l.starts_with("; filament used")
                || l.starts_with("; total filament used")
                || l.starts_with(";Filament used:")
        })
        .map(|l| l.to_string())
        .collect()
}

/// The swirl grown to 17 × 17 tiles on a 510 mm fabric gives 110 MB of
/// G-code. Under an address space of 650 MB it slices (it needs about
/// 600). Before the G-code was written as it was made, the plan and the
/// text held whole needed 700–800 MB at this size, and the same run
/// aborted on an allocation refused. The header's totals, written into
/// their region at the end, are the footer's, and they are the run's
/// own.
#[test]
fn a_panel_whose_gcode_is_over_100_mb_slices_in_bounded_memory() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("garment-scale");
    std::fs::create_dir_all(&dir).unwrap();
    let swirl = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/swirl-4x4.toml"),
    )
    .unwrap();
    let grown = swirl
        .replace("count = [4, 4]", "count = [17, 17]")
        .replace("size = [180.0, 180.0]", "size = [510.0, 510.0]");
    assert_ne!(
        grown, swirl,
        "the fixture's tiling changed: grow it another way"
    );
    let pattern = dir.join("panel.toml");
    std::fs::write(&pattern, grown).unwrap();
    let out = dir.join("panel.gcode");
    let _ = std::fs::remove_file(&out);
    let args: Vec<&OsStr> = vec![
        OsStr::new("slice"),
        pattern.as_os_str(),
        OsStr::new("--printer"),
        OsStr::new("large-format-klipper"),
        OsStr::new("-o"),
        out.as_os_str(),
    ];
    // (each thread reserves address space of its own: two, as on the
    // machines the limit was measured on)
    let run = common::limited_env(&args, &[("RAYON_NUM_THREADS", OsStr::new("2"))], 650, 600.0);
    assert_eq!(
        run.code,
        Some(0),
        "exit {:?} after {:.1} s, {:.0} MB: {}",
        run.code,
        run.seconds,
        run.peak_mb,
        run.stderr
    );
    let size = std::fs::metadata(&out).unwrap().len();
    assert!(size > 100_000_000, "{size} bytes");
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let found = totals(&lines);
    // eight lines in the header, the same eight after the end G-code
    assert_eq!(found.len(), 16, "{found:?}");
    assert_eq!(found[..8], found[8..]);
    let time: f64 = found[1].rsplit(' ').next().unwrap().parse().unwrap();
    assert!(time > 3600.0, "{}", found[1]);
    // the summary's estimate is the file's
    let want = format!("estimated {}", tessera::slice::gcode::duration(time));
    assert!(run.stdout.contains(&want), "{} / {want}", run.stdout);
    // and the region left for the totals is padded out with one comment
    let at = lines
        .iter()
        .position(|l| l.starts_with(";Filament used:"))
        .unwrap();
    assert!(lines[at + 1].starts_with(";  ") && lines[at + 1].trim() == ";");
    let _ = std::fs::remove_file(&out);
}

/// `-o -` writes the G-code alone to standard output (through a file in
/// the temporary folder), the same as to a file; the summary goes to
/// standard error, never after the G-code, where a host would send it to
/// the printer.
#[test]
fn gcode_on_standard_output_is_the_file_s_and_nothing_else() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("gcode-stdout");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("default.gcode");
    let pattern = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/default.toml");
    common::tessera()
        .arg("slice")
        .arg(&pattern)
        .arg("-o")
        .arg(&file)
        .arg("--force")
        .assert()
        .success();
    let piped = common::tessera()
        .arg("slice")
        .arg(&pattern)
        .args(["-o", "-"])
        .assert()
        .success();
    let out = piped.get_output();
    let written = std::fs::read(&file).unwrap();
    assert!(
        out.stdout == written,
        "standard output differs from the file"
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("wrote -: "), "{err}");
}
