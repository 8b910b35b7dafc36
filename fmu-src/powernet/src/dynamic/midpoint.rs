//! The implicit midpoint rule on a fixed sub-step, solved by Newton's
//! method with a finite-difference Jacobian (inverted with nalgebra),
//! kept across sub-steps while it converges fast ([`Solver`]).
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

/// Simplified Newton with a kept iteration matrix: iterations of a solve
/// that may use at most this many before the matrix is formed afresh.
const MAX_ITER_KEPT: usize = 8;
/// A kept matrix is given up when an iteration's correction is not below
/// this share of the one before (slow or no convergence) \[-\].
const CONTRACTION: f64 = 0.25;

/// The implicit midpoint rule's Newton solver, which keeps its iteration
/// matrix `(I − h/2·J)⁻¹` across solves (simplified Newton) while the
/// step length (to 1e-9) and the caller's `key` (the discrete mode the Jacobian's
/// structure depends on) stay and the iterations converge fast; else it
/// forms the matrix afresh from a forward-difference Jacobian at `x0`, as
/// [`step`] does each time. A kept matrix starts from the last solve's
/// increment (a predictor of the next); a fresh one from explicit Euler.
/// Either converges to the same midpoint solution, to Newton's tolerance
/// (1e-12 relative to `1 + |x|` per component). Its
/// values are state: a run restored with them repeats bit for bit
/// ([`Solver::visit`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solver<const N: usize> {
    /// `(I − h/2·J)⁻¹` \[-\].
    inv: SMatrix<f64, N, N>,
    /// Step length it was formed for \[s\] (NaN: none).
    h: f64,
    /// The caller's mode it was formed in.
    key: [f64; 4],
    /// The last solve's `x₁ − x₀`.
    last: [f64; N],
}

impl<const N: usize> Default for Solver<N> {
    fn default() -> Self {
        Solver {
            inv: SMatrix::zeros(),
            h: f64::NAN,
            key: [f64::NAN; 4],
            last: [0.0; N],
        }
    }
}

impl<const N: usize> Solver<N> {
    /// One sub-step: `x₁` of the implicit midpoint rule from `x0` over `h`
    /// \[s\] for `dx/dt = f(x)`, and whether Newton converged. `f` writes
    /// the derivative of its first argument into its second. A non-finite
    /// derivative stops the iteration with the last finite iterate.
    pub fn step(
        &mut self,
        x0: &[f64; N],
        h: f64,
        key: [f64; 4],
        mut f: impl FnMut(&[f64; N], &mut [f64; N]),
        effort: &mut Effort,
    ) -> ([f64; N], bool) {
        effort.pieces += 1;
        let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
        // (sub-steps of one grid differ in their last bits)
        if (self.h - h).abs() <= 1e-9 * h && same(&self.key, &key) {
            let guess: [f64; N] = std::array::from_fn(|i| x0[i] + self.last[i]);
            let (x1, ok) = iterate(&self.inv, x0, guess, h, &mut f, MAX_ITER_KEPT, true, effort);
            if ok {
                self.remember(x0, &x1);
                return (x1, true);
            }
        }
        // A fresh matrix at x0.
        effort.jacobians += 1;
        let mut d0 = [0.0; N];
        f(x0, &mut d0);
        let Some(inv) = iteration_matrix(x0, &d0, h, &mut f) else {
            *self = Solver::default();
            return (*x0, false);
        };
        (self.inv, self.h, self.key) = (inv, h, key);
        // Explicit Euler as the first guess.
        let mut x1 = *x0;
        for i in 0..N {
            x1[i] = x0[i] + h * d0[i];
        }
        if x1.iter().any(|x| !x.is_finite()) {
            return (*x0, false);
        }
        let (x1, ok) = iterate(&inv, x0, x1, h, &mut f, MAX_ITER, false, effort);
        if ok {
            self.remember(x0, &x1);
        } else {
            // Not a matrix to keep.
            self.h = f64::NAN;
        }
        (x1, ok)
    }

    fn remember(&mut self, x0: &[f64; N], x1: &[f64; N]) {
        for i in 0..N {
            self.last[i] = x1[i] - x0[i];
        }
    }

    /// Visits every value in one order: what an FMU state saves.
    pub fn visit(&mut self, f: &mut dyn FnMut(&mut f64)) {
        for x in self.inv.iter_mut() {
            f(x);
        }
        f(&mut self.h);
        for x in self.key.iter_mut().chain(self.last.iter_mut()) {
            f(x);
        }
    }
}

/// `(I − h/2·J)⁻¹` with `J` the Jacobian of `f` at `x0` by forward
/// differences (`d0 = f(x0)`); `None` where it is singular.
fn iteration_matrix<const N: usize>(
    x0: &[f64; N],
    d0: &[f64; N],
    h: f64,
    f: &mut impl FnMut(&[f64; N], &mut [f64; N]),
) -> Option<SMatrix<f64, N, N>> {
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
    m.try_inverse()
}

