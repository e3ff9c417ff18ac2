//! Explicit Runge-Kutta methods as data: a [`Tableau`] (Butcher's `c`, `a`, the solution's
//! weights and an embedded method's error weights) run by one [`ExplicitStepper`], as
//! diffsol's explicit Runge-Kutta solvers do. RK4 and Dormand-Prince 5(4) are two
//! tableaux; their integrators differ only in how they choose the step.

use super::{OdeSystem, ensure_len};
use crate::SimError;

/// How a method forms its solution from the stages.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Solution<const S: usize> {
    /// `x + h / denominator * sum_s numerators[s] k_s`: weights that are small integers
    /// over one denominator (RK4's 1, 2, 2, 1 over 6) are applied in that form, which
    /// rounds as the textbook formula does.
    Weights { numerators: [f64; S], denominator: f64 },
    /// The last stage is evaluated at the solution itself ("first same as last"): the
    /// solution is that stage's argument, and its derivative the next step's first stage.
    LastStage,
}

/// An explicit Runge-Kutta method of `S` stages.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tableau<const S: usize> {
    /// Stage times, as fractions of the step.
    pub c: [f64; S],
    /// Stage coefficients, strictly lower triangular.
    pub a: [[f64; S]; S],
    /// The solution.
    pub solution: Solution<S>,
    /// The solution's weights minus the embedded method's, for the error estimate of an
    /// adaptive method.
    pub error: Option<[f64; S]>,
}

/// The classical fourth-order method (Kutta 1901).
pub(crate) const RK4: Tableau<4> = Tableau {
    c: [0.0, 0.5, 0.5, 1.0],
    a: [[0.0; 4], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
    solution: Solution::Weights { numerators: [1.0, 2.0, 2.0, 1.0], denominator: 6.0 },
    error: None,
};

/// Dormand-Prince 5(4) (Hairer, Norsett, Wanner, "Solving ODEs I", table 5.2): the fifth
/// order solution is the seventh stage's argument.
pub(crate) const DOPRI5: Tableau<7> = Tableau {
    c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    a: [
        [0.0; 7],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0, 0.0],
        [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0],
    ],
    solution: Solution::LastStage,
    error: Some([71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0]),
};

/// The stages of an explicit method and the work vectors for them: allocated by
/// [`ExplicitStepper::open`] for the system's size, reused by every step after.
#[derive(Debug, Clone)]
pub(crate) struct ExplicitStepper<const S: usize> {
    /// `k[s]`: the derivative at stage `s`.
    k: [Vec<f64>; S],
    /// The argument of the stage being evaluated; after [`ExplicitStepper::later_stages`],
    /// that of the last stage.
    stage: Vec<f64>,
}

impl<const S: usize> Default for ExplicitStepper<S> {
    fn default() -> Self {
        Self { k: std::array::from_fn(|_| Vec::new()), stage: Vec::new() }
    }
}

impl<const S: usize> ExplicitStepper<S> {
    /// Sizes the work vectors for a system of `n` states (allocating only when `n` grows).
    pub(crate) fn open(&mut self, n: usize) {
        for k in &mut self.k {
            ensure_len(k, n);
        }
        ensure_len(&mut self.stage, n);
    }

    /// The first stage, `k_1 = f(t, x)`.
    pub(crate) fn first_stage(&mut self, system: &mut dyn OdeSystem, t: f64, x: &[f64]) -> Result<(), SimError> {
        system.rhs(t, x, &mut self.k[0])
    }

    /// Stages 2 to `S` of a step of size `h` from `(t, x)`, the first stage given:
    /// `k_s = f(t + c_s h, x + sum_j h a_sj k_j)`, zero coefficients skipped. Inlined, so
    /// that a constant tableau's zeros are folded away.
    #[inline(always)]
    pub(crate) fn later_stages(
        &mut self,
        tableau: &Tableau<S>,
        system: &mut dyn OdeSystem,
        t: f64,
        h: f64,
        x: &[f64],
    ) -> Result<(), SimError> {
        for s in 1..S {
            for (i, (stage, &xi)) in self.stage.iter_mut().zip(x).enumerate() {
                let mut acc = xi;
                for (j, &a) in tableau.a[s][..s].iter().enumerate() {
                    if a != 0.0 {
                        acc += h * a * self.k[j][i];
                    }
                }
                *stage = acc;
            }
            system.rhs(t + tableau.c[s] * h, &self.stage, &mut self.k[s])?;
        }
        Ok(())
    }

