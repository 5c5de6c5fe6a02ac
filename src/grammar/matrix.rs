//! The homogeneous matrices of Table 1, as `glam::DAffine2`.
//!
//! `DAffine2` holds the upper 2 × 3 part of the paper's 3 × 3 matrices
//! (column vectors, the last row is [0 0 1]); [`to_mat3`] gives the full
//! matrix for comparison with the table.

use glam::{DAffine2, DMat2, DMat3, DVec2};

/// R3: diag(λx, λy, 1).
pub fn scaling(lx: f64, ly: f64) -> DAffine2 {
    DAffine2::from_scale(DVec2::new(lx, ly))
}

/// R4: diag(Kx, Ky, 1) with Kx, Ky = ±1. Kx = -1, Ky = 1 mirrors over the
/// Y axis; Kx = 1, Ky = -1 over the X axis.
pub fn mirroring(kx: f64, ky: f64) -> DAffine2 {
    DAffine2::from_scale(DVec2::new(kx, ky))
}

/// R4 about any line through `a` and `b`: the reflection
/// [[2dx² - 1, 2dxdy], [2dxdy, 2dy² - 1]] conjugated by the translation to `a`.
pub fn mirror_line(a: DVec2, b: DVec2) -> DAffine2 {
    let d = (b - a).normalize();
    let m = DMat2::from_cols(
        DVec2::new(2.0 * d.x * d.x - 1.0, 2.0 * d.x * d.y),
        DVec2::new(2.0 * d.x * d.y, 2.0 * d.y * d.y - 1.0),
    );
    about(a, DAffine2::from_mat2(m))
}

/// R6: [[cos θ, -sin θ], [sin θ, cos θ]], θ in degrees, counter-clockwise.
pub fn rotation(deg: f64) -> DAffine2 {
    DAffine2::from_angle(deg.to_radians())
}

/// R7: the standard shear [[1, Hx], [Hy, 1]], so x' = x + Hx·y and
/// y' = Hy·x + y.
///
/// Table 1 prints [[0, Hy], [Hx, 1]]: the zero in the top-left corner would
/// drop every x coordinate and the coefficients sit in each other's place.
/// That is a typo in the paper; this is the shear its text describes.
pub fn skewing(hx: f64, hy: f64) -> DAffine2 {
    DAffine2::from_mat2(DMat2::from_cols(DVec2::new(1.0, hy), DVec2::new(hx, 1.0)))
}

/// R5, copy `k`: rotated by k·θ and scaled by sᵏ about the pivot, then
/// displaced by k·(Mx, My).
///
/// Table 1 writes repetition as one matrix [[N+1, 0, 0], [0, N+1, 0],
/// [Mx, My, 1]], which is not a transform of the copies; the rule's text
/// (N copies displaced by Mx, My) is what is built, one matrix per copy.
pub fn repetition(k: u32, m: DVec2, deg: f64, s: f64, pivot: DVec2) -> DAffine2 {
    let k = k as f64;
    DAffine2::from_translation(m * k)
        * about(
            pivot,
            rotation(deg * k) * DAffine2::from_scale(DVec2::splat(s.powf(k))),
        )
}

/// `m` applied about the point `p`: T(p) · m · T(-p).
pub fn about(p: DVec2, m: DAffine2) -> DAffine2 {
    DAffine2::from_translation(p) * m * DAffine2::from_translation(-p)
}

/// The full 3 × 3 homogeneous matrix.
pub fn to_mat3(a: &DAffine2) -> DMat3 {
    DMat3::from(*a)
}

/// The rotation angle of a frame's x axis, in radians.
pub fn frame_angle(a: &DAffine2) -> f64 {
    a.matrix2.x_axis.to_angle()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(a: &DAffine2) -> [[f64; 3]; 3] {
        to_mat3(a).transpose().to_cols_array_2d()
    }

    fn close(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> bool {
        a.iter()
            .flatten()
            .zip(b.iter().flatten())
            .all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn r3_scaling_matrix() {
        assert!(close(
            rows(&scaling(2.0, 0.5)),
            [[2.0, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 1.0]]
        ));
        assert_eq!(
            scaling(2.0, 0.5).transform_point2(DVec2::new(3.0, 4.0)),
            DVec2::new(6.0, 2.0)
        );
    }

    #[test]
    fn r4_mirroring_matrix_and_involution() {
        assert!(close(
            rows(&mirroring(-1.0, 1.0)),
            [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
        ));
        let m = mirror_line(DVec2::new(1.0, 0.0), DVec2::new(2.0, 1.0));
        let twice = m * m;
        assert!(close(rows(&twice), rows(&DAffine2::IDENTITY)));
        // points on the line stay put
        assert!((m.transform_point2(DVec2::new(3.0, 2.0)) - DVec2::new(3.0, 2.0)).length() < 1e-12);
        // the 45° line through (1, 0) swaps offsets
        assert!((m.transform_point2(DVec2::new(1.0, 1.0)) - DVec2::new(2.0, 0.0)).length() < 1e-12);
    }

    #[test]
    fn r6_rotation_matrix() {
        let r = rotation(30.0);
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        assert!(close(
            rows(&r),
            [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
        ));
        assert!((rotation(90.0).transform_point2(DVec2::X) - DVec2::Y).length() < 1e-12);
    }

    #[test]
    fn r7_skew_is_the_standard_shear() {
        assert!(close(
            rows(&skewing(0.5, 0.25)),
            [[1.0, 0.5, 0.0], [0.25, 1.0, 0.0], [0.0, 0.0, 1.0]]
        ));
        assert_eq!(
            skewing(0.5, 0.0).transform_point2(DVec2::new(0.0, 2.0)),
            DVec2::new(1.0, 2.0)
        );
        assert_eq!(
            skewing(0.0, 0.5).transform_point2(DVec2::new(2.0, 0.0)),
            DVec2::new(2.0, 1.0)
        );
    }

    #[test]
    fn r5_repetition_copy_k() {
        let m = repetition(3, DVec2::new(10.0, 0.0), 30.0, 0.5, DVec2::ZERO);
        let p = m.transform_point2(DVec2::new(8.0, 0.0));
        let want = DVec2::from_angle(90f64.to_radians()) * 1.0 + DVec2::new(30.0, 0.0);
        assert!((p - want).length() < 1e-12, "{p}");
        assert!(close(
            rows(&repetition(0, DVec2::new(5.0, 5.0), 30.0, 0.5, DVec2::ONE)),
            rows(&DAffine2::IDENTITY)
        ));
    }

    #[test]
    fn pivot_conjugation() {
        let m = about(DVec2::new(5.0, 5.0), rotation(180.0));
        assert!((m.transform_point2(DVec2::new(6.0, 5.0)) - DVec2::new(4.0, 5.0)).length() < 1e-12);
    }
}
