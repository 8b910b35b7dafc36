//! The parallel HEV as a forward plant behind the controllers' signals:
//! the conventional drive train of [`super::conventional`] with the ISG of
//! [`super::parallel`] on its crank, the NiMH pack of
//! [`super::battery::nimh_ecm`] sized for the class' battery, and the loads
//! on the bus between them.
//!
//! * The setpoints are the quasi-static plant's (`plant/parallel.rs`):
//!   `engine_on`; `P_em1` the ISG's mechanical power (generator-positive),
//!   with the engine on within `[P_em,min, P_em,max]` and what the battery
//!   can take or give over the step with the loads, with the engine off
//!   the ISG's largest recovery in braking within `[0, P_em,max]`; `P_em2`
//!   must be 0 (no second machine); `P_L_set` the loads when they are
//!   flexible. Each step with a setpoint held within a limit, the ISG's
//!   torque held within its limits or a battery step at its bounds counts
//!   once in `clamp_count`.
//! * The measurements are the conventional plant's: `P_d` of (2.6) that
//!   closes the gap to the reference at `t + h`, `ω_d` the crank's speed at
//!   the mean speed in the step's gear, and the gear.
//! * The bus: `P_b = P_e,isg − P_L` (3.40); the battery takes each
//!   sub-step's mean in one exact step, with its bounds at that sub-step
//!   bounding the ISG's torque. What it cannot give the loads go without
//!   (`e_unmet_load`), and what is left of that `e_bus_deficit`; what it
//!   cannot take is dumped (`e_dumped`).

use super::battery::ImpedanceBattery;
use super::chassis::{idx, Chassis, ChassisParams};
use super::conventional::{ConventionalDynamic, DynLedger, PowertrainParams};
use super::conventional::{TAU_E, W_E};
use super::driver::{Driver, DriverParams};
use super::nimh_bus::{BusLimits, NimhBus, Sums};
use super::parallel::{Isg, IsgCommand, IsgParams};
use super::plant::{gear_demand, ForwardStep, H_SUB};
use crate::engine::EngineMap;
use crate::plant::Setpoints;
use crate::vehicle::Vehicle;
use crate::Clampf;

/// The parallel HEV's forward plant.
#[derive(Clone, Debug)]
pub struct ForwardParallel {
    pub vehicle: Vehicle,
    pub car: ConventionalDynamic,
    /// The bus with the NiMH pack and the loads.
    pub bus: NimhBus,
    /// Nominal sub-step of the drive train \[s\] ([`H_SUB`]).
    pub h_sub: f64,
    /// Steps with a setpoint held within a limit so far.
    pub clamp_count: u64,
    /// Distance driven \[m\].
    pub distance: f64,
    /// Mean acceleration of the last step \[m/s²\].
    pub a: f64,
}

impl ForwardParallel {
    /// The plant of `vehicle` (a parallel HEV) at rest with the engine
    /// idling, its battery at `vehicle.soe_0`; `map` is its engine map.
    pub fn new(vehicle: Vehicle, map: EngineMap) -> Result<Self, String> {
        Self::with_params(
            vehicle,
            map,
            ChassisParams::default(),
            PowertrainParams::default(),
            IsgParams::default(),
            DriverParams::default(),
        )
    }

    /// [`ForwardParallel::new`] with the dynamics' parameters (unchecked:
    /// [`super::params::ParallelDynamics::build`] checks them first).
    pub fn with_params(
        vehicle: Vehicle,
        map: EngineMap,
        cp: ChassisParams,
        pp: PowertrainParams,
        ip: IsgParams,
        driver: DriverParams,
    ) -> Result<Self, String> {
        vehicle.validate()?;
        let machine = vehicle
            .machine1
            .clone()
            .ok_or("the parallel HEV needs an ISG")?;
        let chassis = Chassis {
            dt: vehicle.drivetrain.clone(),
            p: cp,
        };
        let driver = Driver::new(driver, chassis.m_eq());
        let isg = Isg {
            machine,
            p: ip,
            regen_fraction: vehicle.regen_fraction,
        };
        let car = ConventionalDynamic::new(chassis, map, pp, driver).with_isg(isg);
        let bus = NimhBus::new(&vehicle);
        Ok(ForwardParallel {
            vehicle,
            car,
            bus,
            h_sub: H_SUB,
            clamp_count: 0,
            distance: 0.0,
            a: 0.0,
        })
    }

    /// The drive train's ledger.
    pub fn ledger(&self) -> &DynLedger {
        &self.car.ledger
    }

    /// State of energy (the battery's) \[-\].
    pub fn soe(&self) -> f64 {
        self.bus.battery.soe()
    }

    /// The battery's state of charge \[-\].
    pub fn soc(&self) -> f64 {
        self.bus.battery.state()[0]
    }

    fn isg(&self) -> &Isg {
        self.car.isg.as_ref().expect("built with an ISG")
    }

