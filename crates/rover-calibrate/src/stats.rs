//! Student's t distribution for the intervals, and the information criteria.

/// `ln Gamma(x)` for `x > 0`: Lanczos' approximation (g = 7, nine coefficients, as in
/// Numerical Recipes 3rd ed. section 6.1 and Boost), relative error below 1e-15.
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Gamma(x) Gamma(1 - x) = pi / sin(pi x).
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut sum = C[0];
    for (k, c) in C.iter().enumerate().skip(1) {
        sum += c / (x + k as f64);
    }
    let t = x + G + 0.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// The regularised incomplete beta function `I_x(a, b)` by its continued fraction (modified
/// Lentz; Numerical Recipes 3rd ed. section 6.4), to about 1e-14.
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front = (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    // The fraction converges fast for x < (a + 1) / (a + b + 2); use the symmetry otherwise.
    if x > (a + 1.0) / (a + b + 2.0) {
        return 1.0 - incomplete_beta(b, a, 1.0 - x);
    }
    let tiny = 1e-300;
    let (mut c, mut d) = (1.0, 1.0 - (a + b) * x / (a + 1.0));
    if d.abs() < tiny {
        d = tiny;
    }
    d = 1.0 / d;
    let mut f = d;
    for m in 1..=300 {
        let m = f64::from(m);
        for numerator in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + numerator * d;
            if d.abs() < tiny {
                d = tiny;
            }
            c = 1.0 + numerator / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            f *= c * d;
        }
        if (c * d - 1.0).abs() < 1e-15 {
            break;
        }
    }
    front * f / a
}

/// The CDF of Student's t with `dof` degrees of freedom at `t`.
#[must_use]
pub fn t_cdf(t: f64, dof: f64) -> f64 {
    let tail = 0.5 * incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t));
    if t >= 0.0 { 1.0 - tail } else { tail }
}

/// The quantile of Student's t with `dof > 0` degrees of freedom at probability `p` in
/// (0, 1): bisection on [`t_cdf`] from the normal quantile's bracket, to 1e-12.
#[must_use]
pub fn t_quantile(p: f64, dof: f64) -> f64 {
    if p < 0.5 {
        return -t_quantile(1.0 - p, dof);
    }
    let (mut low, mut high) = (0.0, rover_uncertainty::normal_quantile(p).max(1.0));
    while t_cdf(high, dof) < p {
        high *= 2.0;
    }
    while high - low > 1e-12 * high.max(1.0) {
        let middle = 0.5 * (low + high);
        if t_cdf(middle, dof) < p { low = middle } else { high = middle }
    }
    0.5 * (low + high)
}

/// Akaike's information criterion of a least-squares fit with Gaussian errors, up to a
/// constant shared by every model fitted to the same data: `n ln(RSS / n) + 2 p`
/// (Akaike 1974).
#[must_use]
pub fn aic(rss: f64, n: usize, p: usize) -> f64 {
    let n = n as f64;
    n * (rss / n).ln() + 2.0 * p as f64
}

/// Schwarz's Bayesian information criterion, likewise: `n ln(RSS / n) + p ln n` (Schwarz 1978).
#[must_use]
pub fn bic(rss: f64, n: usize, p: usize) -> f64 {
    let n = n as f64;
    n * (rss / n).ln() + p as f64 * n.ln()
}

#[cfg(test)]
mod tests {
    use super::{t_cdf, t_quantile};

    #[test]
    fn t_quantiles_match_the_tables() {
        // Two-sided 95 % points, from any table of Student's t (e.g. NIST/SEMATECH
        // e-Handbook 1.3.6.7.2): 12.706 (1), 4.303 (2), 2.228 (10), 2.042 (30), 1.984 (100).
        for (dof, expected) in [(1.0, 12.706_2), (2.0, 4.302_7), (10.0, 2.228_1), (30.0, 2.042_3), (100.0, 1.984_0)] {
            let q = t_quantile(0.975, dof);
            assert!((q - expected).abs() < 1e-3, "dof {dof}: {q}");
            assert!((t_cdf(q, dof) - 0.975).abs() < 1e-10);
        }
        // One degree of freedom is the Cauchy distribution: F(t) = 1/2 + atan(t)/pi.
        for t in [-3.0_f64, -0.5, 0.2, 4.0] {
            assert!((t_cdf(t, 1.0) - (0.5 + t.atan() / std::f64::consts::PI)).abs() < 1e-12);
        }
    }
}
