//! The HEVs' electric bus between their machines and the NiMH pack of
//! [`super::battery::nimh_ecm`]: the battery's bounds over a step, its
//! steps at a mean terminal power, the loads, and the energies of what the
//! battery could not take (dumped) or give (the loads short, the deficit).
//! Shared by the series and the series/parallel forward plants.

use super::battery::{ImpedanceBattery, Ledger as BatteryLedger, NimhEcm, StepResult};
use super::conventional::visit_bool;
use crate::vehicle::Vehicle;
use crate::Clampf;

/// What the bus can give or take at a sub-step's start.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BusLimits {
    /// Battery terminal power bounds \[W\] (charging positive).
    pub p_b_lo: f64,
    pub p_b_hi: f64,
    /// Loads \[W\].
    pub p_l: f64,
}

/// A step's battery sums \[J\].
#[derive(Clone, Copy, Debug, Default)]
pub struct Sums {
    /// Terminal energy.
    pub e_b: f64,
    /// Chemical energy stored.
    pub e_chem: f64,
    /// Loads short.
    pub e_short: f64,
    /// Whether a battery step was held within a limit.
    pub clamped: bool,
}

/// The bus: the NiMH pack, the loads, and their energies since the start.
#[derive(Clone, Debug)]
pub struct NimhBus {
    pub battery: NimhEcm,
    /// Whether `P_L_set` sets the loads.
    pub flexible_loads: bool,
    /// The battery's energies since the start.
    pub battery_ledger: BatteryLedger,
    /// Loads supplied and short since the start \[J\].
    pub e_loads: f64,
    pub e_unmet_load: f64,
    /// What the battery could not take \[J\]: dumped.
    pub e_dumped: f64,
    /// What the battery could not give beyond the loads \[J\] (traction in
    /// a sub-step past the limits of its start).
    pub e_bus_deficit: f64,
    /// Terminal voltage \[V\] and current \[A\] of the last battery step.
    pub u_b: f64,
    pub i_b: f64,
}

impl NimhBus {
    /// The pack of `vehicle`'s battery (`NimhEcm::for_battery`) at rest at
    /// `vehicle.soe_0`, fixed loads.
    pub fn new(vehicle: &Vehicle) -> Self {
        let mut battery = NimhEcm::for_battery(&vehicle.battery);
        battery.set_rest_at_soe(vehicle.soe_0);
        NimhBus {
            battery,
            flexible_loads: false,
            battery_ledger: BatteryLedger::default(),
            e_loads: 0.0,
            e_unmet_load: 0.0,
            e_dumped: 0.0,
            e_bus_deficit: 0.0,
            u_b: 0.0,
            i_b: 0.0,
        }
    }

    /// The loads of `vehicle` for setpoint `p_l_set` \[W\], and whether it
    /// was clamped.
    pub fn loads(&self, vehicle: &Vehicle, p_l_set: f64) -> (f64, bool) {
        let l = &vehicle.loads;
        if !self.flexible_loads {
            return (l.p_l, false);
        }
        let p = if p_l_set.is_finite() { p_l_set } else { l.p_l };
        let q = p.clampf(l.p_l_min, l.p_l_max);
        (q, q != p_l_set)
    }

    /// The battery's terminal power bounds for a step of `dt` \[s\] from
    /// now \[W\]: the circuit's limits (current, voltage) at this instant,
    /// the class' power limits, and the mean power of the constant current
    /// that reaches the class' SOE window's edge at the step's end
    /// (`window`: the window's SOCs, [`NimhBus::soc_window`]).
    pub fn bounds(&self, vehicle: &Vehicle, dt: f64, window: (f64, f64)) -> (f64, f64) {
        let b = &vehicle.battery;
        let bat = &self.battery;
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
            .min(b.p_b_max)
            .min(p_at(i_hi))
            .max(0.0);
        let lo = bat
            .current_for_power(-1e9)
            .p_b_met
            .max(b.p_b_min)
            .max(p_at(i_lo))
            .min(0.0);
        (lo, hi)
    }

