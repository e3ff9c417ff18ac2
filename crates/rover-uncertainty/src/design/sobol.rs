//! Owen-scrambled Sobol points by index.
//!
//! - The sequence: Sobol's (USSR Comput. Math. Math. Phys. 7:86, 1967) with Joe and Kuo's
//!   direction numbers `new-joe-kuo-6` (SIAM J. Sci. Comput. 30:2635, 2008; the `sobol`
//!   crate ships their file and its recurrence), 32 bits, in natural (not Gray-code) order:
//!   point `i`'s integer coordinate is the exclusive or of the direction numbers `v_b` of the
//!   bits `b` set in `i`, so any point is computed alone in at most 32 steps. The first `2^m`
//!   points are the same set in either order.
//! - The scramble: Owen's nested uniform scrambling ("Randomly permuted (t,m,s)-nets and
//!   (t,s)-sequences", 1995), which flips digit `b` of a coordinate by a random bit of its own
//!   for each value of the `b` digits before it. Those bits are drawn when needed, by hashing
//!   (seed, dimension, depth, prefix), rather than stored (the hashing of Friedel and Keller,
//!   "Fast generation of randomized low-discrepancy point sets", MCQMC 2000). The scramble
//!   keeps each power-of-two prefix of the sequence a `(t, m, s)`-net, makes every point
//!   uniform on the unit cube, and the estimators unbiased; the first point, the origin
//!   before scrambling, is kept (Owen, "On dropping the first Sobol' point", MCQMC 2020).
//! - Below the 32 net digits: 20 further random bits from the hash of the full 32-digit
//!   prefix, which is what Owen's scramble does to digits past the net's resolution, and
//!   makes 52 bits in all (see [`open_unit`]).

use std::sync::OnceLock;

use sobol::Sobol;
use sobol::params::JoeKuoD6;

use crate::bits::{GOLDEN, key, mix64, open_unit};

/// The dimensions of the generator: Joe and Kuo's `new-joe-kuo-6.1000` file.
pub(crate) const GENERATOR_DIMS: usize = 1000;
/// Digits of each coordinate that the direction numbers define: `2^32` distinct points.
const DIGITS: usize = 32;

/// Keeps the scramble's bits apart from the other designs' streams.
const DOMAIN: u64 = 0x736f_626f_6c5f_6f77; // "sobol_ow"

/// The direction numbers `v[dim][b]`, bit 31 the first digit, computed once per process.
static DIRECTIONS: OnceLock<Vec<[u32; DIGITS]>> = OnceLock::new();

/// The direction numbers of every generator dimension.
pub(crate) fn directions() -> &'static [[u32; DIGITS]] {
    DIRECTIONS.get_or_init(|| {
        let params = JoeKuoD6::standard();
        Sobol::<u32>::init_direction_vals::<u32>(GENERATOR_DIMS, DIGITS, &params)
            .into_iter()
            .map(|v| {
                let mut row = [0u32; DIGITS];
                row.copy_from_slice(&v);
                row
            })
            .collect()
    })
}

/// Point `index`'s integer coordinate in generator dimension `dim`, unscrambled: bit 31 is
/// the first binary digit.
#[must_use]
pub(crate) fn unscrambled(table: &[[u32; DIGITS]], index: u32, dim: usize) -> u32 {
    let v = &table[dim];
    let mut x = 0u32;
    let mut rest = index;
    let mut b = 0;
    while rest != 0 {
        if rest & 1 == 1 {
            x ^= v[b];
        }
        rest >>= 1;
        b += 1;
    }
    x
}

/// Point `index`'s coordinate in generator dimension `dim`, scrambled by `seed`, in `(0, 1)`.
#[must_use]
pub(crate) fn coordinate(table: &[[u32; DIGITS]], seed: u64, index: u32, dim: usize) -> f64 {
    let x = unscrambled(table, index, dim);
    let key = key(seed, DOMAIN, dim as u64);
    let scrambled = owen_scramble(x, key);
    // The 20 digits past the net's 32: random bits of the node below the full prefix.
    let tail = node_bits(key, (1u64 << DIGITS) | u64::from(x)) >> 32;
    open_unit((u64::from(scrambled) << 32) | tail)
}

/// Owen's nested uniform scramble of the 32 digits of `x`: digit `b` (from the first) is
/// flipped by the first bit of the hash of the node `(b, first b digits of x)`.
#[must_use]
fn owen_scramble(x: u32, key: u64) -> u32 {
    let mut flips = 0u32;
    for depth in 0..DIGITS {
        let prefix = u64::from(x) >> (DIGITS - depth);
        // A leading 1 above the prefix tells the depths apart: node 1 is the root.
        let node = (1u64 << depth) | prefix;
        flips |= ((node_bits(key, node) >> 63) as u32) << (DIGITS - 1 - depth);
    }
    x ^ flips
}

/// 64 random bits of a node of the scramble's binary tree.
#[must_use]
fn node_bits(key: u64, node: u64) -> u64 {
    mix64(key ^ mix64(node.wrapping_mul(GOLDEN)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first points in natural order, from the direction numbers by hand: dimension 1
    /// is van der Corput's (v_b = 2^-(b+1)); dimension 2 has s = 1, a = 0, m_1 = 1, so
    /// m_b = 1, 3, 5 and v_b = 1/2, 3/4, 5/8; dimension 3 has s = 2, a = 1, m = 1, 3, so
    /// m_3 = 2 m_2 ^ 4 m_1 ^ m_1 = 3 and v_b = 1/2, 3/4, 3/8 (Joe and Kuo's file, rows 2 and 3).
    /// Point 4 is (1/8, 5/8, 3/8), the eighth point of the Gray-code ordered sequence that
    /// scipy's `Sobol(d=3, scramble=False)` documents.
    #[test]
    fn first_points_match_the_direction_numbers() {
        let table = directions();
        assert_eq!(table.len(), GENERATOR_DIMS);
        let unit = |i: u32, dim: usize| f64::from(unscrambled(table, i, dim)) / 4_294_967_296.0;
        let expected: [[f64; 3]; 5] =
            [[0.0, 0.0, 0.0], [0.5, 0.5, 0.5], [0.25, 0.75, 0.75], [0.75, 0.25, 0.25], [0.125, 0.625, 0.375]];
        for (i, point) in expected.iter().enumerate() {
            for (dim, &x) in point.iter().enumerate() {
                assert!((unit(i as u32, dim) - x).abs() < 1e-12, "point {i}, dimension {dim}");
            }
        }
    }

    /// Owen's scramble is a bijection of the 32-digit integers for each key, and maps the
    /// first `2^m` integers' prefixes onto all `2^m` prefixes: checked on 16-bit blocks.
    #[test]
    fn scramble_permutes_prefixes() {
        for key in [0u64, 1, 0x1234_5678_9abc_def0] {
            let mut seen = vec![false; 1 << 12];
            for top in 0u32..(1 << 12) {
                let y = owen_scramble(top << 20, key) >> 20;
                assert!(!seen[y as usize]);
                seen[y as usize] = true;
            }
        }
    }
}
