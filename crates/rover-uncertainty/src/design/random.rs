//! Independent uniform points: ChaCha8 with one stream per run.
//!
//! The key is made from the seed; the run's index selects one of ChaCha's `2^64` streams
//! (its 64-bit nonce), and coordinate `k` is the stream's `k`-th 64-bit word. A run's numbers
//! are so a function of `(seed, run)` alone, computed from the stream's first blocks, the
//! counter-based construction of Salmon et al. ("Parallel random numbers: as easy as 1, 2,
//! 3", SC 2011) with a cipher (Bernstein, "ChaCha, a variant of Salsa20", 2008) in place of
//! their Philox. ChaCha's output is defined by integer arithmetic only, the same on every
//! platform, and `rand_chacha` keeps it value-stable.

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore as _, SeedableRng as _};

use crate::bits::{chacha_key, open_unit};

/// Keeps the random design's streams apart from the Latin hypercube's jitter.
const DOMAIN: u64 = 0x7261_6e64_6f6d_0001; // "random", 1

/// Coordinates `0..out.len()` of run `run`, each in `(0, 1)` with 52 random bits.
pub(crate) fn point(seed: u64, run: u64, out: &mut [f64]) {
    let mut rng = stream(seed, DOMAIN, run);
    for x in out {
        *x = open_unit(rng.next_u64());
    }
}

/// ChaCha8 keyed by `seed` in `domain`, positioned at the start of stream `run`.
pub(crate) fn stream(seed: u64, domain: u64, run: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::from_seed(chacha_key(seed, domain));
    rng.set_stream(run);
    rng
}
