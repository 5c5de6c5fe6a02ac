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
