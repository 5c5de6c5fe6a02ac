//! The exports made from a session's design: the OpenSCAD program that
//! rebuilds it and its 3MF package.

use super::Session;
use crate::error::{Error, Key, Problem, Result};

impl Session {
    /// The OpenSCAD program that rebuilds the design from its rules (see
    /// [`crate::export::scad`]). The relief is built first, so a relief
    /// setting is refused here as `render` would refuse it.
    pub fn scad(&mut self) -> Result<String> {
        let b = self.located(Session::built)?;
        self.located(Session::mesh)?;
        let name = self.pattern().name.as_deref().unwrap_or(self.file());
        crate::export::scad::export(self.pattern(), &b, name).map_err(|e| self.error(e))
    }

    /// The relief as a 3MF package (see [`crate::export::threemf`]), with
    /// a pause at the adhesion height and at every `pause_at`, each of
    /// which must lie within the model's height.
    pub fn threemf(&mut self) -> Result<Vec<u8>> {
        use crate::export::threemf::{About, Pause, package};
        use crate::pattern::validate::num;
        let b = self.located(Session::built)?;
        let m = self.located(Session::mesh)?;
        let pr = &self.pattern().print;
        let top = m.bbox().1.z;
        let heights = crate::slice::ordered_pauses(pr.adhesion_height, &pr.pause_at);
        let n = heights.len();
        let mut pauses = Vec::with_capacity(n);
        for (i, &(h, key)) in heights.iter().enumerate() {
            if !(h > 0.0 && h < top) {
                let e = Problem::new(
                    vec![Key::Field("print".into()), Key::Field(key.into())],
                    format!(
                        "a pause at {} mm is not within the model's height (0 to {} mm): nothing would print onto the fabric",
                        num(h),
                        num((top * 1e3).round() / 1e3)
                    ),
                )
                .help(format!("a height above 0 and below {:.2} mm", top));
                return Err(self.error(e));
            }
            let fabric = if n == 1 {
                "the fabric".to_string()
            } else {
                format!("fabric {} of {n}", i + 1)
            };
            pauses.push(Pause {
                height: h,
                message: format!(
                    "Lay {fabric} ({} mm), then resume",
                    num(crate::slice::fabric_thickness(pr))
                ),
            });
        }
        let title = self
            .pattern()
            .name
            .clone()
            .unwrap_or_else(|| self.file().to_string());
        let about = About {
            title,
            metadata: vec![
                ("tessera:tiles".into(), b.layout.tiles.len().to_string()),
                ("tessera:adhesion_height_mm".into(), num(pr.adhesion_height)),
                (
                    "tessera:fabric_thickness_mm".into(),
                    num(crate::slice::fabric_thickness(pr)),
                ),
                (
                    "tessera:pause_heights_mm".into(),
                    heights
                        .iter()
                        .map(|h| num(h.0))
                        .collect::<Vec<_>>()
                        .join(" "),
                ),
            ],
            pauses,
        };
        package(&m, &about)
            .map_err(|e| Error::Internal(format!("cannot write the 3MF package: {e}")))
    }
}
