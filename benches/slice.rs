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
    let m = tessera::pipeline::Session::loaded(l).mesh().unwrap();
    std::sync::Arc::unwrap_or_clone(m)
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
    for (name, file) in [
        ("swirl-4x4", "fixtures/swirl-4x4.toml"),
        ("loft", "scad-reference/mirror-skew-loft.toml"),
    ] {
        let m = mesh(file);
        g.bench_function(format!("{name} layers"), |b| {
            b.iter(|| layers(std::hint::black_box(&m), &s))
        });
        g.bench_function(format!("{name} plan+gcode"), |b| {
            b.iter(|| {
                gcode::slice(std::hint::black_box(&m), &s, mat, prn, "bench", &|_, _| {}).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
