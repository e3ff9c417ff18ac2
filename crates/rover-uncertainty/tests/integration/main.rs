//! The integration tests of `rover-uncertainty`, one module per topic, linked into one test
//! binary so that the suite builds and links once.

/// Asserts that two `f64` are the same bit for bit: the project denies float `==`, and a
/// claim of an exact value is a claim about the bits.
macro_rules! assert_bits_eq {
    ($left:expr, $right:expr $(,)?) => {
        assert_bits_eq!($left, $right, "")
    };
    ($left:expr, $right:expr, $($arg:tt)+) => {{
        let (left, right): (f64, f64) = ($left, $right);
        assert!(left.to_bits() == right.to_bits(), "{left:?} is not {right:?} bit for bit {}", format_args!($($arg)+));
    }};
}

mod design;
mod distribution;
mod no_allocation;
mod normal;
mod properties;
mod sobol_indices;
mod stats;
mod uniformity;
