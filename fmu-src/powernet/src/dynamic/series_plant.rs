//! The series HEV as a forward plant behind the controllers' signals: the
//! drive train of [`super::series`], the NiMH pack of
//! [`super::battery::nimh_ecm`] sized for the class' battery, and the loads
//! on the bus between them.
//!
//! * The setpoints are the quasi-static plant's (`plant/series.rs`):
//!   `engine_on`, `P_em1` the set's mechanical power `P_mg` (within `[0,
//!   min(P_mg,max, P_max)]`, and at the step's start within what the battery
//!   can take with the loads), `P_em2` MG2's largest recovery in braking
//!   (within `[0, P_em,max]`), `P_L_set` the loads when they are flexible.
//!   Each setpoint held within a limit counts once per step.
//! * The measurements at `t` for `[t, t + h]` are the driver's, as for the
//!   conventional plant: `P_d` of (2.6) that closes the gap to the reference
//!   at `t + h`, `ω_d` MG2's speed at the mean speed.
//! * The bus: `P_b = P_e,gen − P_e,mg2 − P_L`. By default the battery
//!   takes each sub-step's mean `P_b` in one exact step ([`Settle::SubStep`]):
//!   its current follows MG2's traction and its limits bound MG2's torque
//!   at each sub-step; [`Settle::Step`] takes the step's mean in one battery
//!   step with the limits of the step's start. What the battery cannot give
//!   the loads go without (`e_unmet_load`), and what is left of that
//!   `e_bus_deficit`; what it cannot take is dumped (`e_dumped`).

use super::battery::ImpedanceBattery;
use super::chassis::{idx, Chassis, ChassisParams};
use super::driver::{Driver, DriverParams};
use super::nimh_bus::{NimhBus, Sums};
use super::plant::{step_demand, ForwardStep, H_SUB};
use super::series::{
    BusLimits, GensetCommand, SeriesDynamic, SeriesLedger, SeriesParams, TAU_E, W_E,
};
use crate::engine::{ELine, EngineMap};
use crate::plant::Setpoints;
use crate::vehicle::Vehicle;
use crate::Clampf;

/// How the battery is integrated over a communication step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Settle {
    /// Per sub-step, at the sub-step's mean power.
    SubStep,
    /// Once per step, at the step's mean power.
    Step,
}

/// The series HEV's forward plant.
#[derive(Clone, Debug)]
pub struct ForwardSeries {
    pub vehicle: Vehicle,
    pub car: SeriesDynamic,
    /// The NiMH pack and the loads on the bus.
    pub bus: NimhBus,
    /// How the battery is integrated.
    pub settle: Settle,
    /// Nominal sub-step of the drive train \[s\] ([`H_SUB`]).
    pub h_sub: f64,
    /// Setpoints held within a limit so far.
    pub clamp_count: u64,
    /// Distance driven \[m\].
    pub distance: f64,
    /// Mean acceleration of the last step \[m/s²\].
    pub a: f64,
}

impl ForwardSeries {
    /// The plant of `vehicle` (a series HEV) at rest, its battery at
    /// `vehicle.soe_0`; `map` is its engine map.
    pub fn new(vehicle: Vehicle, map: EngineMap) -> Result<Self, String> {
        Self::with_params(
            vehicle,
            map,
            ChassisParams::default(),
            SeriesParams::default(),
            DriverParams::default(),
        )
    }

    /// [`ForwardSeries::new`] with the dynamics' parameters (unchecked:
    /// [`super::params::SeriesDynamics::build`] checks them first).
    pub fn with_params(
        vehicle: Vehicle,
        map: EngineMap,
        cp: ChassisParams,
        p: SeriesParams,
        driver: DriverParams,
    ) -> Result<Self, String> {
        vehicle.validate()?;
        let generator = vehicle
            .generator
            .clone()
            .ok_or("the series HEV needs a generator")?;
        let mg2 = vehicle.machine2.clone().ok_or("the series HEV needs MG2")?;
        let chassis = Chassis {
            dt: vehicle.drivetrain.clone(),
            p: cp,
        };
        let driver = Driver::new(driver, SeriesDynamic::m_eq(&chassis, &p));
        let eline = ELine::new(&map, 50.0);
        let car = SeriesDynamic::new(
            chassis,
            map,
            eline,
            generator,
            mg2,
            vehicle.regen_fraction,
            p,
            driver,
        );
        Ok(ForwardSeries {
            bus: NimhBus::new(&vehicle),
            vehicle,
            car,
            settle: Settle::SubStep,
            h_sub: H_SUB,
            clamp_count: 0,
            distance: 0.0,
            a: 0.0,
        })
    }

