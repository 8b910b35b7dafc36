//! The implicit midpoint rule on a fixed sub-step, solved by Newton's
//! method with a finite-difference Jacobian (inverted once per sub-step
//! with nalgebra).
//!
//! ```text
//! x₁ = x₀ + h·f((x₀ + x₁)/2)
//! ```
//!
//! Why this scheme: it is A-stable (the stiff modes of the tire, the drive
//! shaft and the clutch stay bounded at sub-steps of 10 ms) and it keeps
//! quadratic invariants exactly, so the energy of every inertia and spring
//! changes by exactly `h` times the power that flows into it at the
//! midpoint: the dynamic plants' ledgers close to rounding error instead of
//! to the scheme's truncation error. An adaptive solver crate would meet
//! the accuracy but not this bookkeeping, and the plants' events (clutch
//! lock, gear shifts, the driver's mode) fall on sub-step boundaries anyway.

use nalgebra::{SMatrix, SVector};

/// Newton's stopping tolerance, relative to `1 + |x|` per component.
const TOL: f64 = 1e-12;
/// Newton iterations at most; the last iterate is kept (and reported).
const MAX_ITER: usize = 12;

/// What the solves cost, counted since the start: diagnostics for the
/// benchmark, not a state of the plant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Effort {
    /// Sub-steps of the plant.
    pub sub_steps: u64,
    /// Midpoint steps (a sub-step split where Newton fails takes several).
    pub pieces: u64,
    /// Newton iterations (each one evaluation of `f` at the midpoint).
    pub iterations: u64,
    /// Jacobians formed and factorised.
    pub jacobians: u64,
}

/// One sub-step: `x₁` of the implicit midpoint rule from `x0` over `h`
/// \[s\] for `dx/dt = f(x)`, and whether Newton converged. `f` writes the
/// derivative of its first argument into its second. A non-finite
/// derivative stops the iteration with the last finite iterate.
pub fn step<const N: usize>(
    x0: &[f64; N],
    h: f64,
    mut f: impl FnMut(&[f64; N], &mut [f64; N]),
    effort: &mut Effort,
) -> ([f64; N], bool) {
    effort.pieces += 1;
    effort.jacobians += 1;
    let mut d0 = [0.0; N];
    f(x0, &mut d0);
    // The Jacobian of f at x0 by forward differences.
    let mut jac = SMatrix::<f64, N, N>::zeros();
    let mut xp = *x0;
    let mut dp = [0.0; N];
    for j in 0..N {
        let dx = 1e-7 * (1.0 + x0[j].abs());
        xp[j] = x0[j] + dx;
        f(&xp, &mut dp);
        for i in 0..N {
            jac[(i, j)] = (dp[i] - d0[i]) / dx;
        }
        xp[j] = x0[j];
    }
    let m = SMatrix::<f64, N, N>::identity() - jac * (0.5 * h);
    let Some(lu) = m.try_inverse() else {
        return (*x0, false);
    };
    // Explicit Euler as the first guess.
    let mut x1 = *x0;
    for i in 0..N {
        x1[i] = x0[i] + h * d0[i];
    }
    if x1.iter().any(|x| !x.is_finite()) {
        return (*x0, false);
    }
    let mut mid = [0.0; N];
    let mut dm = [0.0; N];
    for _ in 0..MAX_ITER {
        effort.iterations += 1;
        for i in 0..N {
            mid[i] = 0.5 * (x0[i] + x1[i]);
        }
        f(&mid, &mut dm);
        let g = SVector::<f64, N>::from_fn(|i, _| x1[i] - x0[i] - h * dm[i]);
        let delta = lu * g;
        if delta.iter().any(|d| !d.is_finite()) {
            return (x1, false);
        }
        let mut done = true;
        for i in 0..N {
            x1[i] -= delta[i];
            done &= delta[i].abs() <= TOL * (1.0 + x1[i].abs());
        }
        if done {
            return (x1, true);
        }
    }
    (x1, false)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_oscillator_keeps_its_energy_and_a_damped_one_decays() {
        // x'' = -ω² x at ω h = 5 (stiff for an explicit scheme).
        let w = 500.0;
        let mut x = [1.0, 0.0];
        let e0 = 0.5 * (w * w * x[0] * x[0] + x[1] * x[1]);
        for _ in 0..1000 {
            let (x1, ok) = step(
                &x,
                0.01,
                |s, d| {
                    d[0] = s[1];
                    d[1] = -w * w * s[0];
                },
                &mut Effort::default(),
            );
            assert!(ok);
            x = x1;
        }
        let e1 = 0.5 * (w * w * x[0] * x[0] + x[1] * x[1]);
        assert!((e1 - e0).abs() <= 1e-9 * e0, "{e0} → {e1}");
        // A stiff decay stays bounded and decays.
        let mut y = [1.0];
        for _ in 0..100 {
            y = step(&y, 0.01, |s, d| d[0] = -1e4 * s[0], &mut Effort::default()).0;
            assert!(y[0].abs() <= 1.0);
        }
        assert!(y[0].abs() < 0.1, "{}", y[0]);
    }

    #[test]
    fn it_is_second_order() {
        // x' = -x²: exact 1/(1 + t).
        let run = |n: usize| {
            let h = 1.0 / n as f64;
            let mut x = [1.0];
            for _ in 0..n {
                x = step(&x, h, |s, d| d[0] = -s[0] * s[0], &mut Effort::default()).0;
            }
            (x[0] - 0.5).abs()
        };
        let (e1, e2) = (run(10), run(20));
        assert!(e1 / e2 > 3.5 && e1 / e2 < 4.5, "{e1} {e2}");
    }
}
