//! Sweeps cut into shards and merged (here, through GNU parallel and a
//! one-node Slurm), their gallery, and their slices.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{required, skipped, tessera};

const PATTERN: &str = "fixtures/fig5b-rotate-36.toml";

/// A sweep of 2 × 4 × 3 = 24 variants.
const SETS: [&str; 6] = [
    "--set",
    "tiling.gap=1,2",
    "--set",
    "repeat.count=4:7:1",
    "--set",
    "primitive.fillet=0.5,1,1.5",
];

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// The unsharded sweep's CSV, written to `dir`.
fn whole(dir: &Path) -> Vec<u8> {
    let out = dir.join("whole.csv");
    sweeping().args(SETS).arg("-o").arg(&out).assert().success();
    std::fs::read(&out).unwrap()
}

/// `tessera sweep PATTERN`, the options to follow.
fn sweeping() -> assert_cmd::Command {
    let mut c = tessera();
    c.arg("sweep").arg(repo(PATTERN));
    c
}

/// Shard `k` of `n` written to `dir/part-k.csv`.
fn shard(dir: &Path, k: usize, n: usize) -> PathBuf {
    let out = dir.join(format!("part-{k}.csv"));
    sweeping()
        .args(SETS)
        .arg("--shard")
        .arg(format!("{k}/{n}"))
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    out
}

/// A script of `scripts/` run as tessera's tests run it: the built
/// binary as `TESSERA`, with a home of its own.
fn script(name: &str) -> Command {
    let home = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("isolated-home");
    let mut c = Command::new(repo("scripts").join(name));
    c.env("TESSERA", assert_cmd::cargo::cargo_bin("tessera"))
        .env("HOME", &home)
        .env("XDG_CONFIG_HOME", home.join(".config"))
        .env_remove("TESSERA_PROFILES");
    c
}

/// A recipe script run on the test sweep in 3 shards into `out`, which
/// must then hold `want`, the unsharded sweep's CSV.
fn recipe(mut c: Command, out: &Path, want: &[u8], what: &str) {
    let o = c
        .arg("3")
        .arg(out)
        .arg(repo(PATTERN))
        .args(SETS)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(out).unwrap(), want, "{what}");
}

#[test]
fn three_shards_merge_into_the_unsharded_csv_byte_for_byte() {
    let d = tempfile::tempdir().unwrap();
    let want = whole(d.path());
    // 24 variants and a header
    let text = String::from_utf8(want.clone()).unwrap();
    assert_eq!(text.lines().count(), 25, "{text}");
    let parts: Vec<PathBuf> = (1..=3).map(|k| shard(d.path(), k, 3)).collect();
    // each holds its own rows only: every third variant
    let second = std::fs::read_to_string(&parts[1]).unwrap();
    assert!(second.starts_with("# tessera sweep shard 2/3 of 24 variants, sweep "));
    let idx: Vec<&str> = second
        .lines()
        .skip(2)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(idx, ["1", "4", "7", "10", "13", "16", "19", "22"]);
    // merged in any order of files
    let out = d.path().join("merged.csv");
    tessera()
        .args(["sweep", "--merge"])
        .arg(&parts[2])
        .arg(&parts[0])
        .arg(&parts[1])
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    assert_eq!(std::fs::read(&out).unwrap(), want);
}

