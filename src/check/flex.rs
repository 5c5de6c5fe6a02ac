//! Flex: the print stiffens the fabric more than `[print] max_stiffness`
//! allows in some direction ([`crate::measure::flex`]'s estimate).

use glam::DVec2;

use super::{Kind, Violation};
use crate::design::Built;
use crate::mesh::Mesh;
use crate::pattern::Pattern;

/// The stiffest direction when its ratio to bare fabric passes `max`,
/// placed at the fabric's centre. The relief is built here when `mesh`
/// is not given. ([`super::Limits::of`] refuses a `max_stiffness` whose
/// estimate cannot be made: no such fabric, a material without a
/// modulus.)
pub fn check(p: &Pattern, b: &Built, mesh: Option<&Mesh>, max: f64) -> Vec<Violation> {
    let at = b.layout.fabric.bbox().center();
    let built;
    let mesh = match mesh {
        Some(m) => m,
        None => match crate::relief::build(&b.layout, &p.relief) {
            Ok(m) => {
                built = m;
                &built
            }
            Err(_) => return Vec::new(),
        },
    };
    match crate::measure::metrics::flex_of_design(p, b, mesh) {
        Ok(f) if f.stiffest[1] > max => vec![Violation::new(
            Kind::Flex,
            (f.stiffest[1], max, "×"),
            if at.is_finite() { at } else { DVec2::ZERO },
            format!(
                "bent along {}°, the print is {:.1} times as stiff as the bare fabric, more than the {max} allowed",
                f.stiffest[0], f.stiffest[1]
            ),
            "widen the gap or lower the relief".into(),
        )],
        _ => Vec::new(),
    }
}
