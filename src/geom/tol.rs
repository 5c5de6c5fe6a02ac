//! The tolerances that decide when two computed numbers are the same, or
//! when one is nothing, each named for what it compares and sized for a
//! reason. Every stage takes them from here, not from a bare literal.
//! (The clipper boundary's own, in integer µm, are [`super::clip`]'s.)

/// Two lengths, coordinates or heights in mm within this are one: a
/// millionth of a micrometre, far below the 1 µm grid of the polygons and
/// far above f64's rounding on a 1 m bed (about 1e-13 mm). Also the least
/// a length that is divided by may be.
pub const SAME_MM: f64 = 1e-9;

/// Two unitless numbers (ratios, fractions, curve parameters, zooms,
/// angles) within this are one: f64 rounding after a few dozen operations
/// on numbers near 1 stays far below it.
pub const SAME: f64 = 1e-9;

/// A divisor, a determinant, a cross product or a parameter interval
/// below this is zero but for rounding: it only keeps a division from
/// blowing up, and decides no geometry.
pub const DEGENERATE: f64 = 1e-12;

/// A move, offset or distance this short in mm is none: a nanometre, a
/// thousandth of the finest motor step any printer makes.
pub const NO_LENGTH_MM: f64 = 1e-6;

/// A region whose area in mm² is below this is empty: a square a
/// micrometre on a side, the polygons' own grid.
pub const NO_AREA_MM2: f64 = 1e-6;

/// A value within this fraction of a step of the step is on it: taken
/// off before rounding up to a tenth of a mm (or snapping to a field's
/// step), so that a value on a step, give or take rounding, stays there.
pub const ON_STEP: f64 = 1e-6;

/// A turn in radians below which a corner is straight (or, from π, a
/// full reversal): a micro-radian, a micrometre's offset over a metre.
pub const STRAIGHT_RAD: f64 = 1e-6;

/// A 2 × 2 transform whose determinant is within this of zero flattens
/// the plane: refused, as no shape survives it at any printable size.
pub const SINGULAR: f64 = 1e-6;
