//! Hashers for tessera's integer-keyed maps on mesh welding: rustc-hash's
//! (what `geom::hash::FastMap` uses), foldhash's, and the plain Fx-style
//! hasher tessera had before (kept here to compare), on the
//! corners of the 20 × 20 swirl's triangles, keyed as the STL reader keys
//! them (the f32 bits of x, y, z) and as the relief builder does (0.1 µm
//! integers and a tag), each welded into one index per distinct corner.
//! std's SipHash is there for scale.

use std::collections::HashMap;
use std::hash::{BuildHasher, BuildHasherDefault};
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use tessera::pattern::load;
use tessera::pipeline;

/// The hasher tessera used before: multiply and rotate, the state itself
/// as the hash (no final mix).
#[derive(Default, Clone, Copy)]
struct IntHasher(u64);

impl std::hash::Hasher for IntHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut b = [0u8; 8];
            b[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(b));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

fn weld<K: std::hash::Hash + Eq + Copy, S: BuildHasher + Default>(keys: &[K]) -> usize {
    let mut index: HashMap<K, u32, S> = HashMap::default();
    let mut ids = Vec::with_capacity(keys.len());
    for k in keys {
        let n = index.len() as u32;
        ids.push(*index.entry(*k).or_insert(n));
    }
    std::hint::black_box(&ids);
    index.len()
}

fn bench(c: &mut Criterion) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/swirl-20x20.toml");
    let l = load::load(Some(&path)).unwrap();
    let m = pipeline::Session::loaded(l)
        .located(pipeline::Session::mesh)
        .unwrap();
    let corners: Vec<glam::DVec3> = m
        .triangles
        .iter()
        .flat_map(|t| t.map(|i| m.vertices[i as usize]))
        .collect();
    let stl: Vec<[u32; 3]> = corners
        .iter()
        .map(|v| [v.x as f32, v.y as f32, v.z as f32].map(f32::to_bits))
        .collect();
    let builder: Vec<[i64; 4]> = corners
        .iter()
        .map(|v| {
            [
                (v.x * 1e4).round() as i64,
                (v.y * 1e4).round() as i64,
                (v.z * 1e4).round() as i64,
                0,
            ]
        })
        .collect();
    let distinct = weld::<_, BuildHasherDefault<IntHasher>>(&stl);
    assert_eq!(distinct, weld::<_, rustc_hash::FxBuildHasher>(&stl));
    let mut g = c.benchmark_group(format!("weld {} corners", stl.len()));
    g.sample_size(30);
    g.bench_function("stl keys / old IntHasher", |b| {
        b.iter(|| weld::<_, BuildHasherDefault<IntHasher>>(&stl))
    });
    g.bench_function("stl keys / rustc-hash", |b| {
        b.iter(|| weld::<_, rustc_hash::FxBuildHasher>(&stl))
    });
    g.bench_function("stl keys / foldhash", |b| {
        b.iter(|| weld::<_, foldhash::fast::FixedState>(&stl))
    });
    g.bench_function("stl keys / std SipHash", |b| {
        b.iter(|| weld::<_, std::hash::RandomState>(&stl))
    });
    g.bench_function("builder keys / old IntHasher", |b| {
        b.iter(|| weld::<_, BuildHasherDefault<IntHasher>>(&builder))
    });
    g.bench_function("builder keys / rustc-hash", |b| {
        b.iter(|| weld::<_, rustc_hash::FxBuildHasher>(&builder))
    });
    g.bench_function("builder keys / foldhash", |b| {
        b.iter(|| weld::<_, foldhash::fast::FixedState>(&builder))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
