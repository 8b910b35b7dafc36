//! The conventional vehicle as a forward plant behind the controllers'
//! signals: the drive train of [`super::conventional`], the alternator on
//! its crank and the 12 V VRLA battery of [`super::battery::vrla`], with the
//! loads between them.
//!
//! * The setpoints are the quasi-static plant's: `P_em1` is the
//!   alternator's mechanical power `P_g`, `P_L_set` the loads when they are
//!   flexible; the engine always runs (no stop-start). At the step's start
//!   `P_g` becomes the alternator's electric output `P_e` at the crankshaft
//!   speed, held within what the battery can take or give with the loads;
//!   the regulator then holds `P_e` over the step while `P_g(P_e, ω_e)`
//!   follows the speed.
//! * The measurements at `t` for the coming step `[t, t + h]` are the
//!   driver's: `P_d` is the power of (2.6) for the reference's own
//!   acceleration over the step plus the speed gap closed over
//!   [`T_GAP`] (`F_d` at the mean of the speed now and the reference at
//!   `t + h`, times that mean speed; [`step_demand`]), `w_d` the engine
//!   speed at that mean speed in the gear ([`ForwardConventional::demand`]).
//! * The battery takes the step's mean `P_b = P_e − P_L` in one exact step.

use super::battery::vrla::Vrla;
use super::battery::{ImpedanceBattery, Ledger as BatteryLedger};
use super::chassis::{idx, Chassis, ChassisParams};
use super::conventional::{ConventionalDynamic, DynLedger, PowertrainParams};
use super::driver::{Driver, DriverMode, DriverParams};
use crate::drivetrain::DriveTrain;
use crate::engine::EngineMap;
use crate::machine::Alternator;
use crate::plant::shift::economy_gear;
use crate::plant::Setpoints;
use crate::vehicle::Vehicle;
use crate::Clampf;

/// Nominal sub-step of the drive train \[s\].
pub const H_SUB: f64 = 0.01;

/// What a step did, for the step's outputs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForwardStep {
    /// Mean fuel rate \[g/s\].
    pub fuel_rate: f64,
    /// Mean engine power `P_m` \[W\].
    pub p_m: f64,
    /// Engine torque and speed at the step's end \[N·m, rad/s\].
    pub tau_m: f64,
    pub omega_m: f64,
    /// The alternator's mean mechanical input `P_g` and electric output `P_e` \[W\].
    pub p_g: f64,
    pub p_e: f64,
    /// Battery terminal power `P_b` and its chemical power `P_s` \[W\] (means).
    pub p_b: f64,
    pub p_s: f64,
    /// Friction-brake power \[W\] (mean).
    pub p_brake: f64,
    /// Loads supplied \[W\] and short \[W\] (means).
    pub p_l: f64,
    pub p_unmet_load: f64,
    /// Whether a setpoint was held within a limit.
    pub clamped: bool,
    /// MG2's mean mechanical power `P_em2` and electric power `P_e2` \[W\]
    /// (generator-positive; 0 without MG2).
    pub p_em2: f64,
    pub p_e2: f64,
    /// Mean power the bus could not give beyond the loads \[W\] (0 where
    /// the plant has none short).
    pub p_unmet: f64,
}

/// Time over which the driver's demand closes a speed gap \[s\]: the
/// demand asks for the reference's own acceleration over the step plus
/// `(v_ref − v)/T_GAP` (our choice; the driver's PI closes the gap on the
/// wheels, the demand only tells the energy management what is coming).
pub const T_GAP: f64 = 5.0;

/// The driver's demand for a coming step of `h` \[s\] from speed `v` with
/// the reference at `v_ref` now and `v_ref_end` at the step's end \[m/s\]
/// on slope `alpha` \[rad\]: `(P_d, v̄)`, the power of (2.6) at the mean
/// speed `v̄ = (v + v_ref_end)/2` for the reference's acceleration plus the
/// gap's `(v_ref − v)/max(T_GAP, h)`, times `v̄` \[W, m/s\].
pub fn step_demand(
    dt: &DriveTrain,
    v: f64,
    h: f64,
    (v_ref, v_ref_end): (f64, f64),
    alpha: f64,
) -> (f64, f64) {
    let h = h.max(1e-6);
    let v_mean = 0.5 * (v + v_ref_end.max(0.0));
    let a = (v_ref_end - v_ref) / h + (v_ref - v) / h.max(T_GAP);
    (v_mean * dt.force(v_mean, a, alpha), v_mean)
}

