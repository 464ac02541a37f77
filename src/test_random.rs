//! The unit tests' random numbers: a xorshift64 stream of uniform values in [0, 1), so a
//! test sees varied input and the same input on every run, without a dependency.

/// The raw 64-bit states of the stream from `seed` (nonzero): for tests that want bit
/// patterns or integers.
pub(crate) fn bits(mut state: u64) -> impl FnMut() -> u64 {
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    }
}

/// Uniform values in [0, 1) from `seed` (53 bits each of [`bits`]).
pub(crate) fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut next = bits(seed);
    move || (next() >> 11) as f64 / (1u64 << 53) as f64
}
