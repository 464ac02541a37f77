//! The unit tests' random numbers: a xorshift64 stream of uniform values in [0, 1), so a
//! test sees varied input and the same input on every run, without a dependency.

/// Uniform values in [0, 1) from `seed` (53 bits each).
pub(crate) fn uniform(mut state: u64) -> impl FnMut() -> f64 {
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}
