//! Slicing (layer cuts) and planning (toolpaths + G-code) on the 4 × 4
//! swirl speed fixture and a small loft.

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use tessera::profile::Profiles;
use tessera::slice::{Settings, gcode, layers};

fn mesh(name: &str) -> tessera::mesh::Mesh {
    let l =
        tessera::pattern::load::load(Some(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(name)))
            .unwrap();
    let b = tessera::pipeline::build(&l).unwrap();
    tessera::pipeline::mesh(&l, &b).unwrap()
}

fn bench(c: &mut Criterion) {
    let s = Settings::default();
    let p = Profiles::load(&[]).unwrap();
    let (mat, prn) = (
        p.material("pla", "b").unwrap(),
        p.printer("generic-marlin", "b").unwrap(),
    );
    let mut g = c.benchmark_group("slice");
    g.sample_size(10);
    let swirl = mesh("fixtures/swirl-4x4.toml");
    g.bench_function("swirl-4x4 layers", |b| {
        b.iter(|| layers(std::hint::black_box(&swirl), &s))
    });
    let loft = mesh("scad-reference/mirror-skew-loft.toml");
    g.bench_function("loft layers", |b| {
        b.iter(|| layers(std::hint::black_box(&loft), &s))
    });
    g.bench_function("loft plan+gcode", |b| {
        b.iter(|| {
            gcode::slice(
                std::hint::black_box(&loft),
                &s,
                mat,
                prn,
                "bench",
                &|_, _| {},
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
