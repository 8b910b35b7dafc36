//! The series/parallel (power-split) HEV as a forward plant behind the
//! controllers' signals: the drive train of [`super::power_split`], the
//! NiMH pack of [`super::battery::nimh_ecm`] sized for the class' battery
//! and the loads, on the bus of [`super::nimh_bus`].
//!
//! * The setpoints are the quasi-static plant's (`plant/power_split.rs`):
//!   `engine_on`, `P_em1` MG1's and `P_em2` MG2's mechanical power
//!   (generator-positive, each within its machine's limits), `P_L_set`
//!   the loads when they are flexible. At the step's start they give the
//!   engine's operating point of Table 3.1 for the step's demand at the
//!   ring (the powertrain's share `P_pt` of `P_d`, at the ring speed of the
//!   mean speed): `τ_s = (P_pt + P_em2)/(Z ω_r)`, `τ_op = (Z + 1) τ_s`,
//!   `ω_op` from `ω_s = P_em1/τ_s`, within the engine's and MG1's limits
//!   (`crate::plant::power_split`'s rule, shared). At a standstill the
//!   engine idles. `max(P_em2, 0)` is the ring's largest recovery in
//!   braking. Each step with a setpoint held within a limit, or a battery
//!   step at a limit, counts once in `clamp_count`.
//! * The measurements are the driver's, as for the series plant: `P_d`
//!   that closes the gap to the reference at `t + h`, `ω_d` the ring speed
//!   at the mean speed.
//! * The bus: `P_b = P_e1 + P_e2 − P_L`, each sub-step's mean in one exact
//!   battery step. The battery's bounds over the whole step, from its
//!   start (the circuit's limits and the SOE window's edge at the step's
//!   end), bound MG2 at every sub-step; each battery step keeps the
//!   circuit's own limits, and one held at a limit counts as a clamp.

use super::battery::ImpedanceBattery;
use super::chassis::{idx, Chassis, ChassisParams};
use super::driver::{Driver, DriverParams};
use super::nimh_bus::{BusLimits, NimhBus, Sums};
use super::plant::{step_demand, ForwardStep, H_SUB};
use super::power_split::{
    PowerSplitCommand, PowerSplitDynamic, PowerSplitLedger, PowerSplitParams, TAU_E, W_E,
};
use super::series::next_time;
use crate::engine::EngineMap;
use crate::numeric::SMALL;
use crate::plant::{engine_operating_point, Setpoints};
use crate::vehicle::Vehicle;
use crate::Clampf;

/// The power-split HEV's forward plant.
#[derive(Clone, Debug)]
pub struct ForwardPowerSplit {
    pub vehicle: Vehicle,
    pub car: PowerSplitDynamic,
    /// The NiMH pack and the loads on the bus.
    pub bus: NimhBus,
    /// Nominal sub-step of the drive train \[s\] ([`H_SUB`]).
    pub h_sub: f64,
    /// Steps with a setpoint held within a limit so far.
    pub clamp_count: u64,
    /// Steps in which MG2's traction was held within a limit so far.
    pub mg2_limited_count: u64,
    /// The engine's operating point of the last step \[N·m, rad/s\].
    pub tau_op: f64,
    pub omega_op: f64,
    /// Distance driven \[m\].
    pub distance: f64,
    /// Mean acceleration of the last step \[m/s²\].
    pub a: f64,
}

impl ForwardPowerSplit {
    /// The plant of `vehicle` (a power-split HEV) at rest, its battery at
    /// `vehicle.soe_0`; `map` is its engine map.
    pub fn new(vehicle: Vehicle, map: EngineMap) -> Result<Self, String> {
        Self::with_params(
            vehicle,
            map,
            ChassisParams::default(),
            PowerSplitParams::default(),
            DriverParams::default(),
        )
    }

    /// [`ForwardPowerSplit::new`] with the dynamics' parameters (unchecked:
    /// [`super::params::PowerSplitDynamics::build`] checks them first).
    pub fn with_params(
        vehicle: Vehicle,
        map: EngineMap,
        cp: ChassisParams,
        p: PowerSplitParams,
        driver: DriverParams,
    ) -> Result<Self, String> {
        vehicle.validate()?;
        let need = |what: &str| format!("the power-split HEV needs {what}");
        let mg1 = vehicle.machine1.clone().ok_or_else(|| need("MG1"))?;
        let mg2 = vehicle.machine2.clone().ok_or_else(|| need("MG2"))?;
        let pg = vehicle
            .planetary
            .clone()
            .ok_or_else(|| need("a planetary set"))?;
        let chassis = Chassis {
            dt: vehicle.drivetrain.clone(),
            p: cp,
        };
        let m_eq = PowerSplitDynamic::m_eq(&chassis, pg.z, &p);
        let driver = Driver::new(driver, m_eq);
        let car = PowerSplitDynamic::new(
            chassis,
            map,
            pg,
            mg1,
            mg2,
            vehicle.regen_fraction,
            p,
            driver,
        );
        Ok(ForwardPowerSplit {
            bus: NimhBus::new(&vehicle),
            vehicle,
            car,
            h_sub: H_SUB,
            clamp_count: 0,
            mg2_limited_count: 0,
            tau_op: 0.0,
            omega_op: 0.0,
            distance: 0.0,
            a: 0.0,
        })
    }