    /// Writes the step's solution from `x` into `out`.
    #[inline(always)]
    pub(crate) fn solution(&self, tableau: &Tableau<S>, h: f64, x: &[f64], out: &mut [f64]) {
        match tableau.solution {
            Solution::LastStage => out.copy_from_slice(&self.stage[..out.len()]),
            Solution::Weights { .. } => {
                out.copy_from_slice(x);
                self.advance_in_place(tableau, h, out);
            }
        }
    }

    /// Replaces `x` by the step's solution.
    #[inline(always)]
    pub(crate) fn advance_in_place(&self, tableau: &Tableau<S>, h: f64, x: &mut [f64]) {
        match tableau.solution {
            Solution::LastStage => x.copy_from_slice(&self.stage[..x.len()]),
            Solution::Weights { numerators, denominator } => {
                let scale = h / denominator;
                for (i, xi) in x.iter_mut().enumerate() {
                    let mut sum = numerators[0] * self.k[0][i];
                    for (s, &b) in numerators.iter().enumerate().skip(1) {
                        if b != 0.0 {
                            sum += b * self.k[s][i];
                        }
                    }
                    *xi += scale * sum;
                }
            }
        }
    }

    /// Writes the embedded error estimate `h sum_s e_s k_s` into `out` (zeros for a method
    /// without one).
    pub(crate) fn error(&self, tableau: &Tableau<S>, h: f64, out: &mut [f64]) {
        let Some(e) = tableau.error else {
            out.fill(0.0);
            return;
        };
        for (i, o) in out.iter_mut().enumerate() {
            *o = h * (0..S).map(|s| e[s] * self.k[s][i]).sum::<f64>();
        }
    }

    /// The last stage's derivative becomes the next step's first (first same as last).
    pub(crate) fn reuse_last_stage(&mut self) {
        let (first, rest) = self.k.split_at_mut(1);
        first[0].copy_from_slice(&rest[S - 2]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Order conditions up to the method's order: `sum b = 1`, `sum b c = 1/2`,
    /// `sum b c^2 = 1/3`, `sum b a c = 1/6`, and the row sums `sum_j a_sj = c_s`.
    fn check_order_conditions<const S: usize>(tableau: &Tableau<S>, b: [f64; S]) {
        for s in 0..S {
            let row: f64 = tableau.a[s].iter().sum();
            assert!((row - tableau.c[s]).abs() < 1e-14, "row {s}: {row} vs c {}", tableau.c[s]);
        }
        let dot = |u: &[f64; S], v: &[f64; S]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
        let c2 = tableau.c.map(|c| c * c);
        let ac: [f64; S] = std::array::from_fn(|s| dot(&tableau.a[s], &tableau.c));
        assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!((dot(&b, &tableau.c) - 0.5).abs() < 1e-14);
        assert!((dot(&b, &c2) - 1.0 / 3.0).abs() < 1e-14);
        assert!((dot(&b, &ac) - 1.0 / 6.0).abs() < 1e-14);
    }

    #[test]
    fn the_tableaux_meet_the_order_conditions() {
        let Solution::Weights { numerators, denominator } = RK4.solution else { panic!("weights") };
        check_order_conditions(&RK4, numerators.map(|n| n / denominator));
        // Dormand-Prince: the solution's weights are the last row of `a`.
        check_order_conditions(&DOPRI5, DOPRI5.a[6]);
        // The embedded fourth-order weights also sum to one.
        let e = DOPRI5.error.unwrap();
        assert!(e.iter().sum::<f64>().abs() < 1e-15);
    }
}