/// The driver's demand of `car` for the coming step of `h` \[s\] with the
/// reference `v_ref = (v_ref(t), v_ref(t + h))` \[m/s\] on slope `alpha`
/// \[rad\]: `(P_d, ω_d, gear)` \[W, rad/s, -\]
/// ([`ForwardConventional::demand`]).
pub fn gear_demand(
    car: &ConventionalDynamic,
    h: f64,
    v_ref: (f64, f64),
    alpha: f64,
    gear_ref: i32,
) -> (f64, f64, i32) {
    let dt = &car.chassis.dt;
    let (p_d, v_mean) = step_demand(dt, car.x[idx::V], h, v_ref, alpha);
    let gear = if gear_ref >= 0 {
        gear_ref
    } else {
        match car.driver.mode {
            DriverMode::Shift => car.driver.target,
            _ if car.gear > 0 => car.gear,
            _ if v_mean > 0.0 => economy_gear(dt, &car.map, v_mean, p_d),
            _ => 0,
        }
    };
    let w_d = dt.gear_ratio(gear).map_or(0.0, |g| dt.omega(v_mean, g));
    (p_d, w_d, gear)
}

/// The conventional forward plant.
#[derive(Clone, Debug)]
pub struct ForwardConventional {
    pub vehicle: Vehicle,
    pub car: ConventionalDynamic,
    pub battery: Vrla,
    alternator: Alternator,
    /// Whether `P_L_set` sets the loads.
    pub flexible_loads: bool,
    /// The battery's energies since the start.
    pub battery_ledger: BatteryLedger,
    /// Loads supplied and short since the start \[J\].
    pub e_loads: f64,
    pub e_unmet_load: f64,
    /// Alternator output the battery could not take within a step (its
    /// limit reached after the step's start) \[J\]: dumped by the
    /// regulator.
    pub e_dumped: f64,
    /// Setpoints held within a limit so far.
    pub clamp_count: u64,
    /// Distance driven \[m\].
    pub distance: f64,
    /// Mean acceleration of the last step \[m/s²\].
    pub a: f64,
    /// Terminal voltage \[V\] at the end and current \[A\] of the last
    /// battery step.
    pub u_b: f64,
    pub i_b: f64,
}

impl ForwardConventional {
    /// The plant of `vehicle` (a conventional one, validated) at rest, its
    /// battery at `vehicle.soe_0`; `map` is its engine map.
    pub fn new(vehicle: Vehicle, map: EngineMap) -> Result<Self, String> {
        Self::with_dynamics(
            vehicle,
            map,
            ChassisParams::default(),
            PowertrainParams::default(),
            DriverParams::default(),
        )
    }