    /// The SOCs at `vehicle`'s `soe_min` and `soe_max` \[-\].
    pub fn soc_window(&self, vehicle: &Vehicle) -> (f64, f64) {
        let b = &vehicle.battery;
        (
            self.battery.soc_of_soe(b.soe_min),
            self.battery.soc_of_soe(b.soe_max),
        )
    }

    /// A battery step of `dt` \[s\] at mean terminal power `p_b` \[W\]:
    /// what [`ImpedanceBattery::step`] gives, with the constant current found
    /// by Newton's method on the step's terminal energy (a few steps of the
    /// circuit instead of bisections of eighty) and the step taken at it
    /// where it keeps every limit (current, voltage at both ends, SOC);
    /// where Newton does not converge or a limit would bind, `step` itself.
    pub fn battery_step(&mut self, p_b: f64, dt: f64) -> StepResult {
        let bat = &self.battery;
        let x = bat.state();
        let target = p_b * dt;
        let e = |i: f64| bat.advance(&x, i, dt).1.e_term - target;
        let tol = 1e-13 * target.abs().max(1.0);
        // First guess: the root of `(U(x, 0) + R0·i)·i = P_b` (the
        // polarisation held), within a Newton step or two of the step's.
        let (u0, r0) = (bat.u(&x, 0.0).max(1.0), bat.r0(x[0], p_b));
        let disc = u0 * u0 + 4.0 * r0 * p_b;
        let mut i = if r0 > 0.0 && disc > 0.0 {
            2.0 * p_b / (u0 + disc.sqrt())
        } else {
            p_b / u0
        };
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
            // The difference towards zero current stays on the step's side
            // of the resistance tables' switch at 0.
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
                self.battery.set_state(x1);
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
        self.battery.step(p_b, dt)
    }

    /// One battery step of `dt` at the bus' mean power `p_bus` \[W\] (the
    /// machines' electric sum) with loads `bus.p_l` \[W\], within the bounds
    /// `bus` of its start.
    pub fn take(&mut self, p_bus: f64, bus: &BusLimits, dt: f64, s: &mut Sums) {
        let p_l = bus.p_l;
        let want = p_bus - p_l;
        let p_b = want.clampf(bus.p_b_lo, bus.p_b_hi);
        let r = self.battery_step(p_b, dt);
        (self.u_b, self.i_b) = (r.u_end, r.i);
        self.battery_ledger = self.battery_ledger.add(&r.ledger);
        s.e_b += r.ledger.e_term;
        s.e_chem += r.ledger.de_chem;
        let unmet = (want - r.p_b_met) * dt;
        if unmet > 0.0 {
            self.e_dumped += unmet;
        } else {
            let short = (-unmet).min(p_l * dt);
            s.e_short += short;
            self.e_unmet_load += short;
            self.e_bus_deficit += -unmet - short;
        }
        self.e_loads += p_l * dt - (-unmet).clampf(0.0, p_l * dt);
        s.clamped |= r.clamp.is_some() || p_b != want;
    }

    /// The bus' balance \[J\] for the machines' net electric output
    /// `e_machines` \[J\] since the start: that less the loads, the battery's
    /// terminal energy and what was dumped, plus the deficit; and the
    /// battery's own balance. 0 up to rounding.
    pub fn residual(&self, e_machines: f64) -> f64 {
        let b = &self.battery_ledger;
        e_machines - self.e_loads - b.e_term - self.e_dumped + self.e_bus_deficit + b.residual()
    }

    /// Visits every state of the bus in one order.
    pub fn visit_state(&mut self, f: &mut dyn FnMut(&mut f64)) {
        let mut x = self.battery.state();
        for v in x.iter_mut() {
            f(v);
        }
        self.battery.set_state_unchecked(x);
        let b = &mut self.battery_ledger;
        for v in [
            &mut b.e_term,
            &mut b.de_chem,
            &mut b.coulombic,
            &mut b.ohmic,
            &mut b.polarisation,
            &mut b.de_cap,
            &mut self.e_loads,
            &mut self.e_unmet_load,
            &mut self.e_dumped,
            &mut self.e_bus_deficit,
            &mut self.u_b,
            &mut self.i_b,
        ] {
            f(v);
        }
        visit_bool(&mut self.flexible_loads, f);
    }
}
