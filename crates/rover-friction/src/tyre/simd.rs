//! Lane packs and run-time CPU dispatch for the batch paths of the magic formulas.
//!
//! A default x86-64 build may assume SSE2 only, two `f64` lanes per instruction,
//! while the machines it runs on mostly have AVX2 (four) and often AVX-512 (eight);
//! numpy, the peer of `scripts/bench-pacejka-peer.sh`, picks those at run time. This
//! module does the same for a [`LaneKernel`]: [`map`] detects the CPU's features
//! (`is_x86_feature_detected!`, which caches the answer in std's own atomic) and runs
//! a copy of the batch loop compiled for AVX-512 or AVX2,
//! falling back to the portable loop. Other architectures always take the portable
//! loop.
//!
//! The copies and their dispatch are the `multiversion` crate's: it compiles a function
//! once per listed target and calls the copy the CPU can run, so this module has no
//! `unsafe` code of its own.
//!
//! Every path performs the same IEEE operations on every value as the scalar `mu`
//! (a kernel is written once, generic over [`Real`]; Rust never contracts `a * b + c`
//! into a fused multiply-add by itself, and the kernels do not call `mul_add`), so the
//! results are bit for bit the same with any vector width; the tests check it.
//!
//! The batch loop works on packs of `L` values ([`Pack`]) so that several independent
//! vectors are in flight at once: each value goes through a long chain of dependent
//! operations (two arctangents of two divisions each, then a sine: about 90 operations),
//! and one vector at a time leaves the floating-point units waiting on latency.

use std::ops::{Add, Div, Mul, Sub};

/// The operations the kernels need, on one `f64` or on a pack of lanes.
pub(crate) trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// The result of a comparison, one flag per lane.
    type Mask: Copy;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// `f64::abs` in every lane.
    fn abs(self) -> Self;
    /// `f64::copysign` in every lane.
    fn copysign(self, sign: Self) -> Self;
    /// `if self > hi { hi } else { self }` in every lane (NaN stays NaN).
    fn at_most(self, hi: f64) -> Self;
    /// `self > c` in every lane.
    fn gt(self, c: f64) -> Self::Mask;
    /// `if mask { a } else { b }` in every lane.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn at_most(self, hi: f64) -> Self {
        if self > hi { hi } else { self }
    }
    #[inline(always)]
    fn gt(self, c: f64) -> bool {
        self > c
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask { a } else { b }
    }
}

/// `L` independent `f64` lanes; each operation applies the `f64` operation lane by lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pack<const L: usize>(pub(crate) [f64; L]);

impl<const L: usize> Pack<L> {
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut r = [0.0; L];
        for i in 0..L {
            r[i] = f(self.0[i]);
        }
        Self(r)
    }

    #[inline(always)]
    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut r = [0.0; L];
        for i in 0..L {
            r[i] = f(self.0[i], other.0[i]);
        }
        Self(r)
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const L: usize> $trait for Pack<L> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                self.zip(other, |a, b| a $op b)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const L: usize> Real for Pack<L> {
    type Mask = [bool; L];
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Self([x; L])
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f64::abs)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        self.zip(sign, f64::copysign)
    }
    #[inline(always)]
    fn at_most(self, hi: f64) -> Self {
        self.map(|a| a.at_most(hi))
    }
    #[inline(always)]
    fn gt(self, c: f64) -> [bool; L] {
        let mut r = [false; L];
        for i in 0..L {
            r[i] = self.0[i] > c;
        }
        r
    }
    #[inline(always)]
    fn select(mask: [bool; L], a: Self, b: Self) -> Self {
        let mut r = [0.0; L];
        for i in 0..L {
            r[i] = if mask[i] { a.0[i] } else { b.0[i] };
        }
        Self(r)
    }
}

/// A function of one value, written once for `f64` and for packs of lanes: the
/// batch paths evaluate it on packs, the scalar path on single values.
pub(crate) trait LaneKernel: Sync {
    /// The function, lane by lane.
    fn eval<T: Real>(&self, x: T) -> T;
}

/// The ways [`map`] can run a batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Path {
    /// The loop compiled for the build's target (SSE2 on a default x86-64 build).
    Portable,
    /// The loop compiled for AVX2 (x86-64 only).
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// The loop compiled for AVX-512F (x86-64 only).
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Path {
    /// The paths this CPU can run, fastest first.
    #[cfg(test)]
    fn available() -> Vec<Self> {
        let mut paths = Vec::new();
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                paths.push(Self::Avx512);
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                paths.push(Self::Avx2);
            }
        }
        paths.push(Self::Portable);
        paths
    }

    /// The fastest path this CPU can run.
    #[inline]
    fn best() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Self::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Self::Avx2;
            }
        }
        Self::Portable
    }
}

/// Evaluates `kernel` at every value of `xs` into `out`, over their common length, on
/// the fastest path this CPU has.
#[inline]
pub(crate) fn map<K: LaneKernel>(kernel: &K, xs: &[f64], out: &mut [f64]) {
    map_on(Path::best(), kernel, xs, out);
}