    /// [`ForwardConventional::new`] with the dynamics' parameters given
    /// (unchecked: [`super::params::ConventionalDynamics::build`] checks
    /// them first).
    pub fn with_dynamics(
        vehicle: Vehicle,
        map: EngineMap,
        chassis: ChassisParams,
        powertrain: PowertrainParams,
        driver: DriverParams,
    ) -> Result<Self, String> {
        let alternator = vehicle
            .alternator
            .clone()
            .ok_or("the conventional vehicle needs an alternator")?;
        let chassis = Chassis {
            dt: vehicle.drivetrain.clone(),
            p: chassis,
        };
        let driver = Driver::new(driver, chassis.m_eq());
        let car = ConventionalDynamic::new(chassis, map, powertrain, driver);
        let mut battery = Vrla::for_battery(&vehicle.battery);
        battery.set_rest_at_soe(vehicle.soe_0);
        Ok(ForwardConventional {
            vehicle,
            car,
            battery,
            alternator,
            flexible_loads: false,
            battery_ledger: BatteryLedger::default(),
            e_loads: 0.0,
            e_unmet_load: 0.0,
            e_dumped: 0.0,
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

    /// The loads a step supplies for setpoint `p_l_set` \[W\], and whether
    /// the setpoint was held within the loads' range.
    fn loads(&self, p_l_set: f64) -> (f64, bool) {
        let l = &self.vehicle.loads;
        if !self.flexible_loads {
            return (l.p_l, false);
        }
        let p = p_l_set.clampf(l.p_l_min, l.p_l_max);
        (p, p != p_l_set)
    }

    /// Simulates `[t, t + h]` with the setpoints held; `reference(t)` gives
    /// `(v_ref, α, gear_ref)`.
    pub fn step(
        &mut self,
        h: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        sp: &Setpoints,
    ) -> ForwardStep {
        let (p_l, mut clamped) = self.loads(sp.p_l);
        clamped |= !sp.engine_on;
        let w_e = self.car.x[super::conventional::W_E];
        let alt = &self.alternator;
        let p_e_max = alt.p_e_max(w_e);
        let p_g_lo = alt.p_g(0.0, w_e);
        let p_g = sp.p_em1.clampf(p_g_lo, alt.p_g(p_e_max, w_e));
        clamped |= p_g != sp.p_em1;
        let mut p_e = alt.p_e_of_p_g(p_g, w_e, p_e_max);
        // Within what the battery can take or give now (its limits' powers
        // only where it cannot meet the rest).
        if self.battery.current_for_power(p_e - p_l).clamp.is_some() {
            let hi = self.battery.current_for_power(1e9).p_b_met;
            let lo = self.battery.current_for_power(-1e9).p_b_met;
            let want = p_e;
            p_e = p_e.clampf(
                (p_l + lo).clampf(0.0, p_e_max),
                (p_l + hi).clampf(0.0, p_e_max),
            );
            clamped |= p_e != want;
        }
        let l0 = self.car.ledger;
        let e0 = l0.e_alt_out;
        let regulate = |w: f64| {
            let pe = p_e.min(alt.p_e_max(w));
            (alt.p_g(pe, w), pe)
        };
        let v0 = self.car.x[idx::V];
        self.car.advance(h, H_SUB, reference, &regulate);
        let v1 = self.car.x[idx::V];
        self.distance += 0.5 * (v0 + v1) * h;
        self.a = (v1 - v0) / h;
        let l1 = self.car.ledger;
        let p_e_mean = (l1.e_alt_out - e0) / h;
        let r = self.battery.step(p_e_mean - p_l, h);
        (self.u_b, self.i_b) = (r.u_end, r.i);
        self.battery_ledger = self.battery_ledger.add(&r.ledger);
        // What the battery could not give, the loads go without.
        let short = (-r.p_b_unmet).max(0.0).min(p_l);
        self.e_loads += (p_l - short) * h;
        self.e_unmet_load += short * h;
        self.e_dumped += r.p_b_unmet.max(0.0) * h;
        if r.clamp.is_some() {
            clamped = true;
        }
        if clamped {
            self.clamp_count += 1;
        }
        ForwardStep {
            fuel_rate: (l1.m_fuel - l0.m_fuel) / h,
            p_m: (l1.w_e - l0.w_e) / h,
            tau_m: self.car.x[super::conventional::TAU_E],
            omega_m: self.car.x[super::conventional::W_E],
            p_g: (l1.w_alt - l0.w_alt) / h,
            p_e: p_e_mean,
            p_b: r.p_b_met,
            p_s: r.ledger.de_chem / h,
            p_brake: (l1.e_brake - l0.e_brake) / h,
            p_l: p_l - short,
            p_unmet_load: short,
            clamped,
            ..ForwardStep::default()
        }
    }

    /// The driver's demand for the coming step `[t, t + h]`: `(P_d, ω_d,
    /// gear)` \[W, rad/s, -\] (module documentation). The gear is the
    /// cycle's `gear_ref` where it gives one (≥ 0); else the one the driver
    /// is in or shifting to, or at a standstill the shift rule's at the
    /// step's mean speed and demand.
    pub fn demand(&self, h: f64, v_ref: (f64, f64), alpha: f64, gear_ref: i32) -> (f64, f64, i32) {
        gear_demand(&self.car, h, v_ref, alpha, gear_ref)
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
        let b = &mut self.battery_ledger;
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
        let mut clamps = self.clamp_count as f64;
        for v in [
            &mut self.e_loads,
            &mut self.e_unmet_load,
            &mut self.e_dumped,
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
        super::conventional::visit_bool(&mut self.flexible_loads, f);
    }

    /// The whole plant's energy balance \[J\]: the drive train's (engine work
    /// less the accessories, the stored energy's change and every loss),
    /// the bus's (alternator output less the loads, the battery's terminal
    /// energy and what was dumped) and the battery's own; 0 up to rounding.
    pub fn residual(&self) -> f64 {
        let l = &self.car.ledger;
        let b = &self.battery_ledger;
        let bus = l.e_alt_out - self.e_loads - b.e_term - self.e_dumped;
        self.car.residual() + bus + b.residual()
    }

    /// [`ForwardConventional::residual`] relative to the fuel's energy.
    pub fn relative_residual(&self) -> f64 {
        self.residual() / self.car.ledger.e_fuel.max(1.0)
    }
}
