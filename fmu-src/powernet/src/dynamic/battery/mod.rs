//! Impedance battery models for a forward dynamic plant (thesis 2.2.2).
//!
//! A battery is an open-circuit voltage `U_oc(SOC)` \[V\] behind an
//! impedance: an ohmic resistance and polarisation branches (RC pairs,
//! charge-transfer and diffusion elements) with voltages that are the
//! continuous state next to the state of charge `SOC` \[-\]. Charging is
//! positive (`i > 0`, `P_b > 0`), as everywhere in the crate.
//!
//! # Common interface
//!
//! [`ImpedanceBattery`]: the state `x = [SOC, u_1, …]` as a small array,
//! its [derivatives](ImpedanceBattery::derivatives) for a current `i`
//! \[A\], the terminal voltage [`U(x, i)`](ImpedanceBattery::u), the
//! current for a terminal power request
//! ([`current_for_power`](ImpedanceBattery::current_for_power): the root
//! of `U(x, i)·i = P_b` of the larger voltage), and steps over `dt` \[s\]
//! at constant current ([`step_current`](ImpedanceBattery::step_current))
//! or at a constant mean terminal power
//! ([`step`](ImpedanceBattery::step)): the constant current whose terminal
//! energy over `dt` is `P_b·dt`. The linear branches are solved exactly for
//! a constant current; SOC by coulomb counting, `dSOC/dt = η_c(i)·i/Q`.
//!
//! A request beyond the battery's current or voltage limits, or one that
//! would take SOC out of 0..1 within the step, gives the limiting current,
//! and the result says which limit and how much power was not met
//! ([`StepResult::clamp`], [`StepResult::p_b_unmet`]): nothing is lost
//! silently.
//!
//! # The energy ledger
//!
//! Every step returns its [`Ledger`]:
//!
//! ```text
//! E_term = ΔE_chem + E_coulombic + E_ohmic + E_polarisation + ΔE_C
//! ```
//!
//! with the terminal energy `E_term = ∫ U i dt` \[J\], the chemical energy
//! change `ΔE_chem = Q ∫ U_oc dSOC`, the coulombic loss `(1 − η_c)·∫U_oc i
//! dt` (charging), the ohmic loss `∫ R0 i² dt`, the polarisation loss `Σ ∫
//! u_k²/R_k dt` (the branch resistors' dissipation) and the change of the
//! energy in the capacitors `Σ ½ C_k u_k²`. Each term is computed from its
//! own closed form, so the sum closes only if the solution is right; the
//! tests check it to 1e-9.
//!
//! # State of energy
//!
//! `SOE = (E_chem(SOC) − E_0)/E_cap` with `E_chem(SOC) = Q ∫₀^SOC U_oc(s)
//! ds` \[J\], the energy the cell's reaction holds at SOC (the integral of
//! `U_oc` over the charge from SOC 0). Its rate is `dSOE/dt = U_oc η_c
//! i/E_cap`: the stored (internal) power `P_s = U_oc η_c i` of the
//! quasi-static models over `E_cap`, so this SOE is the `E_s/E_cap` of
//! (2.11)–(2.12) and the controllers' SOE control works on it unchanged.
//! `E_cap` is the class' (`data/vehicles/*.toml`); `E_0` places the
//! window: the bottom of the whole capacity for the VRLA battery, the
//! middle of the SOC range for the NiMH pack (see the models).

mod circuit;
pub mod nimh_ecm;
#[cfg(test)]
mod tests;
pub mod vrla;

pub use nimh_ecm::NimhEcm;
pub use vrla::Vrla;

use crate::numeric::{largest_feasible, nan0, root_increasing};
use std::fmt::Debug;

/// The limits of a battery's terminals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest discharge current `i_min` \[A\] (≤ 0).
    pub i_min: f64,
    /// Largest charge current `i_max` \[A\] (≥ 0).
    pub i_max: f64,
    /// Lowest terminal voltage `U_min` \[V\].
    pub u_min: f64,
    /// Highest terminal voltage `U_max` \[V\].
    pub u_max: f64,
}

