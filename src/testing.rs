//! Helpers for the library's own tests.

/// Marsaglia's xorshift64: a fixed sequence of numbers that look random,
/// for the tests that try many inputs, the same ones on every run.
pub(crate) struct Xorshift(pub u64);

impl Xorshift {
    /// The next number of the sequence.
    pub(crate) fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// The next number as a float from −0.5 up to (not including) 0.5,
    /// its 53 top bits.
    pub(crate) fn centred(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}
