//! What `check` found, and the table the CLI prints of it.

use glam::DVec2;
use serde::Serialize;

use super::{Kind, Limits, Violation};

/// Everything `check` found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub limits: Limits,
    pub violations: Vec<Violation>,
}

impl Report {
    pub fn is_clean(&self) -> bool {
        self.violations.is_empty()
    }

    pub fn count(&self, k: Kind) -> usize {
        self.violations.iter().filter(|v| v.kind == k).count()
    }

    /// The places to mark on a preview, mm.
    pub fn marks(&self) -> Vec<DVec2> {
        self.violations.iter().map(|v| DVec2::from(v.at)).collect()
    }

    /// A human-readable table, at most `rows` violations (all with 0).
    pub fn table(&self, rows: usize) -> String {
        use std::fmt::Write as _;
        let l = &self.limits;
        let mut s = format!(
            "limits: thickness ≥ {} mm, gap ≥ {} mm, radius ≥ {} mm, island ≥ {} mm², bed {}×{} mm ({}), overhang ≤ {}° ({}), layer {} mm{}\n",
            l.min_thickness,
            l.min_gap,
            l.min_radius,
            l.min_island_area,
            l.bed[0],
            l.bed[1],
            l.printer,
            l.max_overhang,
            l.material,
            l.layer_height,
            l.max_stiffness
                .map_or(String::new(), |s| format!(", stiffening ≤ ×{s}"))
        );
        if self.is_clean() {
            s.push_str("printable: no violations\n");
            return s;
        }
        let counts: Vec<String> = Kind::ALL
            .iter()
            .filter(|k| self.count(**k) > 0)
            .map(|k| format!("{} {}", self.count(*k), k.name()))
            .collect();
        let _ = writeln!(
            s,
            "{} violations: {}",
            self.violations.len(),
            counts.join(", ")
        );
        let _ = writeln!(
            s,
            "{:<10} {:>10} {:>9} {:>18} {:>5}  fix",
            "kind", "measured", "limit", "at (mm)", "tile"
        );
        let n = if rows == 0 {
            self.violations.len()
        } else {
            rows.min(self.violations.len())
        };
        for v in &self.violations[..n] {
            let _ = writeln!(
                s,
                "{:<10} {:>10} {:>9} {:>18} {:>5}  {}",
                v.kind.name(),
                format!("{:.3} {}", v.measured, v.unit),
                format!("{} {}", v.limit, v.unit),
                format!("({:.2}, {:.2})", v.at[0], v.at[1]),
                v.tile.map_or("-".into(), |t| t.to_string()),
                v.fix
            );
        }
        if n < self.violations.len() {
            let _ = writeln!(
                s,
                "... and {} more (--all or --json lists every one)",
                self.violations.len() - n
            );
        }
        s
    }
}
