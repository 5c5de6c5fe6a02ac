//! Render (evaluate + tile + relief mesh) of the swirl speed fixtures.
//! Targets: the 4 × 4 swirl under 10 ms, the 20 × 20 one under 200 ms.

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use tessera::pattern::load;
use tessera::{design, mesh, pipeline, relief};

fn bench(c: &mut Criterion) {
    for name in ["swirl-4x4", "swirl-20x20"] {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("fixtures")
            .join(format!("{name}.toml"));
        let l = load::load(Some(&path)).unwrap();
        let mut g = c.benchmark_group(name);
        if name.contains("20x20") {
            g.sample_size(20);
        }
        g.bench_function("render", |b| {
            b.iter(|| {
                pipeline::Session::loaded(std::hint::black_box(&l).clone())
                    .mesh()
                    .unwrap()
            })
        });
        let built = design::build(&l).unwrap();
        g.bench_function("relief", |b| {
            b.iter(|| {
                relief::build(std::hint::black_box(&built.layout), &l.pattern.relief).unwrap()
            })
        });
        let m = relief::build(&built.layout, &l.pattern.relief).unwrap();
        g.bench_function("stl", |b| {
            b.iter(|| mesh::io::stl_binary(std::hint::black_box(&m)))
        });
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