#[test]
fn a_missing_or_duplicated_shard_is_refused_by_name() {
    let d = tempfile::tempdir().unwrap();
    let parts: Vec<PathBuf> = (1..=3).map(|k| shard(d.path(), k, 3)).collect();
    let out = d.path().join("merged.csv");
    let merge = |files: &[&Path]| {
        let a = tessera()
            .args(["sweep", "--merge"])
            .args(files)
            .arg("-o")
            .arg(&out)
            .assert()
            .code(2);
        String::from_utf8_lossy(&a.get_output().stderr).to_string()
    };
    let e = merge(&[&parts[0], &parts[2]]);
    assert!(e.contains("shard 2/3 of the sweep is missing"), "{e}");
    assert!(e.contains("variants 1, 4, 7, 10, 13 and 3 more"), "{e}");
    assert!(e.contains("--shard 2/3"), "{e}");
    // the same shard under another name
    let copy = d.path().join("copy-of-2.csv");
    std::fs::copy(&parts[1], &copy).unwrap();
    let e = merge(&[&parts[0], &parts[1], &parts[2], &copy]);
    assert!(e.contains("shard 2/3 is given twice"), "{e}");
    assert!(e.contains("copy-of-2.csv"), "{e}");
    // a shard of another sweep
    let other = d.path().join("other.csv");
    sweeping()
        .args(["--set", "tiling.gap=1,2,3", "--shard", "2/3", "-o"])
        .arg(&other)
        .assert()
        .success();
    let e = merge(&[&parts[0], &other, &parts[2]]);
    assert!(e.contains("cannot be merged"), "{e}");
    // a shard cut short: its last variant gone
    let cut = d.path().join("cut.csv");
    let t = std::fs::read_to_string(&parts[1]).unwrap();
    let keep: Vec<&str> = t.lines().collect();
    std::fs::write(&cut, keep[..keep.len() - 1].join("\n") + "\n").unwrap();
    let e = merge(&[&parts[0], &cut, &parts[2]]);
    assert!(e.contains("variant 22 of shard 2/3 is missing"), "{e}");
    // a plain sweep's CSV is no shard
    let plain = d.path().join("plain.csv");
    std::fs::write(&plain, whole(d.path())).unwrap();
    let e = merge(&[&plain]);
    assert!(e.contains("not a shard of a sweep"), "{e}");
    assert!(!out.exists(), "nothing is written when the merge fails");
}

#[test]
fn a_sweep_past_one_runs_cap_is_told_to_shard() {
    let d = tempfile::tempdir().unwrap();
    let a = sweeping()
        .args([
            "--set",
            "tiling.gap=1:200:1",
            "--set",
            "relief.height=1:2:0.01",
            "-o",
        ])
        .arg(d.path().join("x.csv"))
        .assert()
        .code(2);
    let e = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    assert!(
        e.contains("20200 variants, more than 10000 in one run"),
        "{e}"
    );
    assert!(e.contains("at least 3 shards (--shard K/3)"), "{e}");
    let a = sweeping()
        .args(["--set", "tiling.gap=1:200:1", "--shard", "4/3", "-o"])
        .arg(d.path().join("x.csv"))
        .assert()
        .code(2);
    let e = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    assert!(e.contains("there is no shard 4 of 3"), "{e}");
}

