//! Numbers as G-code writes them: fixed decimals, and without the zeros
//! that end or lead them.

use std::fmt::Write as _;

/// Append `v` to `places` decimals as [`push_fixed`] does, without the
/// zeros that end its decimals (and without a point that would end it)
/// or the zero before the point: `12.5`, not `12.500`, and `.02`, not
/// `0.02` (as PrusaSlicer writes them; every firmware reads both). A
/// G-code file is mostly these numbers.
pub(super) fn push_num(out: &mut String, v: f64, places: usize) {
    match Digits::of(v, places) {
        Some(d) => d.push_trimmed(out),
        None => {
            let from = out.len();
            let _ = write!(out, "{v:.places$}");
            trim_number(out, from);
        }
    }
}

/// The zeros that end the decimals of the number written from `from`
/// (and a point that would end it) and the zero before its point,
/// taken off.
pub(super) fn trim_number(out: &mut String, from: usize) {
    if out[from..].contains('.') {
        let kept = out.trim_end_matches('0').trim_end_matches('.').len();
        out.truncate(kept);
    }
    let digits = from + usize::from(out[from..].starts_with('-'));
    if out[digits..].starts_with("0.") {
        out.remove(digits);
    }
}

/// Append `v` with `places` decimals (at most 6), as `{:.N}` would (but
/// never `-0.000`), without the float formatter: this is the G-code
/// writer's inner loop. Halves round away from zero.
pub(super) fn push_fixed(out: &mut String, v: f64, places: usize) {
    match Digits::of(v, places) {
        Some(d) => d.push_fixed(out),
        None => {
            let places = places.min(6);
            let _ = write!(out, "{v:.places$}");
        }
    }
}

/// A number rounded to a few decimal places as a whole number of them:
/// what [`push_num`] and [`push_fixed`] write.
pub(super) struct Digits {
    /// |v| in units of the last place, rounded (halves away from zero).
    units: u64,
    negative: bool,
    places: usize,
}

impl Digits {
    pub(super) const POW: [u64; 7] = [1, 10, 100, 1_000, 10_000, 100_000, 1_000_000];

    /// None for a number that is not finite or too large for the
    /// units to hold exactly.
    pub(super) fn of(v: f64, places: usize) -> Option<Digits> {
        let places = places.min(6);
        let scaled = v * Self::POW[places] as f64;
        if !scaled.is_finite() || scaled.abs() >= 9e15 {
            return None;
        }
        // (adding a half and truncating rounds as `round` does, but for a
        // value within a rounding of a half, without the library call)
        let units = (scaled.abs() + 0.5) as u64;
        Some(Digits {
            units,
            negative: scaled < 0.0 && units > 0,
            places,
        })
    }

    /// With `decimals` of the places kept (the fraction `frac` of them),
    /// and the whole part, unless it is a 0 before decimals and not
    /// `lead`.
    pub(super) fn push(&self, out: &mut String, decimals: usize, mut frac: u64, lead: bool) {
        let mut buf = [b'0'; 32];
        let mut k = buf.len();
        for _ in 0..decimals {
            k -= 1;
            buf[k] = b'0' + (frac % 10) as u8;
            frac /= 10;
        }
        if decimals > 0 {
            k -= 1;
            buf[k] = b'.';
        }
        let mut whole = self.units / Self::POW[self.places];
        if whole > 0 || decimals == 0 || lead {
            loop {
                k -= 1;
                buf[k] = b'0' + (whole % 10) as u8;
                whole /= 10;
                if whole == 0 {
                    break;
                }
            }
        }
        if self.negative {
            k -= 1;
            buf[k] = b'-';
        }
        // (ASCII digits, a point and a sign)
        out.push_str(std::str::from_utf8(&buf[k..]).unwrap_or_default());
    }

    /// Every place: `0.020`.
    pub(super) fn push_fixed(&self, out: &mut String) {
        self.push(out, self.places, self.units % Self::POW[self.places], true);
    }

    /// Without the zeros that end the decimals or lead them: `.02`.
    pub(super) fn push_trimmed(&self, out: &mut String) {
        let mut frac = self.units % Self::POW[self.places];
        let mut decimals = self.places;
        while decimals > 0 && frac.is_multiple_of(10) {
            frac /= 10;
            decimals -= 1;
        }
        self.push(out, decimals, frac, false);
    }
}

#[cfg(test)]
mod tests {
    use super::{push_fixed, push_num, trim_number};

    #[test]
    fn numbers_are_written_without_the_zeros_that_end_or_lead_them() {
        for (v, want) in [
            (12.5, "12.5"),
            (12.0, "12"),
            (0.0001, "0"),
            (-0.0001, "0"),
            (-2.25, "-2.25"),
            (100.0, "100"),
            (0.02345, ".023"),
            (-0.5, "-.5"),
            (0.9996, "1"),
            (10.02, "10.02"),
        ] {
            let mut s = String::from("X");
            push_num(&mut s, v, 3);
            assert_eq!(s, format!("X{want}"), "{v}");
        }
    }

    #[test]
    fn a_trimmed_number_is_the_fixed_one_with_its_end_and_lead_zeros_taken_off() {
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        for k in 0..20_000 {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            let v = ((rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi(k % 9 - 2);
            for places in [0, 1, 3, 5, 6] {
                let (mut fixed, mut trimmed) = (String::from("G1 X"), String::from("G1 X"));
                push_fixed(&mut fixed, v, places);
                trim_number(&mut fixed, 4);
                push_num(&mut trimmed, v, places);
                assert_eq!(trimmed, fixed, "{v} to {places} places");
            }
        }
    }

    #[test]
    fn fixed_point_numbers_read_as_the_float_formatter_writes_them() {
        let mut rng = 0x2545_f491_4f6c_dd1du64;
        for k in 0..20_000 {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            let v = ((rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi(k % 7);
            for places in [0, 3, 5] {
                let mut mine = String::new();
                push_fixed(&mut mine, v, places);
                let theirs = format!("{v:.places$}");
                // the same number to the last place (half-way cases may
                // round the other way), and never "-0"
                let (a, b): (f64, f64) = (mine.parse().unwrap(), theirs.parse().unwrap());
                assert!(
                    (a - b).abs() <= 1.01 * 10f64.powi(-(places as i32)),
                    "{v}: {mine} vs {theirs}"
                );
                assert_eq!(mine.matches('.').count(), usize::from(places > 0));
                assert_eq!(mine.split('.').nth(1).map_or(0, str::len), places, "{mine}");
                assert!(
                    !mine
                        .trim_start_matches('-')
                        .chars()
                        .all(|c| c == '0' || c == '.')
                        || !mine.starts_with('-'),
                    "{mine}"
                );
            }
        }
        let mut s = String::new();
        push_fixed(&mut s, -0.0001, 3);
        assert_eq!(s, "0.000");
        s.clear();
        push_fixed(&mut s, 0.02, 3);
        assert_eq!(s, "0.020");
        s.clear();
        push_fixed(&mut s, 123.4567, 3);
        assert_eq!(s, "123.457");
        s.clear();
        push_fixed(&mut s, -2.5, 0);
        assert_eq!(s, "-3");
    }
}