/// Which limit held a request back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Clamp {
    /// The discharge current limit `i_min`.
    CurrentMin,
    /// The charge current limit `i_max`.
    CurrentMax,
    /// The terminal voltage would fall below `U_min`.
    VoltageMin,
    /// The terminal voltage would rise above `U_max`.
    VoltageMax,
    /// The largest discharge power of the circuit: the current at which
    /// `d(U·i)/di = 0`, where the two roots of `U(x, i)·i = P_b` meet (for
    /// an ohmic circuit at `U = U_source/2`), reached before `U_min`.
    MaxPower,
    /// SOC would fall below 0 within the step.
    Empty,
    /// SOC would rise above 1 within the step.
    Full,
    /// An input was NaN (or a step length not finite): it counted as 0.
    NotANumber,
}

/// The energies of a step \[J\] (module documentation, "The energy
/// ledger").
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Ledger {
    /// Terminal energy `E_term = ∫ U i dt` \[J\] (charging positive).
    pub e_term: f64,
    /// Change of the chemical energy `ΔE_chem = Q ∫ U_oc dSOC` \[J\].
    pub de_chem: f64,
    /// Coulombic loss `(1 − η_c) ∫ U_oc i dt` \[J\] (charging only).
    pub coulombic: f64,
    /// Ohmic loss `∫ R0 i² dt` \[J\].
    pub ohmic: f64,
    /// Polarisation loss `Σ ∫ u_k²/R_k dt` \[J\] (for a quasi-static
    /// branch `∫ u_k i dt`).
    pub polarisation: f64,
    /// Change of the energy in the capacitors `Δ Σ ½ C_k u_k²` \[J\].
    pub de_cap: f64,
}

impl Ledger {
    /// `E_term − (ΔE_chem + E_coulombic + E_ohmic + E_pol + ΔE_C)` \[J\]:
    /// 0 up to rounding.
    pub fn residual(&self) -> f64 {
        self.e_term - (self.de_chem + self.coulombic + self.ohmic + self.polarisation + self.de_cap)
    }

    /// The scale of the ledger's terms \[J\] (sum of their magnitudes), for
    /// a relative residual.
    pub fn scale(&self) -> f64 {
        self.e_term.abs()
            + self.de_chem.abs()
            + self.coulombic.abs()
            + self.ohmic
            + self.polarisation
            + self.de_cap.abs()
    }

    /// The sum of two ledgers (consecutive steps).
    pub fn add(&self, o: &Ledger) -> Ledger {
        Ledger {
            e_term: self.e_term + o.e_term,
            de_chem: self.de_chem + o.de_chem,
            coulombic: self.coulombic + o.coulombic,
            ohmic: self.ohmic + o.ohmic,
            polarisation: self.polarisation + o.polarisation,
            de_cap: self.de_cap + o.de_cap,
        }
    }
}

/// The outcome of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResult {
    /// The constant terminal current of the step `i` \[A\].
    pub i: f64,
    /// Step length `dt` \[s\] (0 for a step not taken).
    pub dt: f64,
    /// Requested mean terminal power `P_b` \[W\] (for a current step
    /// `P_b,met`; NaN counted as 0).
    pub p_b_request: f64,
    /// Mean terminal power delivered `P_b,met = E_term/dt` \[W\].
    pub p_b_met: f64,
    /// `P_b − P_b,met` \[W\]: what a limit held back (≈ 0 without a clamp).
    pub p_b_unmet: f64,
    /// The limit that held the request back, if any.
    pub clamp: Option<Clamp>,
    /// Terminal voltage at the start `U(x(0), i)` and end `U(x(dt), i)`
    /// of the step \[V\].
    pub u_start: f64,
    pub u_end: f64,
    /// The step's energies.
    pub ledger: Ledger,
}

/// The current for a terminal power request at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerCurrent {
    /// Terminal current `i` \[A\].
    pub i: f64,
    /// Terminal voltage `U(x, i)` \[V\].
    pub u: f64,
    /// Terminal power met `U·i` \[W\].
    pub p_b_met: f64,
    /// `P_b − U·i` \[W\].
    pub p_b_unmet: f64,
    /// The limit that held the request back, if any.
    pub clamp: Option<Clamp>,
}

/// An impedance battery: the models implement the physics (required
/// methods); limits, power requests and steps are common (provided
/// methods). The state's first element is SOC \[-\], the others are
/// polarisation voltages \[V\].
pub trait ImpedanceBattery {
    /// The continuous state `x = [SOC, u_1, …]`.
    type State: Copy + Debug + PartialEq + AsRef<[f64]> + AsMut<[f64]>;

