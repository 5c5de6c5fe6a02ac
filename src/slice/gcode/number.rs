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

/// `x.round()`, halves away from zero, without the library call: the
/// writer rounds each move's E total. Adding a half and truncating
/// gives the library's answer from a half up to 2⁵² (where every number
/// is whole): the sum may round, but never across a whole number.
pub(super) fn round(x: f64) -> f64 {
    let a = x.abs();
    // (NaN, the infinities and the numbers too large to add a half to)
    if a.is_nan() || a >= 4.5e15 {
        return x.round();
    }
    // (below a half, adding one could round up to 1)
    let r = if a < 0.5 {
        0.0
    } else {
        (a + 0.5) as u64 as f64
    };
    r.copysign(x)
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

    /// Every place: `0.020`.
    pub(super) fn push_fixed(&self, out: &mut String) {
        self.write(out, false);
    }

    /// Without the zeros that end the decimals or lead them: `.02`.
    pub(super) fn push_trimmed(&self, out: &mut String) {
        self.write(out, true);
    }

    /// The number, every place or `trim`med of the zeros that end its
    /// decimals (and of a point that would end it) and of a zero before
    /// its point. It is written backwards from the end of a buffer, two
    /// digits at a time: the places come off the units first, so that
    /// every division is by 100 or 10, which is a multiplication, and
    /// the zeros are trimmed off the text.
    fn write(&self, out: &mut String, trim: bool) {
        const END: usize = 32;
        let mut buf = [b'0'; 64];
        let (mut k, mut v) = (END, self.units);
        put_digits(&mut buf, &mut k, &mut v, self.places);
        let point = k.wrapping_sub(1);
        if self.places > 0 {
            k -= 1;
            buf[k] = b'.';
        }
        let whole_zero = v == 0;
        while v >= 100 {
            put_digits(&mut buf, &mut k, &mut v, 2);
        }
        let last = if v >= 10 { 2 } else { 1 };
        put_digits(&mut buf, &mut k, &mut v, last);
        let mut end = END;
        if trim && self.places > 0 {
            while end > point + 1 && buf[end - 1] == b'0' {
                end -= 1;
            }
            if end == point + 1 {
                end = point;
            } else if whole_zero {
                k += 1;
            }
        }
        if self.negative {
            k -= 1;
            buf[k] = b'-';
        }
        // (at most a sign, 16 digits, a point and 6 decimals: 24 bytes)
        // 32 bytes from the number's start, then cut to the number: a
        // copy of a length known here is a few instructions, where one of
        // the number's length is a call
        let at = out.len();
        // SAFETY: `buf` holds only ASCII (digits, a point and a sign), so
        // it is UTF-8; checking it again cost a sixth of the number's time
        out.push_str(unsafe { std::str::from_utf8_unchecked(&buf[k..k + 32]) });
        out.truncate(at + (end - k));
    }
}

/// "00" to "99": two digits at a time halve the divisions.
const PAIRS: &[u8; 200] = b"\
    0001020304050607080910111213141516171819\
    2021222324252627282930313233343536373839\
    4041424344454647484950515253545556575859\
    6061626364656667686970717273747576777879\
    8081828384858687888990919293949596979899";

/// The last `n` digits of `*v` (zeros ahead of them, where it has fewer)
/// into `buf` before `*k`, which moves back past them, and taken off
/// `*v`.
fn put_digits(buf: &mut [u8; 64], k: &mut usize, v: &mut u64, mut n: usize) {
    while n >= 2 {
        let d = (*v % 100) as usize * 2;
        *v /= 100;
        *k -= 2;
        buf[*k] = PAIRS[d];
        buf[*k + 1] = PAIRS[d + 1];
        n -= 2;
    }
    if n == 1 {
        *k -= 1;
        buf[*k] = b'0' + (*v % 10) as u8;
        *v /= 10;
    }
}

#[cfg(test)]
mod tests {
    use super::{push_fixed, push_num, round, trim_number};
    use crate::testing::Xorshift;

    #[test]
    fn round_is_the_librarys() {
        let mut rng = Xorshift(0x853c_49e6_748f_ea9b);
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.5,
            2.5,
            -2.5,
            0.499_999_999_999_999_94,
            -0.499_999_999_999_999_94,
            4_503_599_627_370_495.5,
            4.5e15,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
        ];
        for k in 0..200_000 {
            let v = rng.centred() * 10f64.powi(k % 19 - 3);
            // and the halves and their neighbours
            let h = (v * 2.0).trunc() * 0.5;
            xs.extend([v, h, h.next_up(), h.next_down()]);
        }
        for x in xs {
            assert_eq!(round(x).to_bits(), x.round().to_bits(), "{x:e}");
        }
        assert!(round(f64::NAN).is_nan());
    }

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
        let mut rng = Xorshift(0x9e37_79b9_7f4a_7c15);
        for k in 0..20_000 {
            let v = rng.centred() * 10f64.powi(k % 9 - 2);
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
        let mut rng = Xorshift(0x2545_f491_4f6c_dd1d);
        for k in 0..20_000 {
            let v = rng.centred() * 10f64.powi(k % 7);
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