    /// The drive train's ledger.
    pub fn ledger(&self) -> &SeriesLedger {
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

    /// Simulates `[t, t + h]` with the setpoints held; `reference(t)` gives
    /// `(v_ref, α, _)` (the gear is ignored: one ratio).
    pub fn step(
        &mut self,
        h: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        sp: &Setpoints,
    ) -> ForwardStep {
        let (p_l, mut clamped) = self.bus.loads(&self.vehicle, sp.p_l);
        // The battery's bounds over the whole step: the room for the set's
        // power (and, per step, the bus' bounds).
        let window = self.bus.soc_window(&self.vehicle);
        let (lo, hi) = self.bus.bounds(&self.vehicle, h, window);
        let car = &self.car;
        let p_mg = if sp.engine_on {
            let top = car.generator.p_max.min(car.eline.p_max());
            let want = if sp.p_em1.is_finite() { sp.p_em1 } else { 0.0 };
            // What the battery can take with the loads, MG2 idle.
            let room = car.generator.p_mg_of_p_g((hi + p_l).max(0.0));
            let p = want.clampf(0.0, top.min(room));
            clamped |= p != sp.p_em1;
            p
        } else {
            clamped |= sp.p_em1.is_nan() || sp.p_em1.abs() > 1.0;
            0.0
        };
        let want2 = if sp.p_em2.is_finite() { sp.p_em2 } else { 0.0 };
        let p_em2 = want2.clampf(0.0, car.mg2.p_em_max);
        clamped |= p_em2 != sp.p_em2;
        let cmd = GensetCommand {
            engine_on: sp.engine_on,
            p_mg,
            p_em2,
        };
        let l0 = self.car.ledger;
        let deficit_0 = self.bus.e_bus_deficit;
        let v0 = self.car.x[idx::V];
        let end = self.car.t + h;
        let mut sums = Sums::default();
        let mut bus = BusLimits {
            p_b_lo: lo,
            p_b_hi: hi,
            p_l,
        };
        let mut e_bus = 0.0;
        self.car.mg2_limited = false;
        while self.car.t < end - 1e-9 * h {
            let next = self.car.next_time(end, self.h_sub);
            let dt = next - self.car.t;
            if self.settle == Settle::SubStep {
                (bus.p_b_lo, bus.p_b_hi) = self.bus.bounds(&self.vehicle, dt, window);
            }
            let s = self.car.sub_step(dt, reference, &cmd, &bus);
            self.car.t = next;
            let p_bus = (s.e_gen - s.e_mg2) / dt;
            if self.settle == Settle::SubStep {
                self.bus.take(p_bus, &bus, dt, &mut sums);
            } else {
                e_bus += p_bus * dt;
            }
        }
        self.car.t = end;
        if self.settle == Settle::Step {
            self.bus.take(e_bus / h, &bus, h, &mut sums);
        }
        clamped |= sums.clamped;
        if clamped {
            self.clamp_count += 1;
        }
        let v1 = self.car.x[idx::V];
        self.distance += 0.5 * (v0 + v1) * h;
        self.a = (v1 - v0) / h;
        let l1 = self.car.ledger;
        let short = sums.e_short / h;
        ForwardStep {
            fuel_rate: (l1.m_fuel - l0.m_fuel) / h,
            p_m: (l1.w_e - l0.w_e) / h,
            tau_m: self.car.x[TAU_E],
            omega_m: self.car.x[W_E],
            p_g: (l1.w_gen - l0.w_gen) / h,
            p_e: (l1.e_gen_out - l0.e_gen_out) / h,
            p_b: sums.e_b / h,
            p_s: sums.e_chem / h,
            p_brake: (l1.e_brake - l0.e_brake) / h,
            p_l: p_l - short,
            p_unmet_load: short,
            clamped,
            p_em2: -(l1.w_mg2 - l0.w_mg2) / h,
            p_e2: -(l1.e_mg2_in - l0.e_mg2_in) / h,
            p_unmet: (self.bus.e_bus_deficit - deficit_0) / h,
        }
    }

    /// The driver's demand for the coming step `[t, t + h]`: `(P_d, ω_d)`
    /// \[W, rad/s\], `ω_d` MG2's speed at the mean speed.
    pub fn demand(&self, h: f64, v_ref: (f64, f64), alpha: f64) -> (f64, f64) {
        let dt = &self.vehicle.drivetrain;
        let (p_d, v_mean) = step_demand(dt, self.car.x[idx::V], h, v_ref, alpha);
        (p_d, dt.omega(v_mean, dt.gear_ratio(1).unwrap_or(1.0)))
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

    /// The whole plant's energy balance \[J\]: the drive train's, the
    /// machines' (input less output less loss), the bus's (machines' sum
    /// less loads, the battery's terminal energy, what was dumped, plus the
    /// deficit) and the battery's own; 0 up to rounding.
    pub fn residual(&self) -> f64 {
        let l = &self.car.ledger;
        let machines =
            (l.w_gen - l.e_gen_out - l.e_gen_loss) + (l.e_mg2_in - l.w_mg2 - l.e_mg2_loss);
        self.car.residual() + machines + self.bus.residual(l.e_gen_out - l.e_mg2_in)
    }

    /// [`ForwardSeries::residual`] relative to the fuel's energy.
    pub fn relative_residual(&self) -> f64 {
        self.residual() / self.car.ledger.e_fuel.max(1.0)
    }
}