    /// The present state.
    fn state(&self) -> Self::State;
    /// Stores `x` as it is (see [`ImpedanceBattery::set_state`]).
    fn set_state_unchecked(&mut self, x: Self::State);
    /// Rated charge `Q` \[C\].
    fn q(&self) -> f64;
    /// Coulombic efficiency `η_c(i)` \[-\] for current `i` \[A\]: the share
    /// of the charge that reaches the active material.
    fn eta_c(&self, i: f64) -> f64;
    /// Open-circuit voltage `U_oc(SOC)` \[V\].
    fn u_oc(&self, soc: f64) -> f64;
    /// Mean of `U_oc` over SOC from `s0` to `s1` \[V\] (exact for the
    /// model's `U_oc`).
    fn u_oc_mean(&self, s0: f64, s1: f64) -> f64;
    /// `E_0` \[J\]: the chemical energy at SOE 0, and `E_cap` \[J\], the
    /// energy between SOE 0 and 1 (module documentation).
    fn soe_window(&self) -> (f64, f64);
    /// Terminal limits.
    fn limits(&self) -> Limits;
    /// Terminal voltage `U(x, i)` \[V\].
    fn u(&self, x: &Self::State, i: f64) -> f64;
    /// `dx/dt` for terminal current `i` \[A\] (SOC in 1/s, voltages in
    /// V/s).
    fn derivatives(&self, x: &Self::State, i: f64) -> Self::State;
    /// Energy in the capacitors `Σ ½ C_k u_k²` \[J\] at `x`.
    fn capacitor_energy(&self, x: &Self::State) -> f64;
    /// The state after `dt` \[s\] at constant current `i` \[A\] from `x`,
    /// with the step's ledger; no limits applied (finite inputs, `dt ≥ 0`)
    /// except that SOC is held in 0..1, where the ledger then does not
    /// close: the steps keep the current within the SOC limits.
    fn advance(&self, x: &Self::State, i: f64, dt: f64) -> (Self::State, Ledger);

    /// Chemical energy `E_chem(SOC) = Q ∫₀^SOC U_oc ds` \[J\].
    fn e_chem(&self, soc: f64) -> f64 {
        let s = nan0(soc).clamp(0.0, 1.0);
        self.q() * s * self.u_oc_mean(0.0, s)
    }

    /// State of energy `SOE = (E_chem(SOC) − E_0)/E_cap` \[-\] of `x`.
    fn soe_of(&self, x: &Self::State) -> f64 {
        let (e_0, e_cap) = self.soe_window();
        (self.e_chem(x.as_ref()[0]) - e_0) / e_cap
    }

    /// State of energy of the present state \[-\].
    fn soe(&self) -> f64 {
        self.soe_of(&self.state())
    }

    /// SOC \[-\] at which SOE is `soe` (limited to SOC 0..1; NaN counts as
    /// 0), by bisection on the increasing `E_chem`.
    fn soc_of_soe(&self, soe: f64) -> f64 {
        let (e_0, e_cap) = self.soe_window();
        let e = e_0 + nan0(soe) * e_cap;
        largest_feasible(0.0, 1.0, |s| self.e_chem(s) - e)
    }

    /// Stores `x` made valid: NaN counts as 0, SOC is limited to 0..1 and
    /// each polarisation voltage to `±U_max`.
    fn set_state(&mut self, mut x: Self::State) {
        let u_max = self.limits().u_max.abs();
        for (k, v) in x.as_mut().iter_mut().enumerate() {
            *v = if k == 0 {
                nan0(*v).clamp(0.0, 1.0)
            } else {
                nan0(*v).max(-u_max).min(u_max)
            };
        }
        self.set_state_unchecked(x);
    }

    /// The battery at rest (polarisation voltages 0) at state of energy
    /// `soe` \[-\].
    fn set_rest_at_soe(&mut self, soe: f64) {
        let mut x = self.state();
        for v in x.as_mut().iter_mut() {
            *v = 0.0;
        }
        x.as_mut()[0] = self.soc_of_soe(soe);
        self.set_state(x);
    }

