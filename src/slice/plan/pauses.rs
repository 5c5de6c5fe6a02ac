//! After which layers the print pauses for the fabric.

use super::super::{Layer, Settings};
use super::Pause;
use crate::error::Problem;

/// After which layers the print pauses: the last at or below each pause
/// height (the adhesion height and every `pause_at`).
pub(super) fn place_pauses(sliced: &[Layer], s: &Settings) -> Result<Vec<Pause>, Problem> {
    let top = sliced[sliced.len() - 1].z;
    let mut pauses = Vec::new();
    for (h, key, flag) in s.ordered_pauses() {
        if h >= top - crate::geom::tol::SAME_MM {
            return Err(Problem::field(
                "print",
                key,
                format!(
                    "a pause at {h} mm is at or above the top of the model ({top:.2} mm): nothing would print onto the fabric"
                ),
                format!("pause below {top:.2} mm"),
            )
            .from_flag(flag));
        }
        match super::super::pause_after(sliced, h) {
            Some(i) => pauses.push(Pause {
                after_layer: i,
                height: h,
                fabric_offset: s.fabric_thickness,
            }),
            None => {
                return Err(Problem::field(
                    "print",
                    key,
                    format!(
                        "a pause at {h} mm is below the first layer ({} mm)",
                        s.first_layer_height
                    ),
                    "pause at or above the first layer height",
                )
                .from_flag(flag));
            }
        }
    }
    Ok(pauses)
}
