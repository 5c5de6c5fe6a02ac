//! Slic3r's flow model, the one place its formulas live. A bead laid `h`
//! high and `w` wide has a rounded-rectangle cross-section: its sides are
//! half-discs, so it covers `w − h·(1 − π/4)` of the layer (its spacing,
//! the distance between neighbouring beads' centres) and holds
//! `h·(w − h·(1 − π/4))` mm² of plastic. The filament feeding it is a
//! cylinder of the filament's diameter.

use std::f64::consts::{FRAC_PI_4, PI};

/// A bead: its width (what it fills, rounded sides included) and its
/// height, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flow {
    pub width: f64,
    pub height: f64,
}

impl Flow {
    /// Centre-to-centre distance of neighbouring beads, mm.
    pub fn spacing(&self) -> f64 {
        self.width - rounding(self.height)
    }

    /// The bead's cross-section, mm².
    pub fn area(&self) -> f64 {
        self.height * (self.width - rounding(self.height))
    }
}

/// The width a bead `height` mm high loses to its rounded sides, mm.
pub fn rounding(height: f64) -> f64 {
    height * (1.0 - FRAC_PI_4)
}

/// The cross-section of a filament `diameter` mm across, mm².
pub fn filament_area(diameter: f64) -> f64 {
    PI * (diameter * 0.5).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rounded_rectangle_by_hand() {
        // 0.45 wide, 0.2 high: the sides lose 0.2 × (1 − π/4) = 0.04292
        let f = Flow {
            width: 0.45,
            height: 0.2,
        };
        assert!((f.spacing() - 0.407_079_6).abs() < 1e-7);
        assert!((f.area() - 0.081_415_9).abs() < 1e-7);
        // 1.75 mm filament: 2.405 mm²
        assert!((filament_area(1.75) - 2.405_281_9).abs() < 1e-7);
    }
}
