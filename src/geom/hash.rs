//! Fast hashing for maps keyed by integer coordinates (vertex welding,
//! point lookups), where SipHash's strength is not needed and its cost
//! shows, and a seeded integer mix.

/// Maps and sets keyed by integers and integer arrays, with rustc-hash's
/// Fx hasher. On mesh welding (`benches/hash.rs`, the 20 × 20 swirl's
/// 1.98 M corners) it welds STL keys (three f32s) in about half the time
/// of the plain multiply-and-rotate hasher tessera had, whose unmixed low
/// bits crowd the table's buckets, and builder keys (four i64s) in the
/// same time; foldhash is faster on the first and slower on the second.
pub type FastMap<K, V> = std::collections::HashMap<K, V, rustc_hash::FxBuildHasher>;
pub type FastSet<K> = std::collections::HashSet<K, rustc_hash::FxBuildHasher>;

/// SplitMix64: a small, well-mixed 64-bit hash.
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