    /// The drive train's ledger.
    pub fn ledger(&self) -> &PowerSplitLedger {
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

    /// The command of a step of `h` \[s\] for setpoints `sp` with
    /// `reference(t)`, and whether a setpoint was clamped.
    fn command(
        &self,
        h: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        sp: &Setpoints,
    ) -> (PowerSplitCommand, bool) {
        let car = &self.car;
        let (mg1, mg2) = (&car.mg1, &car.mg2);
        let mut clamped = false;
        let mut within = |x: f64, lo: f64, hi: f64| {
            let q = if x.is_finite() { x } else { 0.0 }.clampf(lo, hi);
            clamped |= q != x;
            q
        };
        let p_em2 = within(sp.p_em2, mg2.p_em_min, mg2.p_em_max);
        let mut cmd = PowerSplitCommand {
            engine_on: sp.engine_on,
            p_regen: p_em2.max(0.0),
            ..PowerSplitCommand::default()
        };
        if !sp.engine_on {
            clamped |= sp.p_em1.is_nan() || sp.p_em1.abs() > 1.0;
            return (cmd, clamped);
        }
        // Engine on, the ring takes the powertrain's whole share (the
        // quasi-static plant's `P_r − P_em2 = P_pt`).
        cmd.p_regen = f64::INFINITY;
        let p_em1 = within(sp.p_em1, mg1.p_em_min, mg1.p_em_max);
        let (v_ref, alpha, _) = reference(car.t);
        let (p_d, omega_r) = self.demand(h, (v_ref, reference(car.t + h).0), alpha);
        let map = &car.map;
        (cmd.tau_op, cmd.omega_op) = if omega_r > SMALL {
            let p_pt = if p_d < 0.0 {
                car.regen_fraction * p_d
            } else {
                p_d
            };
            let mut flags = 0;
            let point =
                engine_operating_point(&car.pg, map, mg1, p_pt + p_em2, p_em1, omega_r, &mut flags);
            clamped |= flags != 0;
            point
        } else {
            (0.0, map.omega_idle())
        };
        (cmd, clamped)
    }

    /// Simulates `[t, t + h]` with the setpoints held; `reference(t)` gives
    /// `(v_ref, α, _)` (the gear is ignored: one ratio).
    pub fn step(
        &mut self,
        h: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        sp: &Setpoints,
    ) -> ForwardStep {
        let deficit_0 = self.bus.e_bus_deficit;
        let (p_l, mut clamped) = self.bus.loads(&self.vehicle, sp.p_l);
        let (cmd, c) = self.command(h, reference, sp);
        clamped |= c;
        (self.tau_op, self.omega_op) = (cmd.tau_op, cmd.omega_op);
        // The battery's bounds over the whole step from its start bound
        // each sub-step (each battery step keeps the circuit's own limits).
        let window = self.bus.soc_window(&self.vehicle);
        let (p_b_lo, p_b_hi) = self.bus.bounds(&self.vehicle, h, window);
        let bus = BusLimits {
            p_b_lo,
            p_b_hi,
            p_l,
        };
        let l0 = self.car.ledger;
        let v0 = self.car.x[idx::V];
        let end = self.car.t + h;
        let mut sums = Sums::default();
        self.car.mg2_limited = false;
        while self.car.t < end - 1e-9 * h {
            let next = next_time(self.car.t, end, self.h_sub);
            let dt = next - self.car.t;
            let s = self.car.sub_step(dt, reference, &cmd, &bus);
            self.car.t = next;
            self.bus.take((s.e_1 + s.e_2) / dt, &bus, dt, &mut sums);
        }
        self.car.t = end;
        clamped |= sums.clamped;
        self.clamp_count += u64::from(clamped);
        self.mg2_limited_count += u64::from(self.car.mg2_limited);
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
            p_g: -(l1.w_mg1 - l0.w_mg1) / h,
            p_e: (l1.e_mg1 - l0.e_mg1) / h,
            p_b: sums.e_b / h,
            p_s: sums.e_chem / h,
            p_brake: (l1.e_brake - l0.e_brake) / h,
            p_l: p_l - short,
            p_unmet_load: short,
            p_unmet: (self.bus.e_bus_deficit - deficit_0) / h,
            clamped,
            p_em2: -(l1.w_mg2 - l0.w_mg2) / h,
            p_e2: (l1.e_mg2 - l0.e_mg2) / h,
        }
    }

    /// The driver's demand for the coming step `[t, t + h]`: `(P_d, ω_d)`
    /// \[W, rad/s\], `ω_d` the ring speed at the mean speed.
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
        let mut counts = [self.clamp_count as f64, self.mg2_limited_count as f64];
        for v in counts.iter_mut().chain([
            &mut self.tau_op,
            &mut self.omega_op,
            &mut self.distance,
            &mut self.a,
        ]) {
            f(v);
        }
        let count = |c: f64| {
            if c.is_finite() && c >= 0.0 {
                c as u64
            } else {
                0
            }
        };
        (self.clamp_count, self.mg2_limited_count) = (count(counts[0]), count(counts[1]));
    }

    /// The whole plant's energy balance \[J\]: the drive train's, the
    /// machines' (mechanical input = electric output + loss), the bus's and
    /// the battery's own; 0 up to rounding.
    pub fn residual(&self) -> f64 {
        let l = &self.car.ledger;
        let machines = (-l.w_mg1 - l.e_mg1 - l.e_mg1_loss) + (-l.w_mg2 - l.e_mg2 - l.e_mg2_loss);
        self.car.residual() + machines + self.bus.residual(l.e_mg1 + l.e_mg2)
    }

    /// [`ForwardPowerSplit::residual`] relative to the fuel's energy.
    pub fn relative_residual(&self) -> f64 {
        self.residual() / self.car.ledger.e_fuel.max(1.0)
    }
}