    /// Simulates `[t, t + h]` with the setpoints held; `reference(t)` gives
    /// `(v_ref, α, gear_ref)`.
    pub fn step(
        &mut self,
        h: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        sp: &Setpoints,
    ) -> ForwardStep {
        let (p_l, mut clamped) = self.bus.loads(&self.vehicle, sp.p_l);
        // No second machine.
        clamped |= sp.p_em2.is_nan() || sp.p_em2.abs() > 1.0;
        let window = self.bus.soc_window(&self.vehicle);
        let (lo, hi) = self.bus.bounds(&self.vehicle, h, window);
        let isg = self.isg();
        let want = if sp.p_em1.is_finite() { sp.p_em1 } else { 0.0 };
        let p_em1 = if sp.engine_on {
            let (p_lo, p_hi) = isg.power_range(lo + p_l, hi + p_l);
            want.clampf(p_lo, p_hi)
        } else {
            want.clampf(0.0, isg.machine.p_em_max)
        };
        clamped |= p_em1 != sp.p_em1;
        let mut ok = true;
        let l0 = self.car.ledger;
        let v0 = self.car.x[idx::V];
        let mut sums = Sums::default();
        self.car.isg_limited = false;
        if h > 0.0 && h.is_finite() && self.car.t.is_finite() {
            let end = self.car.t + h;
            loop {
                let (next, last) = self.car.next_time(end, self.h_sub);
                let dt = next - self.car.t;
                let b = self.bus.bounds(&self.vehicle, dt, window);
                let cmd = IsgCommand {
                    engine_on: sp.engine_on,
                    p_em1,
                    p_e_lo: b.0 + p_l,
                    p_e_hi: b.1 + p_l,
                };
                let e = self
                    .car
                    .sub_step(dt, reference, &|_| (0.0, 0.0), Some(&cmd));
                self.car.t = next;
                let limits = BusLimits {
                    p_b_lo: b.0,
                    p_b_hi: b.1,
                    p_l,
                };
                self.bus.take(e / dt, &limits, dt, &mut sums);
                if last {
                    break;
                }
            }
        } else {
            ok = false;
        }
        clamped |= sums.clamped || self.car.isg_limited || !ok;
        if clamped {
            self.clamp_count += 1;
        }
        let hh = if ok { h } else { 1.0 };
        let v1 = self.car.x[idx::V];
        if ok {
            self.distance += 0.5 * (v0 + v1) * h;
            self.a = (v1 - v0) / h;
        }
        let l1 = self.car.ledger;
        let short = sums.e_short / hh;
        ForwardStep {
            fuel_rate: (l1.m_fuel - l0.m_fuel) / hh,
            p_m: (l1.w_e - l0.w_e) / hh,
            tau_m: self.car.x[TAU_E],
            omega_m: self.car.x[W_E],
            p_g: (l1.w_isg - l0.w_isg) / hh,
            p_e: (l1.e_isg_out - l0.e_isg_out) / hh,
            p_b: sums.e_b / hh,
            p_s: sums.e_chem / hh,
            p_brake: (l1.e_brake - l0.e_brake) / hh,
            p_l: p_l - short,
            p_unmet_load: short,
            clamped,
            ..ForwardStep::default()
        }
    }

    /// The driver's demand for the coming step `[t, t + h]`: `(P_d, ω_d,
    /// gear)` \[W, rad/s, -\], as [`super::plant::ForwardConventional::demand`].
    pub fn demand(&self, h: f64, v_ref: (f64, f64), alpha: f64, gear_ref: i32) -> (f64, f64, i32) {
        gear_demand(&self.car, h, v_ref, alpha, gear_ref)
    }

    /// Visits every state of the plant in one order: what an FMU state
    /// saves and restores (the parameters rebuild the rest).
    pub fn visit_state(&mut self, f: &mut dyn FnMut(&mut f64)) {
        self.car.visit_state(f);
        self.bus.visit_state(f);
        let mut clamps = self.clamp_count as f64;
        for v in [&mut clamps, &mut self.distance, &mut self.a] {
            f(v);
        }
        self.clamp_count = if clamps.is_finite() && clamps >= 0.0 {
            clamps as u64
        } else {
            0
        };
    }

    /// The whole plant's energy balance \[J\]: the drive train's (engine
    /// work less the ISG's input, the stored energy's change and every
    /// loss), the ISG's (input = output + loss), the bus's (ISG output less
    /// loads, the battery's terminal energy, what was dumped, plus the
    /// deficit) and the battery's own; 0 up to rounding.
    pub fn residual(&self) -> f64 {
        let l = &self.car.ledger;
        let machine = l.w_isg - l.e_isg_out - l.e_isg_loss;
        self.car.residual() + machine + self.bus.residual(l.e_isg_out)
    }

    /// [`ForwardParallel::residual`] relative to the fuel's energy.
    pub fn relative_residual(&self) -> f64 {
        self.residual() / self.car.ledger.e_fuel.max(1.0)
    }
}
