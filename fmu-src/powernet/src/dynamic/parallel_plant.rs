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

use super::battery::{ImpedanceBattery, Ledger as BatteryLedger, NimhEcm};
use super::chassis::{idx, Chassis, ChassisParams};
use super::conventional::{visit_bool, ConventionalDynamic, DynLedger, PowertrainParams};
use super::conventional::{TAU_E, W_E};
use super::driver::{Driver, DriverParams};
use super::hev_bus::{self, Settled};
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
    pub battery: NimhEcm,
    /// Nominal sub-step of the drive train \[s\] ([`H_SUB`]).
    pub h_sub: f64,
    /// Whether `P_L_set` sets the loads.
    pub flexible_loads: bool,
    /// The battery's energies since the start.
    pub battery_ledger: BatteryLedger,
    /// Loads supplied and short since the start \[J\].
    pub e_loads: f64,
    pub e_unmet_load: f64,
    /// What the battery could not take \[J\]: dumped.
    pub e_dumped: f64,
    /// What the battery could not give beyond the loads \[J\].
    pub e_bus_deficit: f64,
    /// Steps with a setpoint held within a limit so far.
    pub clamp_count: u64,
    /// Distance driven \[m\].
    pub distance: f64,
    /// Mean acceleration of the last step \[m/s²\].
    pub a: f64,
    /// Terminal voltage \[V\] and current \[A\] of the last battery step.
    pub u_b: f64,
    pub i_b: f64,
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
        )
    }

    /// [`ForwardParallel::new`] with the dynamics' parameters.
    pub fn with_params(
        vehicle: Vehicle,
        map: EngineMap,
        cp: ChassisParams,
        pp: PowertrainParams,
        ip: IsgParams,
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
        let driver = Driver::new(DriverParams::default(), chassis.m_eq());
        let isg = Isg {
            machine,
            p: ip,
            regen_fraction: vehicle.regen_fraction,
        };
        let car = ConventionalDynamic::new(chassis, map, pp, driver).with_isg(isg);
        let mut battery = NimhEcm::for_battery(&vehicle.battery);
        battery.set_rest_at_soe(vehicle.soe_0);
        Ok(ForwardParallel {
            vehicle,
            car,
            battery,
            h_sub: H_SUB,
            flexible_loads: false,
            battery_ledger: BatteryLedger::default(),
            e_loads: 0.0,
            e_unmet_load: 0.0,
            e_dumped: 0.0,
            e_bus_deficit: 0.0,
            clamp_count: 0,
            distance: 0.0,
            a: 0.0,
            u_b: 0.0,
            i_b: 0.0,
        })
    }

    /// The drive train's ledger.
    pub fn ledger(&self) -> &DynLedger {
        &self.car.ledger
    }

    /// State of energy (the battery's) \[-\].
    pub fn soe(&self) -> f64 {
        self.battery.soe()
    }

    /// The battery's state of charge \[-\].
    pub fn soc(&self) -> f64 {
        self.battery.state()[0]
    }

    fn isg(&self) -> &Isg {
        self.car.isg.as_ref().expect("built with an ISG")
    }

    /// Books a battery step's energies.
    fn book(&mut self, s: &Settled) {
        (self.u_b, self.i_b) = (s.r.u_end, s.r.i);
        self.battery_ledger = self.battery_ledger.add(&s.r.ledger);
        self.e_loads += s.e_loads;
        self.e_unmet_load += s.e_short;
        self.e_dumped += s.e_dumped;
        self.e_bus_deficit += s.e_deficit;
    }

    /// Simulates `[t, t + h]` with the setpoints held; `reference(t)` gives
    /// `(v_ref, α, gear_ref)`.
    pub fn step(
        &mut self,
        h: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        sp: &Setpoints,
    ) -> ForwardStep {
        let (p_l, mut clamped) = hev_bus::loads(&self.vehicle.loads, self.flexible_loads, sp.p_l);
        // No second machine.
        clamped |= sp.p_em2.is_nan() || sp.p_em2.abs() > 1.0;
        let class = self.vehicle.battery.clone();
        let window = hev_bus::soc_window(&self.battery, &class);
        let (lo, hi) = hev_bus::bounds(&self.battery, &class, h, window);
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
        let (mut e_b, mut e_chem, mut e_short) = (0.0, 0.0, 0.0);
        self.car.isg_limited = false;
        if h > 0.0 && h.is_finite() && self.car.t.is_finite() {
            let end = self.car.t + h;
            loop {
                let (next, last) = self.car.next_time(end, self.h_sub);
                let dt = next - self.car.t;
                let b = hev_bus::bounds(&self.battery, &class, dt, window);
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
                let s = hev_bus::take(&mut self.battery, e / dt, p_l, b, dt);
                self.book(&s);
                e_b += s.r.ledger.e_term;
                e_chem += s.r.ledger.de_chem;
                e_short += s.e_short;
                clamped |= s.clamped;
                if last {
                    break;
                }
            }
        } else {
            ok = false;
        }
        clamped |= self.car.isg_limited || !ok;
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
        let short = e_short / hh;
        ForwardStep {
            fuel_rate: (l1.m_fuel - l0.m_fuel) / hh,
            p_m: (l1.w_e - l0.w_e) / hh,
            tau_m: self.car.x[TAU_E],
            omega_m: self.car.x[W_E],
            p_g: (l1.w_isg - l0.w_isg) / hh,
            p_e: (l1.e_isg_out - l0.e_isg_out) / hh,
            p_b: e_b / hh,
            p_s: e_chem / hh,
            p_brake: (l1.e_brake - l0.e_brake) / hh,
            p_l: p_l - short,
            p_unmet_load: short,
            clamped,
            ..ForwardStep::default()
        }
    }

    /// The driver's demand for the coming step `[t, t + h]`: `(P_d, ω_d,
    /// gear)` \[W, rad/s, -\], as [`super::plant::ForwardConventional::demand`].
    pub fn demand(&self, h: f64, v_ref_end: f64, alpha: f64, gear_ref: i32) -> (f64, f64, i32) {
        gear_demand(&self.car, h, v_ref_end, alpha, gear_ref)
    }

    /// Visits every state of the plant in one order: what an FMU state
    /// saves and restores (the parameters rebuild the rest).
    pub fn visit_state(&mut self, f: &mut dyn FnMut(&mut f64)) {
        self.car.visit_state(f);
        let mut x = self.battery.state();
        for v in x.iter_mut() {
            f(v);
        }
        self.battery.set_state_unchecked(x);
        hev_bus::visit_ledger(&mut self.battery_ledger, f);
        let mut clamps = self.clamp_count as f64;
        for v in [
            &mut self.e_loads,
            &mut self.e_unmet_load,
            &mut self.e_dumped,
            &mut self.e_bus_deficit,
            &mut clamps,
            &mut self.distance,
            &mut self.a,
            &mut self.u_b,
            &mut self.i_b,
        ] {
            f(v);
        }
        self.clamp_count = if clamps.is_finite() && clamps >= 0.0 {
            clamps as u64
        } else {
            0
        };
        visit_bool(&mut self.flexible_loads, f);
    }

    /// The whole plant's energy balance \[J\]: the drive train's (engine
    /// work less the ISG's input, the stored energy's change and every
    /// loss), the ISG's (input = output + loss), the bus's (ISG output less
    /// loads, the battery's terminal energy, what was dumped, plus the
    /// deficit) and the battery's own; 0 up to rounding.
    pub fn residual(&self) -> f64 {
        let l = &self.car.ledger;
        let b = &self.battery_ledger;
        let machine = l.w_isg - l.e_isg_out - l.e_isg_loss;
        let bus = l.e_isg_out - self.e_loads - b.e_term - self.e_dumped + self.e_bus_deficit;
        self.car.residual() + machine + bus + b.residual()
    }

    /// [`ForwardParallel::residual`] relative to the fuel's energy.
    pub fn relative_residual(&self) -> f64 {
        self.residual() / self.car.ledger.e_fuel.max(1.0)
    }
}
