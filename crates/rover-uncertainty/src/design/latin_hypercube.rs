//! Latin hypercube points computed one at a time (McKay, Beckman and Conover,
//! Technometrics 21:239, 1979).
//!
//! Coordinate `k` of run `i` of `n` is `(pi_k(i) + u_ik) / n`: `pi_k` a pseudo-random
//! permutation of `0..n`, a different one for each dimension, and `u_ik` a uniform jitter in
//! `(0, 1)`. Each of the `n` strata `[j/n, (j+1)/n)` of each dimension so holds exactly one
//! run. The permutation is Kensler's keyed hash with cycle walking ("Correlated
//! Multi-Jittered Sampling", Pixar Technical Memo 13-01, 2013, its `permute`): a bijection of
//! `0..2^b` (`2^b` the smallest power of two not below `n`) applied again while the result
//! is `n` or more, which gives a bijection of `0..n` computed for one index in O(1) memory
//! (fewer than two rounds on average, since `n > 2^(b-1)`).

use super::random::stream;
use crate::bits::{BELOW_ONE, key, open_unit};
use rand_core::RngCore as _;

/// Keeps the permutation keys and the jitter streams apart from the random design's.
const PERMUTATION: u64 = 0x6c68_735f_7065_726d; // "lhs_perm"
const JITTER: u64 = 0x6c68_735f_6a69_7474; // "lhs_jitt"

/// Coordinates `0..out.len()` of a run of an `n`-run Latin hypercube, `1 <= n <= 2^32`: the
/// strata of run `row < n`, the jitter of stream `jitter_stream` (the run's index).
pub(crate) fn point(seed: u64, n: u32, row: u32, jitter_stream: u64, out: &mut [f64]) {
    let mut jitter = stream(seed, JITTER, jitter_stream);
    let strata = f64::from(n);
    for (k, x) in out.iter_mut().enumerate() {
        let stratum = permute(row, n, permutation_key(seed, k));
        let u = open_unit(jitter.next_u64());
        // One or two roundings: a point within an ulp of its stratum's upper edge may land on
        // it. The clamp keeps the open interval where `n - 1 + u` rounds to `n`.
        *x = ((f64::from(stratum) + u) / strata).min(BELOW_ONE);
    }
}

/// The key of dimension `k`'s permutation.
fn permutation_key(seed: u64, k: usize) -> u32 {
    (key(seed, PERMUTATION, k as u64) >> 32) as u32
}

/// Element `i` of the permutation of `0..n` keyed by `p` (Kensler 2013), `i < n`.
#[must_use]
pub(crate) fn permute(mut i: u32, n: u32, p: u32) -> u32 {
    // The lowest `b` bits set: every step below maps `0..2^b` onto itself, since a product's,
    // an exclusive or's and a masked right shift's low bits depend only on the low bits.
    let w = if n <= 1 { 0 } else { u32::MAX >> (n - 1).leading_zeros() };
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | p >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < n {
            break;
        }
    }
    // The final rotation by `p`, in 64 bits: the listing's 32-bit `(i + p) % l` wraps for large
    // `p`, and a wrapped sum modulo an `l` that does not divide `2^32` is no longer a rotation.
    ((u64::from(i) + u64::from(p)) % u64::from(n)) as u32
}

#[cfg(test)]
mod tests {
    use super::permute;

    /// Kensler's construction is a bijection of `0..n` for every `n` and key, powers of two
    /// and their neighbours included.
    #[test]
    fn permute_is_a_bijection() {
        for n in [1u32, 2, 3, 4, 5, 7, 8, 9, 31, 32, 33, 100, 1000, 1024, 1025] {
            for p in [0u32, 1, 0xdead_beef, u32::MAX] {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let j = permute(i, n, p) as usize;
                    assert!(!seen[j], "n = {n}, p = {p:#x}: {j} twice");
                    seen[j] = true;
                }
            }
        }
    }
}
