//! The crate's one seeded random stream: splitmix64 (Steele, Lea & Flood 2014).
//!
//! What a user needs to know is on [`SplitMix64`] (the stage is used through the crate root).

/// The splitmix64 increment (the golden-ratio "gamma", `2^64 / φ` rounded to odd).
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// The splitmix64 output function (a bijective 64-bit mixer).
#[inline]
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// splitmix64 as a stateless hash of `z`: the first output of the stream seeded with `z`,
/// `SplitMix64::new(z).next_u64()`.
#[inline]
pub fn splitmix64(z: u64) -> u64 {
    mix(z.wrapping_add(GAMMA))
}

/// A splitmix64 stream: the state advances by a fixed odd increment and each output is the mix
/// of the new state.
///
/// The crate's one seeded random stream: splitmix64 (Steele, Lea & Flood 2014).
///
/// Tiny, fast, and good enough for shape jitter, test inputs and insertion orders; every use in
/// the crate is deterministic (a fixed seed), so results are reproducible to the bit. Not for
/// cryptography.
///
/// ```
/// use medialmark::SplitMix64;
/// let mut rng = SplitMix64::new(7);
/// let u = rng.next_f64();
/// assert!((0.0..1.0).contains(&u));
/// ```
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// The stream seeded with `seed` (any value, 0 included).
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GAMMA);
        mix(self.state)
    }

    /// Uniform in `[0, 1)` with 53 random bits: the top 53 bits of [`next_u64`](Self::next_u64)
    /// times `2^-53`.
    ///
    /// The copies this replaced wrote either `bits as f64 * (1.0 / 2^53)` or `bits as f64 / 2^53`;
    /// both give the same bits: `bits < 2^53` converts to `f64` exactly, `1.0 / 2^53` is the
    /// exact power of two `2^-53`, and multiplying or dividing by a power of two is exact (the
    /// result, 0 or at least `2^-53`, is a normal number), so neither form rounds.
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// `next_u64() % n`: an index below `n` (with the negligible modulo bias of 64 random bits).
    ///
    /// # Panics
    /// If `n` is 0.
    #[inline]
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }

    /// Uniform in `[lo, hi)`: `lo + (hi - lo) * next_f64()`.
    #[inline]
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// `base` times a factor uniform in `[1 - rel, 1 + rel)`.
    #[inline]
    pub fn jitter(&mut self, base: f64, rel: f64) -> f64 {
        base * self.uniform(1.0 - rel, 1.0 + rel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // First outputs for seed 1234567 from the reference implementation.
        let mut r = SplitMix64::new(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
        assert_eq!(r.next_u64(), 3203168211198807973);
        let x = r.next_f64();
        assert!((0.0..1.0).contains(&x));
    }

    #[test]
    fn stateless_hash_is_first_output() {
        for z in [0u64, 1, 42, u64::MAX, 0x1234_5678] {
            assert_eq!(splitmix64(z), SplitMix64::new(z).next_u64());
        }
    }

    /// Both float conversions the crate used give the same bits.
    #[test]
    fn multiply_and_divide_forms_agree() {
        let mut a = SplitMix64::new(99);
        let mut b = SplitMix64::new(99);
        for _ in 0..10_000 {
            let x = a.next_f64();
            let y = (b.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            assert_eq!(x.to_bits(), y.to_bits());
        }
        for bits in [0u64, 1, (1 << 53) - 1, 1 << 52] {
            let x = bits as f64;
            assert_eq!(
                (x * (1.0 / (1u64 << 53) as f64)).to_bits(),
                (x / (1u64 << 53) as f64).to_bits()
            );
        }
    }
}
