//! Deterministic Gaussian noise for navigation: [`NoiseRng`].
//!
//! The bits come from the `rand_xoshiro` crate's xoshiro256** (Blackman and Vigna 2018),
//! seeded from one `u64` through SplitMix64 (Steele, Lea and Flood 2014), the seeding its
//! authors recommend (`SeedableRng::seed_from_u64`). Gaussian samples use Marsaglia's polar
//! method.
//!
//! # Reproducibility
//!
//! The same seed gives the same sequence on every platform, bit for bit:
//!
//! - the integer generator uses only wrapping integer arithmetic;
//! - uniforms are the top 53 bits of a `u64` times `2^-53`, exact;
//! - the polar method needs `ln` and `sqrt`. `sqrt` is correctly rounded by IEEE 754, but
//!   `f64::ln` comes from the platform's maths library and may differ in the last bit
//!   between platforms, so the logarithm is the `libm` crate's, the same Rust code (a
//!   port of musl's) everywhere.
//!
//! It is not a cryptographic generator.

use rand_core::{RngCore as _, SeedableRng as _};
use rand_xoshiro::Xoshiro256StarStar;

/// xoshiro256** seeded by SplitMix64, with uniform and Gaussian samples.
///
/// ```
/// use rover_gnc::rng::NoiseRng;
///
/// let mut a = NoiseRng::new(7);
/// let mut b = NoiseRng::new(7);
/// assert_eq!(a.next_u64(), b.next_u64());
/// let z = a.next_gaussian();
/// assert!(z.is_finite());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseRng {
    bits: Xoshiro256StarStar,
    /// The second sample of the last polar-method pair, returned next.
    spare: Option<f64>,
}

impl NoiseRng {
    /// A generator whose state is four SplitMix64 outputs of `seed`.
    ///
    /// Every seed, 0 included, gives a valid (non-zero) state.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self { bits: Xoshiro256StarStar::seed_from_u64(seed), spare: None }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.bits.next_u64()
    }

    /// A uniform sample in `[0, 1)` with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        // The top 53 bits fit an f64 mantissa exactly.
        let top = (self.next_u64() >> 11) as f64;
        top * (1.0 / 9_007_199_254_740_992.0) // 2^-53
    }

    /// A standard normal sample (mean 0, standard deviation 1).
    ///
    /// Marsaglia's polar method: draw `(u, v)` uniform in the square `[-1, 1)^2` until
    /// `0 < s = u^2 + v^2 < 1`, then `u f` and `v f` with `f = sqrt(-2 ln(s) / s)` are two
    /// independent standard normals; the second is kept for the next call.
    pub fn next_gaussian(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.next_f64() - 1.0;
            let v = 2.0 * self.next_f64() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * libm::log(s) / s).sqrt();
                self.spare = Some(v * f);
                return u * f;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The published xoshiro256** outputs after SplitMix64 seeding (an independent Python
    // transcription of both gave these): the crate must be the generator we document.
    #[test]
    fn reference_sequences() {
        let mut g = NoiseRng::new(0);
        for e in [0x99ec_5f36_cb75_f2b4, 0xbf6e_1f78_4956_452a, 0x1a5f_849d_4933_e6e0, 0x6aa5_94f1_262d_2d2c] {
            assert_eq!(g.next_u64(), e);
        }
        let mut g = NoiseRng::new(42);
        for e in [0x1578_0b2e_0c2e_c716, 0x6104_d986_6d11_3a7e, 0xae17_5332_39e4_99a1, 0xecb8_ad47_03b3_60a1] {
            assert_eq!(g.next_u64(), e);
        }
    }

    // The portable logarithm agrees with the platform's to rounding.
    #[test]
    fn portable_log_matches_std() {
        let mut g = NoiseRng::new(1);
        for _ in 0..10_000 {
            let x = g.next_f64();
            if x > 0.0 {
                let rel = (libm::log(x) - x.ln()).abs() / x.ln().abs().max(1e-300);
                assert!(rel < 1e-15, "x = {x}: {} vs {}", libm::log(x), x.ln());
            }
        }
    }

    // Uniforms must lie in [0, 1).
    #[test]
    fn uniform_range() {
        let mut g = NoiseRng::new(3);
        for _ in 0..10_000 {
            let u = g.next_f64();
            assert!((0.0..1.0).contains(&u));
        }
    }
}