/// [`map`] on the given path; a path that this CPU lacks falls back to the portable loop.
pub(crate) fn map_on<K: LaneKernel>(path: Path, kernel: &K, xs: &[f64], out: &mut [f64]) {
    match path {
        // A batch of a few values (the slip model's wheels) runs fastest in 256-bit
        // vectors even where AVX-512 is there: Zen 4 executes 512-bit operations in two
        // halves, which lengthens the kernel's long chain of dependent operations.
        #[cfg(target_arch = "x86_64")]
        Path::Avx512 if xs.len().min(out.len()) <= x86::SHORT && std::arch::is_x86_feature_detected!("avx2") => {
            x86::avx2_short(kernel, xs, out);
        }
        #[cfg(target_arch = "x86_64")]
        Path::Avx512 if std::arch::is_x86_feature_detected!("avx512f") => x86::avx512(kernel, xs, out),
        // At most one 256-bit vector of values (a four-wheeled rover's batch): a pack of
        // 8 would spend half its work on padding.
        #[cfg(target_arch = "x86_64")]
        Path::Avx2 if xs.len().min(out.len()) <= 4 && std::arch::is_x86_feature_detected!("avx2") => {
            x86::avx2_short(kernel, xs, out);
        }
        #[cfg(target_arch = "x86_64")]
        Path::Avx2 if std::arch::is_x86_feature_detected!("avx2") => x86::avx2(kernel, xs, out),
        _ => portable(kernel, xs, out),
    }
}

/// Lanes per pack of the portable loop: with SSE2, four vectors of two.
const PORTABLE_LANES: usize = 8;

fn portable<K: LaneKernel>(kernel: &K, xs: &[f64], out: &mut [f64]) {
    packs::<K, PORTABLE_LANES>(kernel, xs, out);
}

/// Evaluates `kernel` on every pack of `L` values of `xs` into `out` (over their common
/// length), the last one padded with zeros; the kernel is inlined into the loop.
#[inline(always)]
fn packs<K: LaneKernel, const L: usize>(kernel: &K, xs: &[f64], out: &mut [f64]) {
    let n = xs.len().min(out.len());
    let (xs, out) = (&xs[..n], &mut out[..n]);
    let mut x_packs = xs.chunks_exact(L);
    let mut out_packs = out.chunks_exact_mut(L);
    for (y, x) in (&mut out_packs).zip(&mut x_packs) {
        let x: &[f64; L] = x.try_into().expect("chunks of L");
        y.copy_from_slice(&kernel.eval(Pack(*x)).0);
    }
    last_pack(xs, x_packs.remainder().len(), out_packs.into_remainder(), |x: &[f64; L]| kernel.eval(Pack(*x)).0);
}

/// The last `out.len()` values of `xs`, fewer than a pack, through `pack` padded with zeros.
#[inline(always)]
fn last_pack<const L: usize>(xs: &[f64], rest: usize, out: &mut [f64], pack: impl FnOnce(&[f64; L]) -> [f64; L]) {
    if rest > 0 {
        let mut x = [0.0; L];
        x[..rest].copy_from_slice(&xs[xs.len() - rest..]);
        out.copy_from_slice(&pack(&x)[..rest]);
    }
}

/// The loops compiled for AVX2 and AVX-512F. The pack sizes and the inlining are what
/// ran fastest on an AMD Zen 4 with rustc 1.95 (`docs/performance.md`): with AVX2, as
/// in the portable loop, packs of 8 lanes (two vectors) with the kernel inlined into the
/// loop; with AVX-512, packs of 32 lanes (four vectors), also inlined (as fast, within
/// the noise, as the kernel kept out of line, which was measured in 2026-12: packs of 8 or
/// 16 lanes were vectorised across packs, with gathers, and ran slower); short batches in
/// packs of 4 lanes, one 256-bit vector.
///
/// Each function is compiled for its one target by `multiversion` and, on a CPU without
/// that target's feature, for the build's own target: [`map_on`] calls them only after
/// checking the feature, so the second copy is never taken there.
#[cfg(target_arch = "x86_64")]
mod x86 {
    use multiversion::multiversion;

    use super::{LaneKernel, packs};

    #[multiversion(targets("x86_64+avx2"))]
    pub(super) fn avx2<K: LaneKernel>(kernel: &K, xs: &[f64], out: &mut [f64]) {
        packs::<K, 8>(kernel, xs, out);
    }

    #[multiversion(targets("x86_64+avx512f"))]
    pub(super) fn avx512<K: LaneKernel>(kernel: &K, xs: &[f64], out: &mut [f64]) {
        packs::<K, 32>(kernel, xs, out);
    }

    /// The longest batch taken by [`avx2_short`] on a CPU with AVX-512: two packs of one
    /// 256-bit vector each (a pack of 32 would evaluate mostly padding).
    pub(super) const SHORT: usize = 8;