/// Newton's iterations on `g(x₁) = x₁ − x₀ − h·f((x₀ + x₁)/2)` with the
/// iteration matrix `inv` from `x1`, at most `max_iter`; with `kept`
/// (a matrix of an earlier solve) they stop, unconverged, where a
/// correction is not below [`CONTRACTION`] of the one before. The last
/// iterate and whether it converged.
#[allow(clippy::too_many_arguments)]
fn iterate<const N: usize>(
    inv: &SMatrix<f64, N, N>,
    x0: &[f64; N],
    mut x1: [f64; N],
    h: f64,
    f: &mut impl FnMut(&[f64; N], &mut [f64; N]),
    max_iter: usize,
    kept: bool,
    effort: &mut Effort,
) -> ([f64; N], bool) {
    let mut mid = [0.0; N];
    let mut dm = [0.0; N];
    let mut before = f64::INFINITY;
    for _ in 0..max_iter {
        effort.iterations += 1;
        for i in 0..N {
            mid[i] = 0.5 * (x0[i] + x1[i]);
        }
        f(&mid, &mut dm);
        let g = SVector::<f64, N>::from_fn(|i, _| x1[i] - x0[i] - h * dm[i]);
        let delta = inv * g;
        if delta.iter().any(|d| !d.is_finite()) {
            return (x1, false);
        }
        // The correction in units of the tolerance: converged at ≤ 1.
        let mut size: f64 = 0.0;
        for i in 0..N {
            x1[i] -= delta[i];
            size = size.max(delta[i].abs() / (TOL * (1.0 + x1[i].abs())));
        }
        if size <= 1.0 {
            return (x1, true);
        }
        if kept && size > CONTRACTION * before {
            return (x1, false);
        }
        before = size;
    }
    (x1, false)
}

/// Pieces a sub-step is split into at most where Newton does not converge.
pub const MAX_PIECES: usize = 64;

/// A sub-step taken whole, or where Newton does not converge (a stiff
/// moment: a clutch that grips, a tire at standstill) in halves,
/// quarters, … up to [`MAX_PIECES`] pieces: `integrate(pieces)` gives the
/// end state, whether every solve converged, and the flows; the first that
/// converges (or the last tried) is kept.
pub fn in_pieces<S, F>(mut integrate: impl FnMut(usize) -> (S, bool, F)) -> (S, F) {
    let mut pieces = 1;
    loop {
        let (x1, ok, f) = integrate(pieces);
        if ok || pieces >= MAX_PIECES {
            return (x1, f);
        }
        pieces *= 2;
    }
}

/// One sub-step as [`Solver::step`] with a matrix formed afresh.
pub fn step<const N: usize>(
    x0: &[f64; N],
    h: f64,
    f: impl FnMut(&[f64; N], &mut [f64; N]),
    effort: &mut Effort,
) -> ([f64; N], bool) {
    Solver::default().step(x0, h, [0.0; 4], f, effort)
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

    #[test]
    fn a_kept_matrix_reaches_the_fresh_solution_with_few_jacobians() {
        // A stiff, damped Duffing oscillator with a slow forcing: the
        // Jacobian changes along the way.
        let f = |t: f64| {
            move |s: &[f64; 2], d: &mut [f64; 2]| {
                d[0] = s[1];
                d[1] = -400.0 * s[0] * (1.0 + s[0] * s[0]) - 5.0 * s[1] + 50.0 * t.sin();
            }
        };
        let (mut fresh, mut kept) = ([1.0, 0.0], [1.0, 0.0]);
        let (mut e_fresh, mut e_kept) = (Effort::default(), Effort::default());
        let mut solver = Solver::default();
        for k in 0..2000 {
            let t = 0.01 * k as f64;
            let (a, ok_a) = step(&fresh, 0.01, f(t), &mut e_fresh);
            let (b, ok_b) = solver.step(&kept, 0.01, [0.0; 4], f(t), &mut e_kept);
            assert!(ok_a && ok_b, "step {k}");
            (fresh, kept) = (a, b);
            for i in 0..2 {
                assert!(
                    (a[i] - b[i]).abs() <= 1e-9 * (1.0 + a[i].abs()),
                    "{k}: {a:?} {b:?}"
                );
            }
        }
        assert_eq!(e_fresh.jacobians, 2000);
        assert!(e_kept.jacobians < 200, "{e_kept:?}");
        // A changed key forms the matrix afresh.
        let before = e_kept.jacobians;
        solver.step(&kept, 0.01, [1.0, 0.0, 0.0, 0.0], f(0.0), &mut e_kept);
        assert_eq!(e_kept.jacobians, before + 1);
    }
}
