//! Units: millimetres (`f64`) at every interface, integer micrometres (`i64`)
//! at the clipper boundary. All conversion between the two lives here.

use glam::DVec2;

/// Micrometres per millimetre.
pub const UM_PER_MM: f64 = 1000.0;

/// A point in integer micrometres, the coordinate type of every 2-D region.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct IPoint {
    pub x: i64,
    pub y: i64,
}

impl IPoint {
    pub const fn new(x: i64, y: i64) -> Self {
        Self { x, y }
    }

    /// The nearest micrometre point to a point given in millimetres.
    pub fn from_mm(p: DVec2) -> Self {
        Self {
            x: mm_to_um(p.x),
            y: mm_to_um(p.y),
        }
    }

    /// This point in millimetres.
    pub fn to_mm(self) -> DVec2 {
        DVec2::new(um_to_mm(self.x), um_to_mm(self.y))
    }
}

/// Millimetres to the nearest micrometre.
pub fn mm_to_um(v: f64) -> i64 {
    (v * UM_PER_MM).round() as i64
}

/// Micrometres to millimetres.
pub fn um_to_mm(v: i64) -> f64 {
    v as f64 / UM_PER_MM
}

/// Square micrometres to square millimetres.
pub fn um2_to_mm2(v: f64) -> f64 {
    v / (UM_PER_MM * UM_PER_MM)
}

/// Clipper2's point scaler for tessera: coordinates handed to clipper are
/// already integer micrometres; `f64` values given to clipper (offset deltas)
/// are millimetres and are scaled by 1000.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Micro;

impl clipper2::PointScaler for Micro {
    const MULTIPLIER: f64 = UM_PER_MM;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_exact_at_micrometres() {
        for v in [-150.0, -0.001, 0.0, 0.0005, 1.234, 149.999] {
            let um = mm_to_um(v);
            assert!((um_to_mm(um) - v).abs() <= 0.0005 + 1e-12);
        }
        assert_eq!(mm_to_um(1.2345), 1235);
        assert_eq!(
            IPoint::from_mm(DVec2::new(2.0, -3.5)),
            IPoint::new(2000, -3500)
        );
    }
}
