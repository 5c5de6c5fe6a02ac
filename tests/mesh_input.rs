//! Mesh files as CAD programs write them: binary STL whose header starts
//! with "solid", ASCII STL with white space before "solid", and coordinates
//! that are not numbers.

use assert_cmd::Command;

/// A 10 mm cube's 12 triangles, outward.
fn cube_triangles() -> Vec<[[f32; 3]; 3]> {
    let v = |i: usize| {
        [
            if i & 1 == 0 { 0.0 } else { 10.0 },
            if i & 2 == 0 { 0.0 } else { 10.0 },
            if i & 4 == 0 { 0.0 } else { 10.0 },
        ]
    };
    [
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ]
    .iter()
    .map(|t: &[usize; 3]| t.map(v))
    .collect()
}

/// A binary STL with the given 80-byte header text and zero normals.
fn binary(header: &str, tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = header.as_bytes().to_vec();
    b.resize(80, b' ');
    b.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        b.extend_from_slice(&[0u8; 12]);
        for p in t {
            for c in p {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}

fn info(bytes: &[u8]) -> (i32, String, String) {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("m.stl");
    std::fs::write(&p, bytes).unwrap();
    let o = Command::cargo_bin("tessera")
        .unwrap()
        .arg("info")
        .arg(&p)
        .output()
        .unwrap();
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
    let mut s = String::from("  \n\t solid cube\n");
    for t in cube_triangles() {
        s.push_str(" facet normal 0 0 0\n  outer loop\n");
        for p in t {
            s.push_str(&format!("   vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        s.push_str("  endloop\n endfacet\n");
    }
    s.push_str("endsolid cube\n");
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
