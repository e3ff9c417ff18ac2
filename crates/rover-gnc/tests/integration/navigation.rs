//! Navigation: ideal pass-through, seeded reproducible Gaussian noise, statistics of the noise.

use std::f64::consts::PI;

use approx::assert_abs_diff_eq;
use rover_gnc::rng::NoiseRng;
use rover_gnc::{NavState, Navigation, NoiseConfig};

fn truth() -> NavState {
    NavState { t: 1.0, x: 2.0, y: -3.0, psi: 0.5, u: 0.1, v: 0.01, r: -0.2 }
}

fn noise(seed: u64) -> NoiseConfig {
    NoiseConfig { seed, position_std: 0.05, heading_std: 0.02, velocity_std: 0.01, yaw_rate_std: 0.03 }
}

#[test]
fn ideal_navigation_is_the_truth() {
    // Without noise the autopilot must see exactly the simulated state.
    let mut nav = Navigation::ideal();
    assert!(nav.is_ideal());
    assert_eq!(nav.measure(&truth()), truth());
    assert_eq!(Navigation::default(), Navigation::ideal());
}

#[test]
fn noise_is_reproducible_from_the_seed() {
    // A seeded run must be repeatable: same seed, same measurements; another seed, other ones.
    let mut a = Navigation::with_noise(&noise(11)).unwrap();
    let mut b = Navigation::with_noise(&noise(11)).unwrap();
    let mut c = Navigation::with_noise(&noise(12)).unwrap();
    for _ in 0..100 {
        let (ma, mb, mc) = (a.measure(&truth()), b.measure(&truth()), c.measure(&truth()));
        assert_eq!(ma, mb);
        assert!((ma.x - mc.x).abs() > 0.0);
        assert_abs_diff_eq!(ma.t, 1.0, epsilon = 0.0);
    }
}

#[test]
fn noise_is_zero_mean_with_the_configured_deviation() {
    // Gaussian noise N(0, sigma^2): over n samples the mean is within a few sigma/sqrt(n) of zero.
    let mut nav = Navigation::with_noise(&noise(5)).unwrap();
    let n = 20_000;
    let (mut sum, mut sum_sq, mut sum_psi) = (0.0, 0.0, 0.0);
    for _ in 0..n {
        let m = nav.measure(&truth());
        let dx = m.x - truth().x;
        sum += dx;
        sum_sq += dx * dx;
        sum_psi += m.psi - truth().psi;
    }
    let nf = f64::from(n);
    let mean = sum / nf;
    let std = (sum_sq / nf - mean * mean).sqrt();
    assert!(mean.abs() < 4.0 * 0.05 / nf.sqrt(), "mean {mean}");
    assert_abs_diff_eq!(std, 0.05, epsilon = 0.05 * 0.03);
    assert!((sum_psi / nf).abs() < 4.0 * 0.02 / nf.sqrt());
}

#[test]
fn gaussian_generator_has_unit_variance_and_a_pinned_sequence() {
    // The polar method gives N(0, 1); the first samples of a seed are pinned so that a platform or refactor
    // change shows. An independent Python transcription (math.log) gives the same four values.
    let mut g = NoiseRng::new(2024);
    let pinned: [u64; 4] = [0x3fe9_356a_7a1b_be22, 0xbfe7_809a_df63_7526, 0xbfe4_5648_f30d_6b8e, 0xbff7_625d_e4f9_85f6];
    for (bits, value) in pinned.into_iter().zip([
        0.787_770_498_745_832_5,
        -0.734_448_849_015_880_9,
        -0.635_532_831_870_806_2,
        -1.461_515_325_958_655_5,
    ]) {
        let z = g.next_gaussian();
        assert_eq!(z.to_bits(), bits);
        assert_abs_diff_eq!(z, value, epsilon = 1e-15);
    }
    let n = 50_000;
    let (mut s, mut s2) = (0.0, 0.0);
    for _ in 0..n {
        let z = g.next_gaussian();
        s += z;
        s2 += z * z;
    }
    let nf = f64::from(n);
    assert!((s / nf).abs() < 4.0 / nf.sqrt());
    assert_abs_diff_eq!(s2 / nf, 1.0, epsilon = 0.03);
}

#[test]
fn measured_heading_stays_wrapped() {
    // A heading near +-pi plus noise must still be a heading in [-pi, pi).
    let mut nav = Navigation::with_noise(&NoiseConfig { heading_std: 0.5, ..noise(1) }).unwrap();
    let near_pi = NavState { psi: PI - 1e-3, ..truth() };
    for _ in 0..1000 {
        let psi = nav.measure(&near_pi).psi;
        assert!((-PI..PI).contains(&psi), "{psi}");
    }
}

#[test]
fn rejects_bad_deviations() {
    // A negative or non-finite standard deviation is not a distribution.
    let err = Navigation::with_noise(&NoiseConfig { velocity_std: -1.0, ..noise(0) }).unwrap_err();
    assert!(err.to_string().starts_with("velocity_std:"), "{err}");
}
