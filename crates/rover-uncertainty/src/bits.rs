//! Integer hashing, ChaCha keys, and the map from random bits to the open unit interval,
//! shared by the designs and the bootstrap.

/// SplitMix64's increment, `2^64 / phi` rounded to odd (Steele, Lea and Flood 2014).
pub(crate) const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// SplitMix64's output function (Stafford's "Mix13" variant of the MurmurHash3 finaliser;
/// Steele, Lea and Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014): a
/// bijection of `u64` whose every output bit depends on every input bit.
#[must_use]
pub(crate) const fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A 64-bit key for `index` within the stream of `seed` kept apart by `domain`: the
/// `index`-th SplitMix64 output from a state derived from `seed` and `domain`, mixed once more
/// so that keys of neighbouring seeds share no arithmetic structure.
#[must_use]
pub(crate) const fn key(seed: u64, domain: u64, index: u64) -> u64 {
    let state = mix64(seed ^ domain);
    mix64(mix64(state.wrapping_add(index.wrapping_mul(GOLDEN))) ^ domain)
}

/// The 32-byte ChaCha key of `seed` in `domain`: four SplitMix64 outputs, little-endian.
#[must_use]
pub(crate) fn chacha_key(seed: u64, domain: u64) -> [u8; 32] {
    let mut bytes = [0u8; 32];
    for (word, chunk) in bytes.chunks_exact_mut(8).enumerate() {
        chunk.copy_from_slice(&key(seed, domain, word as u64).to_le_bytes());
    }
    bytes
}

/// `2^-52`.
const CELL: f64 = 1.0 / 4_503_599_627_370_496.0;

/// The midpoint of cell `k` of `2^52` equal cells of `[0, 1]`, from the top 52 bits of `bits`:
/// `(k + 1/2) 2^-52`, between `2^-53` and `1 - 2^-53`, so never 0 or 1.
///
/// Every such value is exact: `k + 1/2` needs 53 significant bits, an `f64`'s mantissa. (With
/// 53 bits, `(k + 1/2) 2^-53` would need 54, and its largest value would round to 1.)
#[must_use]
pub(crate) fn open_unit(bits: u64) -> f64 {
    ((bits >> 12) as f64 + 0.5) * CELL
}

/// The largest `f64` below 1, `1 - 2^-53`.
pub(crate) const BELOW_ONE: f64 = 1.0 - f64::EPSILON / 2.0;