    /// The current range \[A\] of the current and SOC limits alone (SOC
    /// within 0..1 over a step of `dt` \[s\]), each end with its limit:
    /// [`current_range`](ImpedanceBattery::current_range) without the
    /// voltage limits.
    fn current_limits(&self, dt: f64) -> ((f64, Clamp), (f64, Clamp)) {
        let x = self.state();
        let lim = self.limits();
        let soc = x.as_ref()[0];
        let q = self.q();
        // SOC within 0..1 over the step.
        let (i_empty, i_full) = if dt > 0.0 {
            (-soc * q / dt, (1.0 - soc) * q / (self.eta_c(1.0) * dt))
        } else {
            let e = if soc <= 0.0 { 0.0 } else { f64::NEG_INFINITY };
            let f = if soc >= 1.0 { 0.0 } else { f64::INFINITY };
            (e, f)
        };
        let pick = |a: (f64, Clamp), b: (f64, Clamp), hi: bool| {
            let a_wins = if hi { a.0 <= b.0 } else { a.0 >= b.0 };
            if a_wins {
                a
            } else {
                b
            }
        };
        let hi = pick(
            (lim.i_max.max(0.0), Clamp::CurrentMax),
            (i_full.max(0.0), Clamp::Full),
            true,
        );
        let lo = pick(
            (lim.i_min.min(0.0), Clamp::CurrentMin),
            (i_empty.min(0.0), Clamp::Empty),
            false,
        );
        (lo, hi)
    }

    /// The lower and the higher of the terminal voltages \[V\] at the start
    /// and the end of a step of `dt` \[s\] (`dt = 0`: the voltage now) at
    /// current `i` \[A\] from `x`.
    fn u_ends(&self, x: &Self::State, i: f64, dt: f64) -> (f64, f64) {
        let u0 = self.u(x, i);
        if dt > 0.0 {
            let (x1, _) = self.advance(x, i, dt);
            let u1 = self.u(&x1, i);
            (u0.min(u1), u0.max(u1))
        } else {
            (u0, u0)
        }
    }

    /// The current range `[i_lo, i_hi]` \[A\] the limits allow from the
    /// present state for a step of `dt` \[s\] (`dt = 0`: at this instant),
    /// each end with the limit that sets it. Voltage limits are checked at
    /// the start and the end of the step.
    fn current_range(&self, dt: f64) -> ((f64, Clamp), (f64, Clamp)) {
        let x = self.state();
        let lim = self.limits();
        let (lo, hi) = self.current_limits(dt);
        let u_ends = |i: f64| self.u_ends(&x, i, dt);
        // Both rise with the current (by Brent's method, as bisection
        // would, in fewer evaluations).
        let over = |i: f64| u_ends(i).1 - lim.u_max;
        let g_hi = over(hi.0);
        let (i_hi, r_hi) = if g_hi > 0.0 {
            let i = root_increasing((0.0, over(0.0)), (hi.0, g_hi), over);
            (i, Clamp::VoltageMax)
        } else {
            hi
        };
        let under = |y: f64| lim.u_min - u_ends(-y).0;
        let g_lo = under(-lo.0);
        let (i_lo, r_lo) = if g_lo > 0.0 {
            let y = root_increasing((0.0, under(0.0)), (-lo.0, g_lo), under);
            (-y, Clamp::VoltageMin)
        } else {
            lo
        };
        ((i_lo, r_lo), (i_hi, r_hi))
    }

    /// The current \[A\] for terminal power `p_b` \[W\] at this instant:
    /// the root of `U(x, i)·i = P_b` of the larger voltage (the branch on
    /// which the power increases with the current), limited to the
    /// [`current_range`](ImpedanceBattery::current_range) at `dt = 0`;
    /// NaN counts as 0 and is reported.
    fn current_for_power(&self, p_b: f64) -> PowerCurrent {
        let nan = p_b.is_nan();
        let p = nan0(p_b);
        let x = self.state();
        let power = |i: f64| self.u(&x, i) * i;
        let result = |i: f64, clamp: Option<Clamp>| {
            let u = self.u(&x, i);
            PowerCurrent {
                i,
                u,
                p_b_met: u * i,
                p_b_unmet: p - u * i,
                clamp: if nan { Some(Clamp::NotANumber) } else { clamp },
            }
        };
        // Where no limit binds, the root without the voltage limits' own
        // (as in `step`).
        let ((lo, _), (hi, _)) = self.current_limits(0.0);
        let guess = 2.0 * p / self.u(&x, 0.0);
        let (a, b) = if p >= 0.0 {
            (0.0, guess.min(hi))
        } else {
            (guess.max(lo), 0.0)
        };
        let (pw_a, pw_b) = (power(a), power(b));
        let rising = a >= 0.0 || power(a + 1e-9 * a.abs().max(1e-9)) > pw_a;
        if guess.is_finite() && rising && pw_a <= p && p <= pw_b {
            let i = root_increasing((a, pw_a - p), (b, pw_b - p), |i| power(i) - p);
            let (u, lim) = (self.u(&x, i), self.limits());
            if u >= lim.u_min && u <= lim.u_max {
                return result(i, None);
            }
        }
        let ((lo, r_lo), (hi, r_hi)) = self.current_range(0.0);
        let (lo, r_lo) = max_power_current(lo, r_lo, power);
        let (p_lo, p_hi) = (power(lo), power(hi));
        let (i, clamp) = if p >= p_hi {
            (hi, (p > p_hi).then_some(r_hi))
        } else if p <= p_lo {
            (lo, (p < p_lo).then_some(r_lo))
        } else {
            let root = root_increasing((lo, p_lo - p), (hi, p_hi - p), |i| power(i) - p);
            (root, None)
        };
        result(i, clamp)
    }

