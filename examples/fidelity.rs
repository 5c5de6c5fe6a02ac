//! How well tessera's walls fill thin parts, per fixture: over-fill, voids
//! and volume of the layers above the first, for variable and classic
//! walls. `--stl DIR` also writes each fixture's mesh, for slicing with
//! another slicer and measuring its G-code with `tessera slice --report`'s
//! measure (`bench/fidelity.sh`).
//!
//!     cargo run --release --example fidelity [-- --stl DIR]

use tessera::mesh::{Mesh, prism, shapes};
use tessera::slice::report::{Fit, beads_of, fit};
use tessera::slice::{Settings, Walls, layers, paths};

fn pattern_mesh(file: &str) -> Mesh {
    let l = tessera::pattern::load::load(Some(std::path::Path::new(file))).unwrap();
    let b = tessera::pipeline::build(&l).unwrap();
    tessera::pipeline::mesh(&l, &b).unwrap()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let stl = args
        .iter()
        .position(|a| a == "--stl")
        .map(|k| std::path::PathBuf::from(&args[k + 1]));
    let fixtures: Vec<(&str, Mesh)> = vec![
        ("ring 0.6", prism(&shapes::ring(10.0, 0.6), 1.0)),
        ("ring 1.0", prism(&shapes::ring(10.0, 1.0), 1.0)),
        ("ring 2.0", prism(&shapes::ring(10.0, 2.0), 1.0)),
        ("wedge 0.3-3", prism(&shapes::wedge(30.0, 0.3, 3.0), 1.0)),
        ("zigzag 1.6", prism(&shapes::zigzag(1.6, 8.0, 4.0, 4), 1.0)),
        ("swirl 4x4", pattern_mesh("fixtures/swirl-4x4.toml")),
        ("default", pattern_mesh("fixtures/default.toml")),
    ];
    if let Some(dir) = &stl {
        std::fs::create_dir_all(dir).unwrap();
        for (name, m) in &fixtures {
            let file = dir.join(format!("{}.stl", name.replace([' ', '.'], "-")));
            tessera::mesh::io::write(m, &file, false, name).unwrap();
        }
    }
    println!("| mesh | walls | over-fill | voids | outside | volume | ms |");
    println!("|---|---|---|---|---|---|---|");
    for (name, m) in &fixtures {
        for walls in [Walls::Variable, Walls::Classic] {
            let s = Settings {
                walls,
                ..Settings::default()
            };
            let t = std::time::Instant::now();
            let ls = layers(m, &s);
            let ps = paths::all_paths(&ls, &s, &|_, _| {});
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let mut total = Fit::default();
            for (l, p) in ls.iter().zip(&ps).skip(1) {
                total.add(&fit(&l.region, &beads_of(p, l.height), l.height, 1.0));
            }
            println!(
                "| {name} | {walls:?} | {:.1} % | {:.1} % | {:.1} % | × {:.3} | {ms:.0} |",
                total.overfill_ratio() * 100.0,
                total.void_ratio() * 100.0,
                total.outside / total.region * 100.0,
                total.volume_ratio()
            );
        }
    }
}
