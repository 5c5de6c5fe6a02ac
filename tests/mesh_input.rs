//! Mesh files as CAD programs write them: binary STL whose header starts
//! with "solid", ASCII STL with white space before "solid", and coordinates
//! that are not numbers.

mod common;
use common::{binary, cube_triangles};

fn info(bytes: &[u8]) -> (i32, String, String) {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("m.stl");
    std::fs::write(&p, bytes).unwrap();
    let o = common::tessera().arg("info").arg(&p).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_binary_stl_whose_header_says_solid_is_read_as_binary() {
    let (code, out, err) = info(&binary(
        "solid exported by a CAD program",
        &cube_triangles(),
    ));
    assert_eq!(code, 0, "{err}");
    // 12 triangles and 1000 mm³
    assert!(out.contains("12") && out.contains("1000.000"), "{out}");
}

#[test]
fn an_ascii_stl_may_start_with_white_space() {
    let s = common::ascii_cube("  \n\t ");
    let (code, out, err) = info(s.as_bytes());
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("1000.000"), "{out}");
}

#[test]
fn a_binary_stl_with_a_coordinate_that_is_not_a_number_is_refused() {
    for bad in [f32::NAN, f32::INFINITY] {
        let mut t = cube_triangles();
        t[3][1][2] = bad;
        let (code, out, err) = info(&binary("cube", &t));
        assert_eq!(code, 2, "{out}{err}");
        assert!(
            err.contains("triangle 4 has a corner that is not a finite number"),
            "{err}"
        );
        assert!(err.contains("help:"), "{err}");
        assert!(!out.contains("NaN"), "{out}");
    }
}

/// A mesh that does not stand on z = 0 is moved onto the bed, and the
/// summary says by how much; a binary mesh's errors name the file with no
/// made-up line and column.
#[test]
fn a_mesh_off_the_bed_is_moved_onto_it_and_said_so() {
    let d = tempfile::tempdir().unwrap();
    let below: Vec<[[f32; 3]; 3]> = cube_triangles()
        .into_iter()
        .map(|t| t.map(|p| [p[0], p[1], p[2] - 3.5]))
        .collect();
    let p = d.path().join("below.stl");
    std::fs::write(&p, binary("below", &below)).unwrap();
    let o = common::tessera()
        .args(["slice"])
        .arg(&p)
        .arg("-o")
        .arg(d.path().join("below.gcode"))
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        out.contains("lowest point is at z = -3.500 mm") && out.contains("moved up by 3.500 mm"),
        "{out}"
    );
    // on the bed: no note
    let on = d.path().join("on.stl");
    std::fs::write(&on, binary("on", &cube_triangles())).unwrap();
    let o = common::tessera()
        .args(["slice"])
        .arg(&on)
        .arg("-o")
        .arg(d.path().join("on.gcode"))
        .output()
        .unwrap();
    assert!(!String::from_utf8_lossy(&o.stdout).contains("lowest point"));
    // an unknown printer for a binary mesh: the file, no position
    let o = common::tessera()
        .args(["slice", "--printer", "nope"])
        .arg(&on)
        .arg("-o")
        .arg(d.path().join("x.gcode"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err.contains(&format!("error: {}: unknown printer", on.display())),
        "{err}"
    );
    assert!(err.contains("help:"), "{err}");
}