    #[multiversion(targets("x86_64+avx2"))]
    pub(super) fn avx2_short<K: LaneKernel>(kernel: &K, xs: &[f64], out: &mut [f64]) {
        packs::<K, 4>(kernel, xs, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tyre::{
        MagicFormula, MagicFormulaParams, MagicFormulaSurface, PaperPacejka, PaperPacejkaParams, TyreConditions,
        TyreModel,
    };

    /// Slips through the linear range, the peak and saturation densely, then tiny, huge
    /// and special values: every branch of the reductions, on both signs.
    fn slips() -> Vec<f64> {
        let mut slips: Vec<f64> = (-200_000..=200_000).map(|k| f64::from(k) * 1e-5).collect();
        slips.extend((-3080..=3080).map(|k| 10f64.powf(f64::from(k) / 10.0)).flat_map(|x| [x, -x]));
        slips.extend([0.0, -0.0, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, f64::MIN, f64::MIN_POSITIVE]);
        slips.extend([-f64::MIN_POSITIVE, 5e-324, -5e-324, 1e100, -1e100, 1e101, f64::NAN]);
        slips
    }

    /// A model under test: runs the batch on a path into `out` and returns the scalar
    /// `mu` of every slip.
    type Check = Box<dyn Fn(Path, &[f64], &mut [f64]) -> Vec<f64>>;

    fn check<K: LaneKernel + TyreModel + 'static>(model: K) -> Check {
        Box::new(move |path, xs, out| {
            map_on(path, &model, xs, out);
            xs.iter().map(|&x| model.mu(x, &TyreConditions::REFERENCE)).collect()
        })
    }

    /// Both magic formulas, at their defaults and at other valid coefficients.
    fn models() -> Vec<Check> {
        let paper = [PaperPacejkaParams::default(), PaperPacejkaParams { mu_max: 0.8, b: 3.0, c: 1.2, s_crit: 0.5 }];
        let mut general: Vec<MagicFormulaParams> = MagicFormulaSurface::ALL.iter().map(|s| s.params()).collect();
        general.push(MagicFormulaParams { s_h: 0.01, s_v: -0.02, ..MagicFormulaParams::default() });
        general.push(MagicFormulaParams { e: -2.0, c: 1.3, ..MagicFormulaParams::default() });
        let paper = paper.into_iter().map(|p| check(PaperPacejka::new(p).unwrap()));
        paper.chain(general.into_iter().map(|p| check(MagicFormula::new(p).unwrap()))).collect()
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    #[test]
    fn every_path_gives_the_bits_of_the_scalar_kernel() {
        let slips = slips();
        let paths = Path::available();
        assert_eq!(paths.last(), Some(&Path::Portable));
        for (m, model) in models().iter().enumerate() {
            for &path in &paths {
                let mut out = vec![f64::NAN; slips.len()];
                let scalar = model(path, &slips, &mut out);
                for ((&x, &batch), &one) in slips.iter().zip(&out).zip(&scalar) {
                    assert!(same(batch, one), "model {m}, {path:?} at {x:e}: {batch:e} vs {one:e}");
                }
            }
        }
    }

    #[test]
    fn every_path_gives_the_bits_of_the_scalar_kernel_in_short_batches() {
        // The slip model asks for a few values at a time, which AVX-512 CPUs evaluate in
        // 256-bit vectors: the same bits, whatever the batch length.
        let slips = slips();
        for (m, model) in models().iter().enumerate() {
            for &path in &Path::available() {
                for len in 1..=9 {
                    for chunk in slips.chunks(len).step_by(7) {
                        let mut out = vec![f64::NAN; chunk.len()];
                        let scalar = model(path, chunk, &mut out);
                        for ((&x, &batch), &one) in chunk.iter().zip(&out).zip(&scalar) {
                            assert!(
                                same(batch, one),
                                "model {m}, {path:?}, length {len} at {x:e}: {batch:e} vs {one:e}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn every_path_fills_the_common_length_of_any_buffers() {
        // Lengths around the pack sizes, and input and output of different lengths: the
        // padded last pack must land where the scalar loop would put it, and nothing past
        // the shorter buffer may be written.
        let slips: Vec<f64> = (0..100).map(|k| f64::from(k) * 0.013 - 0.6).collect();
        for &path in &Path::available() {
            for model in &models() {
                for n in [0, 1, 2, 3, 4, 5, 7, 8, 9, 31, 32, 33, 63, 64, 65, 100] {
                    for extra in [0, 1, 40] {
                        // Output shorter than the input, then longer.
                        let mut out = vec![7.0; n];
                        let scalar = model(path, &slips[..(n + extra).min(slips.len())], &mut out);
                        assert!(out.iter().zip(&scalar).all(|(&a, &b)| same(a, b)), "{path:?}, n {n}");
                        let mut out = vec![7.0; n + extra];
                        let scalar = model(path, &slips[..n], &mut out);
                        assert!(out[..n].iter().zip(&scalar).all(|(&a, &b)| same(a, b)), "{path:?}, n {n}");
                        assert!(out[n..].iter().all(|&a| same(a, 7.0)), "{path:?}, n {n}: wrote past the input");
                    }
                }
            }
        }
    }
}
