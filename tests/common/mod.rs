//! Meshes shared by the integration tests that read mesh files.

#![allow(dead_code)]

/// A 10 mm cube's 12 triangles, outward.
pub fn cube_triangles() -> Vec<[[f32; 3]; 3]> {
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
pub fn binary(header: &str, tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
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
