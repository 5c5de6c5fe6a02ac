//! How well tessera's walls fill thin parts, per fixture: over-fill, voids
//! and volume of the layers above the first, for variable and classic
//! walls. `--stl DIR` also writes each fixture's mesh, for slicing with
//! another slicer and measuring its G-code with `tessera slice --report`'s
//! measure (`bench/fidelity.sh`).
//!
//!     cargo run --release --example fidelity [-- --stl DIR]
//!     cargo run --release --example fidelity -- --gcode F.gcode --mesh F.stl
//!
//! The second form measures any slicer's G-code of a mesh the same way:
//! each move's width from its E, the layers from the second on (or after
//! `--skip N`: tessera's own G-code has the layer onto the fabric, fed
//! more on purpose, to skip as well), the beads
//! moved onto the mesh's sections by the centres of their bounds.

use tessera::mesh::{Mesh, prism, shapes};
use tessera::slice::report::{Fit, beads_of, fit};
use tessera::slice::{Settings, Walls, layers, paths};

fn pattern_mesh(file: &str) -> Mesh {
    let l = tessera::pattern::load::load(Some(std::path::Path::new(file))).unwrap();
    let m = tessera::pipeline::Session::loaded(l).mesh().unwrap();
    std::sync::Arc::unwrap_or_clone(m)
}

/// Measure G-code of `mesh` (layers from the second on).
fn measure_gcode(gcode: &str, mesh: &std::path::Path, name: &str, skip: usize) {
    use tessera::mesh::section::{chain, segments_of};
    let m = tessera::mesh::io::read(mesh).unwrap();
    let text = std::fs::read_to_string(gcode).unwrap();
    let layers = tessera::slice::report::read_gcode_beads(&text, 1.75);
    let (lo, _) = m.bbox();
    let mut bb = tessera::geom::BBox::EMPTY;
    for l in &layers {
        for b in &l.beads {
            for p in &b.pts {
                bb.add(*p);
            }
        }
    }
    let (mlo, mhi) = m.bbox();
    let shift = (mlo.truncate() + mhi.truncate()) * 0.5 - bb.center();
    let mut total = Fit::default();
    for l in layers.iter().skip(skip) {
        let cut = lo.z + l.z - l.height * 0.5;
        let region = chain(&segments_of(&m, m.triangles.iter(), cut), 2).polygons;
        let beads: Vec<_> = l
            .beads
            .iter()
            .map(|b| tessera::slice::report::Bead {
                pts: b.pts.iter().map(|p| *p + shift).collect(),
                feet: b.feet.clone(),
            })
            .collect();
        total.add(&fit(&region, &beads, l.height, 1.0));
    }
    println!(
        "| {name} | G-code | {:.1} % | {:.1} % | {:.1} % | × {:.3} | |",
        total.overfill_ratio() * 100.0,
        total.void_ratio() * 100.0,
        total.outside / total.region.max(1e-9) * 100.0,
        total.volume_ratio()
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let opt = |k: &str| {
        args.iter()
            .position(|a| a == k)
            .map(|i| args[i + 1].clone())
    };
    if let (Some(g), Some(m)) = (opt("--gcode"), opt("--mesh")) {
        let name = opt("--name").unwrap_or_else(|| m.clone());
        let skip = opt("--skip").map_or(1, |s| s.parse().unwrap());
        measure_gcode(&g, std::path::Path::new(&m), &name, skip);
        return;
    }
    let stl = args
        .iter()
        .position(|a| a == "--stl")
        .map(|k| std::path::PathBuf::from(&args[k + 1]));
    let fixtures: Vec<(&str, Mesh)> = vec![
        ("ring 0.5", prism(&shapes::ring(10.0, 0.5), 1.0)),
        ("ring 0.6", prism(&shapes::ring(10.0, 0.6), 1.0)),
        ("ring 1.0", prism(&shapes::ring(10.0, 1.0), 1.0)),
        ("ring 2.0", prism(&shapes::ring(10.0, 2.0), 1.0)),
        ("ring 3.0", prism(&shapes::ring(10.0, 3.0), 1.0)),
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
