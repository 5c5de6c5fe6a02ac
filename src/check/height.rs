//! Height: a relief lower than two layers prints as one layer or none.

use super::{Kind, Violation};
use crate::design::Built;
use crate::pattern::Pattern;

/// Every tile whose relief is lower than two layers of `lh` mm.
pub fn check(p: &Pattern, b: &Built, lh: f64) -> Vec<Violation> {
    b.layout
        .tiles
        .iter()
        .filter_map(|t| {
            let h = t.height.unwrap_or(p.relief.height);
            (h < 2.0 * lh).then(|| {
                Violation::new(
                    Kind::Height,
                    (h, 2.0 * lh, "mm"),
                    t.center,
                    format!("a relief {h} mm high is less than two {lh} mm layers"),
                    format!("height to {} mm", 2.0 * lh),
                )
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::shapes::square_design;

    #[test]
    fn a_relief_under_two_layers_fires_and_one_of_two_does_not() {
        let (p, b) = square_design(10.0, "height = 0.39");
        let v = check(&p, &b, 0.2);
        assert_eq!(v.len(), 1);
        assert_eq!((v[0].measured, v[0].limit), (0.39, 0.4));
        assert_eq!(v[0].fix, "height to 0.4 mm");
        let (p, b) = square_design(10.0, "height = 0.4");
        assert!(check(&p, &b, 0.2).is_empty());
        // with 0.3 mm layers, 0.4 mm is too low
        assert_eq!(check(&p, &b, 0.3).len(), 1);
    }
}
