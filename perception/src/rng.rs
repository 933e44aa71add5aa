//! A small counter-based random generator: the same seed and inputs give the same numbers
//! on every platform and in every order of evaluation.

/// SplitMix64's finaliser: a well-mixed 64-bit hash of `x`.
pub(crate) fn mix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// FNV-1a over bytes (stable, unlike std's hasher).
pub(crate) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xCBF2_9CE4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// A uniform number in `[0, 1)` from the inputs.
pub(crate) fn unit(seed: u64, key: u64, counter: u64, lane: u64) -> f64 {
    let h = mix64(seed ^ mix64(key ^ mix64(counter ^ mix64(lane))));
    (h >> 11) as f64 / (1u64 << 53) as f64
}
