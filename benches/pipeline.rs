//! evaluate + paint + tile + union, on the default pattern and on a
//! 20 × 20-tile version of it. Target: the 20 × 20 version under 10 ms.
//! Also the rounding of the motif (`[paint] round`, which both use), the
//! printability check and the texture metrics of both.

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use tessera::pattern::load;
use tessera::{design, grammar, paint, pipeline, tiling};

fn pattern(name: Option<&str>) -> load::Loaded {
    let path = name.map(|n| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("fixtures")
            .join(n)
    });
    load::load(path.as_deref()).unwrap()
}

fn bench(c: &mut Criterion) {
    for (label, file) in [
        ("default", None),
        ("default-20x20", Some("default-20x20.toml")),
    ] {
        let l = pattern(file);
        let p = &l.pattern;
        let mut g = c.benchmark_group(label);
        g.bench_function("evaluate+tile+union", |b| {
            b.iter(|| design::build(std::hint::black_box(&l)).unwrap())
        });
        g.bench_function("evaluate", |b| {
            b.iter(|| grammar::evaluate(std::hint::black_box(p)).unwrap())
        });
        let motif = grammar::evaluate(p).unwrap();
        g.bench_function("paint", |b| {
            b.iter(|| {
                paint::motif_region(std::hint::black_box(&motif), p.quality.tolerance).unwrap()
            })
        });
        let region = paint::motif_region(&motif, p.quality.tolerance).unwrap();
        // [paint] round: closing, opening, the check's measures after each
        if let Some(lim) = paint::mend::Limits::of(p) {
            g.bench_function("mend", |b| {
                b.iter(|| paint::mend::mend(std::hint::black_box(&region.polygons), &lim))
            });
        }
        g.bench_function("tile", |b| {
            b.iter(|| tiling::tile(p, std::hint::black_box(&region)).unwrap())
        });
        // printability and metrics, as the editor's status line needs them
        let mut s = pipeline::Session::loaded(l.clone());
        let built = s.built().unwrap();
        let mesh = s.mesh().unwrap();
        let limits = tessera::check::Limits::of(p).unwrap();
        g.bench_function("check", |b| {
            b.iter(|| tessera::check::check(p, std::hint::black_box(&built), Some(&mesh), &limits))
        });
        g.bench_function("metrics", |b| {
            b.iter(|| tessera::measure::metrics::metrics(p, std::hint::black_box(&built), &mesh))
        });
        g.finish();
    }
}

/// The default pattern made ready to plan after one edit (its design,
/// relief and layers), from nothing and through the session the editor
/// keeps, which redoes only the stages the edit reaches. The plan and its
/// G-code, which follow, cost the same either way.
fn session(c: &mut Criterion) {
    use pipeline::Session;
    let prof = tessera::profile::Profiles::cached();
    let base = pattern(None).pattern;
    let start = |t: &mut Session| {
        let su = tessera::slice::setup::setup(
            prof,
            Some(&t.pattern().print),
            &Default::default(),
            "bench",
        )
        .unwrap();
        let (head, _) = t.start_plan(&su.settings, su.material, su.printer).unwrap();
        head.layers
    };
    let mut s = Session::new(base.clone());
    start(&mut s);
    let edit = |f: &dyn Fn(&mut tessera::Pattern)| {
        let mut p = base.clone();
        f(&mut p);
        p
    };
    let edits = [
        ("rule", edit(&|p| p.quality.tolerance *= 0.5)),
        ("tiling-gap", edit(&|p| p.tiling.gap += 0.5)),
        ("relief-height", edit(&|p| p.relief.height += 0.5)),
        ("material", edit(&|p| p.print.material = Some("abs".into()))),
        ("pause", edit(&|p| p.print.pause_at = vec![1.0])),
    ];
    let mut g = c.benchmark_group("ready-to-plan-after-an-edit");
    for (label, p) in edits {
        g.bench_function(format!("{label}/from-scratch"), |b| {
            b.iter(|| start(&mut Session::new(p.clone())))
        });
        g.bench_function(format!("{label}/session"), |b| {
            b.iter(|| start(&mut s.edited(p.clone()).0))
        });
    }
    g.finish();
}

criterion_group!(benches, bench, session);
criterion_main!(benches);