/// The README's recipe for GNU parallel: the shards run at once, merged.
#[test]
fn gnu_parallel_runs_the_shards_and_their_merge_is_the_whole_sweep() {
    if !common::have(
        "parallel",
        "--version",
        "TESSERA_REQUIRE_PARALLEL",
        "gnu_parallel_runs_the_shards",
        "GNU parallel is not installed (apt-get install parallel)",
    ) {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let want = whole(d.path());
    for ssh in [None, Some(":")] {
        let out = d.path().join("parallel.csv");
        let _ = std::fs::remove_file(&out);
        let mut c = script("sweep-parallel.sh");
        if let Some(s) = ssh {
            // through parallel's ssh path, with this machine as the host
            c.env("SSHLOGIN", s);
        }
        recipe(c, &out, &want, &format!("SSHLOGIN={ssh:?}"));
    }
}

/// The README's Slurm recipe, on a one-node cluster started here
/// (`scripts/slurm-local.sh`: root, slurm-wlm and munge).
#[test]
fn a_slurm_job_array_runs_the_shards_and_their_merge_is_the_whole_sweep() {
    let need = required("TESSERA_REQUIRE_SLURM");
    let root = unsafe { libc::geteuid() } == 0;
    let have = ["slurmctld", "slurmd", "sbatch", "munged"].iter().all(|c| {
        Command::new("sh")
            .args(["-c", &format!("command -v {c}")])
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if !(root && have) {
        assert!(
            !need,
            "TESSERA_REQUIRE_SLURM=1 but slurm-wlm and munge (or root) are missing"
        );
        skipped(
            "a_slurm_job_array_runs_the_shards",
            "Slurm needs root, slurm-wlm and munge",
        );
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let want = whole(d.path());
    let cluster = d.path().join("cluster");
    let port = 20000 + (std::process::id() % 20000) as u16;
    let start = Command::new(repo("scripts/slurm-local.sh"))
        .arg("start")
        .arg(&cluster)
        .arg(port.to_string())
        .output()
        .unwrap();
    struct Stop(PathBuf);
    impl Drop for Stop {
        fn drop(&mut self) {
            let _ =
                Command::new(Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/slurm-local.sh"))
                    .arg("stop")
                    .arg(&self.0)
                    .status();
        }
    }
    let _stop = Stop(cluster.clone());
    assert!(
        start.status.success(),
        "the local Slurm did not start: {}",
        String::from_utf8_lossy(&start.stderr)
    );
    let out = d.path().join("slurm.csv");
    let mut c = script("sweep-slurm.sh");
    c.env("SLURM_CONF", cluster.join("slurm.conf"))
        .current_dir(d.path());
    recipe(c, &out, &want, "the Slurm job array");
}

/// The recipes the README shows are the scripts the tests run.
#[test]
fn the_readme_shows_the_recipes_the_tests_run() {
    let readme = std::fs::read_to_string(repo("README.md")).unwrap();
    for s in ["scripts/sweep-parallel.sh", "scripts/sweep-slurm.sh"] {
        let text = std::fs::read_to_string(repo(s)).unwrap();
        assert!(
            readme.contains(&text),
            "README.md does not show {s} as it is"
        );
    }
}

/// A CSV file's header and rows.
fn read_csv(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = ::csv::Reader::from_path(p).unwrap();
    let head = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (head, rows)
}

/// Each cell's group id and its `<text class=…>` labels, in order (the
/// document is parsed as SVG by usvg in the test; this reads its text).
fn cell_labels(svg: &str) -> Vec<(String, Vec<(String, String)>)> {
    let unescape = |t: &str| {
        t.replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&amp;", "&")
    };
    let attr = |tag: &str, name: &str| -> String {
        let key = format!(" {name}=\"");
        tag.find(&key)
            .map(|i| {
                let rest = &tag[i + key.len()..];
                rest[..rest.find('"').unwrap()].to_string()
            })
            .unwrap_or_default()
    };
    let mut cells = Vec::new();
    for group in svg.split("<g ").skip(1) {
        let (tag, body) = group.split_once('>').unwrap();
        let id = attr(tag, "id");
        if !id.starts_with("variant-") {
            continue;
        }
        let body = &body[..body.find("</g>").unwrap()];
        let mut labels = Vec::new();
        for t in body.split("<text ").skip(1) {
            let (tag, rest) = t.split_once('>').unwrap();
            let text = &rest[..rest.find("</text>").unwrap()];
            labels.push((attr(&format!(" {tag}"), "class"), unescape(text)));
        }
        cells.push((id, labels));
    }
    cells
}

#[test]
fn a_gallery_of_a_3_by_3_sweep_has_nine_labelled_cells() {
    let d = tempfile::tempdir().unwrap();
    let svg = d.path().join("g.svg");
    let csv = d.path().join("g.csv");
    sweeping()
        .args([
            "--set",
            "repeat.count=4,5,6",
            "--set",
            "repeat.angle=20:40:10",
            "--gallery-metric",
            "stiffening_0",
            "-o",
        ])
        .arg(&csv)
        .arg("--gallery")
        .arg(&svg)
        .assert()
        .success();
    let text = std::fs::read_to_string(&svg).unwrap();
    // it parses as SVG, with a drawing in every cell
    let tree = usvg::Tree::from_str(
        &text,
        &usvg::Options::default(),
        &usvg::Resolvers::default(),
    )
    .unwrap();
    assert!(tree.size().width() > 600.0, "three cells across");
    let cells = cell_labels(&text);
    assert_eq!(cells.len(), 9);
    let (head, rows) = read_csv(&csv);
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    for (k, (id, labels)) in cells.iter().enumerate() {
        assert_eq!(id, &format!("variant-{k}"));
        let row = &rows[k];
        let get = |c: &str| -> Vec<&str> {
            labels
                .iter()
                .filter(|(class, _)| class == c)
                .map(|(_, t)| t.as_str())
                .collect()
        };
        // its values, read back, are the CSV row's
        let values = get("value");
        assert_eq!(
            values,
            [
                format!("repeat.count = {}", row[col("repeat.count")]),
                format!("repeat.angle = {}", row[col("repeat.angle")]),
            ]
        );
        // the first key down, the second across
        assert_eq!(row[col("repeat.count")], ["4", "5", "6"][k / 3]);
        assert_eq!(row[col("repeat.angle")], ["20.0", "30.0", "40.0"][k % 3]);
        // the verdict and the metric, as the CSV has them
        let verdict = get("verdict");
        if row[col("printable")] == "yes" {
            assert_eq!(verdict, ["printable"]);
        } else {
            let gap = row[col("gap")].parse::<usize>().unwrap();
            assert!(
                gap == 0 || verdict[0].contains(&format!("{gap} gap")),
                "{verdict:?}"
            );
        }
        let metric = row[col("stiffening_0")].as_str();
        let metric = if metric.is_empty() { "-" } else { metric };
        assert_eq!(get("metric"), [format!("stiffening_0 = {metric}")]);
    }
    // and drawn: each cell has its tiles
    assert_eq!(
        text.matches("fill-rule=\"evenodd\"").count(),
        18,
        "fabric and print in each"
    );
}

#[test]
fn a_png_gallery_and_an_unknown_metric() {
    let d = tempfile::tempdir().unwrap();
    let png = d.path().join("g.png");
    sweeping()
        .args(["--set", "repeat.count=4,6", "--gallery-motif", "-o"])
        .arg(d.path().join("g.csv"))
        .arg("--gallery")
        .arg(&png)
        .assert()
        .success();
    let img = image::open(&png).unwrap().to_rgba8();
    // a row of two cells
    assert!(
        img.width() > 2 * 200 && img.width() < 3 * 216 + 100,
        "{}",
        img.width()
    );
    assert!(img.height() < 400, "{}", img.height());
    // the motif is drawn in the print's ink, and the labels are there
    let dark = img
        .pixels()
        .filter(|p| p.0[..3] == [0x30, 0x30, 0x38])
        .count();
    assert!(dark > 500, "{dark} pixels of print");
    let a = sweeping()
        .args([
            "--set",
            "repeat.count=4,6",
            "--gallery-metric",
            "covrage",
            "-o",
        ])
        .arg(d.path().join("h.csv"))
        .arg("--gallery")
        .arg(d.path().join("h.svg"))
        .assert()
        .code(2);
    let e = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    assert!(e.contains("no CSV column \"covrage\""), "{e}");
    assert!(e.contains("coverage"), "{e}");
    assert!(!d.path().join("h.csv").exists());
}

/// `--slice`: each variant's G-code is what `tessera slice` writes for its
/// pattern (but for the title), and the CSV holds its figures.
#[test]
fn a_sliced_sweep_writes_each_variants_gcode_and_its_figures() {
    let d = tempfile::tempdir().unwrap();
    let csv = d.path().join("s.csv");
    let each = d.path().join("each");
    sweeping()
        .args(["--set", "repeat.count=4,5", "--slice", "--report", "-o"])
        .arg(&csv)
        .arg("--each")
        .arg(&each)
        .assert()
        .success();
    let (head, rows) = read_csv(&csv);
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    for (k, row) in rows.iter().enumerate() {
        let stem = each.join(format!("fig5b-rotate-36-{k:04}"));
        let own = d.path().join(format!("own-{k}.gcode"));
        let a = tessera()
            .arg("slice")
            .arg(stem.with_extension("toml"))
            .arg("-o")
            .arg(&own)
            .assert()
            .success();
        let said = String::from_utf8_lossy(&a.get_output().stdout).to_string();
        let body = |p: &Path| -> Vec<String> {
            std::fs::read_to_string(p)
                .unwrap()
                .lines()
                .filter(|l| !l.starts_with("; pattern:"))
                .map(String::from)
                .collect()
        };
        assert_eq!(
            body(&stem.with_extension("gcode")),
            body(&own),
            "variant {k}"
        );
        let layers = &row[col("layers")];
        assert!(said.contains(&format!("{layers} layers")), "{said}");
        let grams: f64 = row[col("filament_g")].parse().unwrap();
        assert!(
            said.contains(&format!("({grams:.1} g)")),
            "{said} vs {grams}"
        );
        let over: f64 = row[col("overfill_percent")].parse().unwrap();
        let voids: f64 = row[col("voids_percent")].parse().unwrap();
        assert!((0.0..10.0).contains(&over) && (0.0..10.0).contains(&voids));
        assert!(row[col("print_time_s")].parse::<f64>().unwrap() > 60.0);
        assert_eq!(&row[col("error")], "");
    }
}