    /// A step of `dt` \[s\] at constant current `i` \[A\], limited to the
    /// [`current_range`](ImpedanceBattery::current_range); NaN current
    /// counts as 0, a NaN, infinite or negative `dt` gives no step; both
    /// are reported.
    fn step_current(&mut self, i: f64, dt: f64) -> StepResult {
        let bad = i.is_nan();
        let i = nan0(i);
        if !(dt.is_finite() && dt > 0.0) {
            return no_step(self, i, dt);
        }
        let ((lo, r_lo), (hi, r_hi)) = self.current_range(dt);
        let (i, clamp) = if i > hi {
            (hi, Some(r_hi))
        } else if i < lo {
            (lo, Some(r_lo))
        } else {
            (i, None)
        };
        let mut r = take_step(self, i, dt, f64::NAN);
        r.clamp = if bad { Some(Clamp::NotANumber) } else { clamp };
        r
    }

    /// The current of [`step`](ImpedanceBattery::step) \[A\] where no limit
    /// binds, with the step's end state and ledger, found without the
    /// voltage limits' own roots: the root of the terminal energy within a
    /// bracket from 0 (no energy) to twice the current of `p_b` \[W\] at
    /// the present voltage, within the current and SOC limits, the energy
    /// rising over it (a discharge short of the maximum-power point); then
    /// the voltages at the step's ends within their limits. As it lies
    /// inside the range of all limits, where the energy rises, it is the
    /// root `step` finds there. `None` where the bracket does not hold the
    /// request or a limit binds: `step` then takes the whole range.
    fn current_within_limits(&self, p_b: f64, dt: f64) -> Option<(f64, Self::State, Ledger)> {
        let x = self.state();
        let target = p_b * dt;
        let e = |i: f64| self.advance(&x, i, dt).1.e_term;
        let ((lo, _), (hi, _)) = self.current_limits(dt);
        let guess = 2.0 * p_b / self.u(&x, 0.0);
        // At no current the terminals take no energy.
        let (a, e_a, b, e_b) = if p_b >= 0.0 {
            let b = guess.min(hi);
            (0.0, 0.0, b, e(b))
        } else {
            let a = guess.max(lo);
            (a, e(a), 0.0, 0.0)
        };
        let rising = a >= 0.0 || e(a + 1e-9 * a.abs().max(1e-9)) > e_a;
        if !(guess.is_finite() && rising && e_a <= target && target <= e_b) {
            return None;
        }
        let i = root_increasing((a, e_a - target), (b, e_b - target), |i| e(i) - target);
        let (x1, ledger) = self.advance(&x, i, dt);
        let (u0, u1, lim) = (self.u(&x, i), self.u(&x1, i), self.limits());
        (u0.min(u1) >= lim.u_min && u0.max(u1) <= lim.u_max).then_some((i, x1, ledger))
    }

