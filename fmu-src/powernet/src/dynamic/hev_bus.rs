//! The HEVs' bus with the NiMH pack, shared by their forward plants
//! ([`super::series_plant`], [`super::parallel_plant`]): the battery's
//! bounds over a step, its steps at a mean power, and where the power it
//! could not take or give goes.

use super::battery::{ImpedanceBattery, Ledger as BatteryLedger, NimhEcm, StepResult};
use crate::battery::Battery;
use crate::vehicle::Loads;
use crate::Clampf;

/// The loads for setpoint `p_l_set` \[W\] (the class' `P_L` unless
/// `flexible`), and whether the setpoint was held within the loads' range.
pub fn loads(l: &Loads, flexible: bool, p_l_set: f64) -> (f64, bool) {
    if !flexible {
        return (l.p_l, false);
    }
    let p = if p_l_set.is_finite() { p_l_set } else { l.p_l };
    let q = p.clampf(l.p_l_min, l.p_l_max);
    (q, q != p_l_set)
}

/// The SOCs at the class' `soe_min` and `soe_max` \[-\].
pub fn soc_window(bat: &NimhEcm, class: &Battery) -> (f64, f64) {
    (bat.soc_of_soe(class.soe_min), bat.soc_of_soe(class.soe_max))
}

/// The battery's terminal power bounds for a step of `dt` \[s\] from now
/// \[W\]: the circuit's limits (current, voltage) at this instant, the
/// class' power limits, and the mean power of the constant current that
/// reaches the class' SOE window's edge at the step's end (`window`: the
/// window's SOCs, [`soc_window`]).
pub fn bounds(bat: &NimhEcm, class: &Battery, dt: f64, window: (f64, f64)) -> (f64, f64) {
    let x = bat.state();
    let soc = x[0];
    let (soc_lo, soc_hi) = window;
    let q = bat.q();
    let lim = bat.limits();
    let i_hi = ((soc_hi - soc) * q / (bat.eta_c(1.0) * dt)).clampf(0.0, lim.i_max.max(0.0));
    let i_lo = (-(soc - soc_lo) * q / dt).clampf(lim.i_min.min(0.0), 0.0);
    let p_at = |i: f64| bat.advance(&x, i, dt).1.e_term / dt;
    let hi = bat
        .current_for_power(1e9)
        .p_b_met
        .min(class.p_b_max)
        .min(p_at(i_hi))
        .max(0.0);
    let lo = bat
        .current_for_power(-1e9)
        .p_b_met
        .max(class.p_b_min)
        .max(p_at(i_lo))
        .min(0.0);
    (lo, hi)
}

/// A battery step of `dt` \[s\] at mean terminal power `p_b` \[W\]: what
/// [`ImpedanceBattery::step`] gives, with the constant current found by
/// Newton's method on the step's terminal energy (a few steps of the
/// circuit instead of bisections of eighty) and the step taken at it where
/// it keeps every limit (current, voltage at both ends, SOC); where Newton
/// does not converge or a limit would bind, `step` itself.
pub fn battery_step(bat: &mut NimhEcm, p_b: f64, dt: f64) -> StepResult {
    let x = bat.state();
    let target = p_b * dt;
    let e = |i: f64| bat.advance(&x, i, dt).1.e_term - target;
    let tol = 1e-13 * target.abs().max(1.0);
    let mut i = p_b / bat.u(&x, 0.0).max(1.0);
    let mut ok = p_b == 0.0;
    if ok {
        i = 0.0;
    }
    for _ in 0..8 {
        if ok {
            break;
        }
        let r = e(i);
        if r.abs() <= tol {
            ok = true;
            break;
        }
        let d = 1e-6 * (1.0 + i.abs());
        // The difference towards zero current stays on the step's side of
        // the resistance tables' switch at 0.
        let d = if i > 0.0 { -d } else { d };
        let slope = (e(i + d) - r) / d;
        if !(slope.is_finite() && slope > 0.0) {
            break;
        }
        let next = i - r / slope;
        if next.signum() != p_b.signum() {
            break;
        }
        i = next;
    }
    if ok {
        // The step at `i` if it stays within every limit (else `step`).
        let lim = bat.limits();
        let (x1, ledger) = bat.advance(&x, i, dt);
        let (u_start, u_end) = (bat.u(&x, i), bat.u(&x1, i));
        let within = |u: f64| u >= lim.u_min && u <= lim.u_max;
        if i >= lim.i_min
            && i <= lim.i_max
            && within(u_start)
            && within(u_end)
            && x1[0] > 0.0
            && x1[0] < 1.0
        {
            bat.set_state(x1);
            let met = ledger.e_term / dt;
            return StepResult {
                i,
                dt,
                p_b_request: p_b,
                p_b_met: met,
                p_b_unmet: p_b - met,
                clamp: None,
                u_start,
                u_end,
                ledger,
            };
        }
    }
    bat.step(p_b, dt)
}

/// Where a battery step's energies go \[J\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settled {
    /// The battery step.
    pub r: StepResult,
    /// Loads supplied.
    pub e_loads: f64,
    /// Loads short.
    pub e_short: f64,
    /// What the battery could not take: dumped.
    pub e_dumped: f64,
    /// What the battery could not give beyond the loads.
    pub e_deficit: f64,
    /// Whether the bounds or the battery held the request back.
    pub clamped: bool,
}

/// One battery step of `dt` \[s\] at the bus' mean power `p_bus` \[W\] (the
/// machines' electric sum) with loads `p_l` \[W\], within the bounds `lo`,
/// `hi` \[W\] of its start: `P_b = p_bus − P_L` (3.40).
pub fn take(bat: &mut NimhEcm, p_bus: f64, p_l: f64, (lo, hi): (f64, f64), dt: f64) -> Settled {
    let want = p_bus - p_l;
    let p_b = want.clampf(lo, hi);
    let r = battery_step(bat, p_b, dt);
    let unmet = (want - r.p_b_met) * dt;
    let (e_dumped, e_short, e_deficit) = if unmet > 0.0 {
        (unmet, 0.0, 0.0)
    } else {
        let short = (-unmet).min(p_l * dt);
        (0.0, short, -unmet - short)
    };
    Settled {
        r,
        e_loads: p_l * dt - (-unmet).clampf(0.0, p_l * dt),
        e_short,
        e_dumped,
        e_deficit,
        clamped: r.clamp.is_some() || p_b != want,
    }
}

/// Visits a battery ledger's fields in one order.
pub fn visit_ledger(b: &mut BatteryLedger, f: &mut dyn FnMut(&mut f64)) {
    for v in [
        &mut b.e_term,
        &mut b.de_chem,
        &mut b.coulombic,
        &mut b.ohmic,
        &mut b.polarisation,
        &mut b.de_cap,
    ] {
        f(v);
    }
}