    /// A step of `dt` \[s\] at the constant current whose terminal energy
    /// over the step is `p_b·dt` (a constant mean power `p_b` \[W\]), found
    /// by Brent's method (the terminal energy rises with the current) within the
    /// [`current_range`](ImpedanceBattery::current_range); a request beyond
    /// it gives the limiting current and the limit. NaN power counts as 0;
    /// a NaN, infinite or negative `dt` gives no step; both are reported.
    fn step(&mut self, p_b: f64, dt: f64) -> StepResult {
        let bad = p_b.is_nan();
        let p = nan0(p_b);
        if !(dt.is_finite() && dt > 0.0) {
            let pc = self.current_for_power(p);
            let mut r = no_step(self, pc.i, dt);
            r.p_b_request = p;
            r.p_b_unmet = p;
            return r;
        }
        let x = self.state();
        let target = p * dt;
        let e = |i: f64| self.advance(&x, i, dt).1.e_term;
        if let Some((i, x1, ledger)) = self.current_within_limits(p, dt) {
            let mut r = take_step_to(self, i, dt, p, x1, ledger);
            r.clamp = bad.then_some(Clamp::NotANumber);
            return r;
        }
        let ((lo, r_lo), (hi, r_hi)) = self.current_range(dt);
        let (lo, r_lo) = max_power_current(lo, r_lo, e);
        let (e_lo, e_hi) = (e(lo), e(hi));
        let (i, clamp) = if target >= e_hi {
            (hi, (target > e_hi).then_some(r_hi))
        } else if target <= e_lo {
            (lo, (target < e_lo).then_some(r_lo))
        } else {
            let root = root_increasing((lo, e_lo - target), (hi, e_hi - target), |i| e(i) - target);
            (root, None)
        };
        let mut r = take_step(self, i, dt, p);
        r.clamp = if bad { Some(Clamp::NotANumber) } else { clamp };
        r
    }
}

/// The end of the discharge range for a power request: `lo` \[A\] if the
/// power `f(i)` \[W or J\] rises from `lo` on (the usual case: `U_min`
/// lies above the maximum-power point), else the current of the largest
/// discharge (the minimum of the convex `f` on `[lo, 0]`, by golden
/// section), reported as [`Clamp::MaxPower`]. Requests are then met on the
/// branch of the larger voltage.
fn max_power_current(lo: f64, r_lo: Clamp, f: impl Fn(f64) -> f64) -> (f64, Clamp) {
    let d = 1e-9 * lo.abs().max(1e-9);
    if lo >= 0.0 || f(lo + d) >= f(lo) {
        return (lo, r_lo);
    }
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, 0.0);
    let (mut c, mut e) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fe) = (f(c), f(e));
    for _ in 0..100 {
        if fc < fe {
            b = e;
            (e, fe) = (c, fc);
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            (c, fc) = (e, fe);
            e = a + g * (b - a);
            fe = f(e);
        }
    }
    (0.5 * (a + b), Clamp::MaxPower)
}

/// Takes the step at `i` (within the limits) and reports it; the
/// request `p` (NaN: a current step, the request is what was met).
fn take_step<B: ImpedanceBattery + ?Sized>(b: &mut B, i: f64, dt: f64, p: f64) -> StepResult {
    let (x1, ledger) = b.advance(&b.state(), i, dt);
    take_step_to(b, i, dt, p, x1, ledger)
}

/// [`take_step`] with the step's end `x1` and `ledger` known.
fn take_step_to<B: ImpedanceBattery + ?Sized>(
    b: &mut B,
    i: f64,
    dt: f64,
    p: f64,
    x1: B::State,
    ledger: Ledger,
) -> StepResult {
    let x = b.state();
    let u_start = b.u(&x, i);
    b.set_state(x1);
    let u_end = b.u(&b.state(), i);
    let met = ledger.e_term / dt;
    let request = if p.is_nan() { met } else { p };
    StepResult {
        i,
        dt,
        p_b_request: request,
        p_b_met: met,
        p_b_unmet: request - met,
        clamp: None,
        u_start,
        u_end,
        ledger,
    }
}

/// The report of a step not taken (`dt` not finite or ≤ 0).
fn no_step<B: ImpedanceBattery + ?Sized>(b: &B, i: f64, dt: f64) -> StepResult {
    let x = b.state();
    let u = b.u(&x, i);
    StepResult {
        i,
        dt: 0.0,
        p_b_request: 0.0,
        p_b_met: 0.0,
        p_b_unmet: 0.0,
        clamp: if dt == 0.0 {
            None
        } else {
            Some(Clamp::NotANumber)
        },
        u_start: u,
        u_end: u,
        ledger: Ledger::default(),
    }
}
