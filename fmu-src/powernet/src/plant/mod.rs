//! The vehicle plant: the quasi-static simulation model of thesis 2.1 for
//! the four vehicle classes, driven by setpoints.
//!
//! # Step semantics
//!
//! A step `[t, t + h]` is one quasi-static operating point.
//!
//! * **Demand.** The drive train's demand is the exact work of (2.5) over
//!   the step, from the speed profile's pieces ([`DriveTrain::step`](crate::drivetrain::DriveTrain::step)); the
//!   step's mean demand `P_d = E_d/h` and mean speed `v̄ = distance/h` (which
//!   gives the machine and engine speeds (2.3)) define the operating point;
//!   the gear is the one engaged longest in the step.
//! * **Setpoints** (`engine_on`, `P_em1`, `P_em2`, mechanical,
//!   generator-positive; `P_L` for flexible loads) are held over the step. A
//!   setpoint decides how the demand is split; the component that physically
//!   follows the driver closes the balance: the engine (conventional, P-HEV
//!   and S/P-HEV with the engine on), MG2 (S-HEV; S/P-HEV with the engine
//!   off), the ISG (P-HEV with the engine off), and in braking the friction
//!   brakes. So a setpoint computed from the demand at `t` stays valid while
//!   the speed changes inside the step, and results converge as `h` shrinks.
//! * **Braking.** At most `regen_fraction` (0.6) of a braking demand goes
//!   through the powertrain (3.49), (3.72), (3.105); the rest, and whatever
//!   the powertrain does not absorb, goes to the friction brakes.
//! * **Limits.** A setpoint outside its component's limits, NaN or infinite,
//!   or one the battery cannot take (power limits, or the SOE limits within
//!   the step) is clamped to the nearest feasible value and counted. A
//!   demand the vehicle cannot meet (engine at full torque, MG2 or ISG at its
//!   limit, an empty battery) is recorded as unmet energy, never dropped.
//!
//! # Manual gearbox, clutch and idle (conventional and P-HEV)
//!
//! The engine speed follows the gear (2.3) while it is at or above idle.
//! Below idle speed (launch, crawling in gear) the clutch slips: the engine
//! turns at idle speed and passes the drive train's torque, and the slip
//! power `τ·(ω_idle − ω_gear)` is a clutch loss in the ledger. Below idle
//! speed with a braking demand, and in neutral (gear 0) or at standstill,
//! the clutch is open: the engine idles, carrying only its accessories
//! (alternator, ISG). A braking demand beyond the engine's drag torque
//! (fuel cut-off) goes to the friction brakes.
//!
//! Where the cycle prescribes no gears ([`Plant::auto_gear`]), the plant
//! shifts by the economy rule of [`shift`] at the step's mean speed and
//! demand.

use crate::drivetrain::{Segment, StepDemand};
use crate::engine::{AtSpeed, ELine, EngineMap, H_F};
use crate::ledger::{Ledger, StepFlows};
use crate::numeric::SMALL;
use crate::vehicle::{Vehicle, VehicleClass};
use std::path::Path;
use std::sync::Arc;

/// Setpoints of one step, as a controller sends them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Setpoints {
    /// Engine running `S` (3.11).
    pub engine_on: bool,
    /// Machine 1 mechanical power \[W\]: alternator input `P_g` (conventional),
    /// generator input `P_mg` (S-HEV), ISG `P_em` (P-HEV), MG1 `P_em1` (S/P-HEV).
    pub p_em1: f64,
    /// Machine 2 mechanical power \[W\]: MG2 `P_em` (S-HEV) or `P_em2` (S/P-HEV).
    pub p_em2: f64,
    /// Flexible load power `P_L` \[W\] (used when the plant's loads are flexible).
    pub p_l: f64,
}

pub mod clamp;
mod conventional;
mod parallel;
mod power_split;
mod series;
pub mod shift;

pub(crate) use power_split::engine_operating_point;
pub use shift::OMEGA_SHIFT;

use clamp::{clamp_to, finite_or, tol_at};
use conventional::ConventionalStep;

/// What one step did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepReport {
    pub demand: StepDemand,
    pub flows: StepFlows,
    /// Whether the engine ran.
    pub engine_on: bool,
    /// Engine torque `τ_m` \[N·m\] and speed `ω` \[rad/s\] (0 when off).
    pub tau_m: f64,
    pub omega_m: f64,
    /// Applied machine powers, mechanical, generator-positive \[W\].
    pub p_em1: f64,
    pub p_em2: f64,
    /// Their electric powers \[W\] (2.9); for the conventional vehicle `p_e1`
    /// is the alternator's output `P_e` (6.2).
    pub p_e1: f64,
    pub p_e2: f64,
    /// Speed at the drive-train side of the machines `ω_d` \[rad/s\]: wheel
    /// speed through the final drive and the engaged gear (2.3).
    pub omega_d: f64,
    /// Setpoints and limits that were clamped in this step ([`clamp`] flags).
    pub clamped: u32,
}

/// What a step will ask of the vehicle, known before it is taken: the
/// controller's measurement of the coming step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Preview {
    /// Mean drive-train demand of the step `P_d` \[W\] (2.6).
    pub p_d: f64,
    /// Mean speed \[m/s\].
    pub v_mean: f64,
    /// Drive-train side speed of the machines `ω_d` \[rad/s\] (2.3) at the
    /// mean speed in the step's gear (0 in neutral).
    pub omega_d: f64,
    /// The step's gear.
    pub gear: i32,
}

/// One vehicle being simulated: parameters, maps and the battery's state.
#[derive(Clone, Debug)]
pub struct Plant {
    vehicle: Vehicle,
    engine: Arc<EngineMap>,
    eline: Option<Arc<ELine>>,
    /// Whether `Setpoints::p_l` is used (PDM) or the base load applies.
    pub flexible_loads: bool,
    /// Whether the plant chooses the gear of a manual gearbox itself (the
    /// cycle has no gear schedule) instead of taking the segments' gears.
    pub auto_gear: bool,
    /// Stored battery energy `E_s` \[J\] (2.11).
    pub e_s: f64,
    pub ledger: Ledger,
    /// Number of clamped setpoints and limits so far.
    pub clamp_count: u64,
}

/// The outcome of one operating point before the ledger.
#[derive(Clone, Copy, Debug, Default)]
struct Outcome {
    on: bool,
    tau_m: f64,
    omega_m: f64,
    p_m: f64,
    fuel_rate: f64,
    p_em1: f64,
    p_em2: f64,
    p_e1: f64,
    p_e2: f64,
    /// Power the powertrain delivers to the wheels (negative: absorbs) \[W\].
    p_wheels: f64,
    p_clutch_loss: f64,
    p_machine_loss: f64,
    p_b: f64,
    p_l: f64,
    p_unmet_load: f64,
    omega_d: f64,
    clamped: u32,
}

/// What the crank finds for a step before the accessory's power, the same
/// for every setpoint ([`Plant::crank_step`]).
#[derive(Clone, Copy, Debug)]
struct CrankStep {
    /// Drive-train side speed of the step's gear \[rad/s\] (`None` in neutral).
    gear: Option<f64>,
    /// Crank speed ω \[rad/s\], within the engine map's range.
    omega: f64,
    /// Speed of the gear side of the clutch \[rad/s\]; `None`: open.
    omega_g: Option<f64>,
    /// Torque the wheels' share asks of the crank \[N·m\].
    tau_w_req: f64,
    /// The engine map at ω.
    at: AtSpeed,
}

/// Per-step quantities every class uses.
#[derive(Clone, Copy, Debug)]
struct Ctx {
    /// Share of it the powertrain handles (all of a traction demand,
    /// `regen_fraction` of a braking one) \[W\].
    p_pt: f64,
    /// Battery terminal power bounds for this step \[W\].
    p_b_lo: f64,
    p_b_hi: f64,
    /// Load power asked for \[W\].
    p_l: f64,
    /// How far a battery power may pass a bound before it is clamped \[W\]
    /// ([`tol_at`] of the bounds).
    tol: f64,
}

impl Plant {
    /// A plant for `vehicle`, with the engine map from `<data_dir>/engine/`.
    pub fn new(vehicle: Vehicle, data_dir: &Path) -> Result<Plant, String> {
        vehicle.validate()?;
        let base = EngineMap::saturn_1_9(data_dir).map_err(|e| e.to_string())?;
        let engine = Arc::new(base.scaled_to_power(vehicle.engine.p_max));
        let eline =
            (vehicle.class == VehicleClass::SeriesHev).then(|| Arc::new(ELine::new(&engine, 50.0)));
        let e_s = vehicle.soe_0 * vehicle.battery.e_cap;
        Ok(Plant {
            vehicle,
            engine,
            eline,
            flexible_loads: false,
            auto_gear: false,
            e_s,
            ledger: Ledger::default(),
            clamp_count: 0,
        })
    }

    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    pub fn engine(&self) -> &EngineMap {
        &self.engine
    }

    /// The e-line the S-HEV's engine runs on (3.8).
    pub fn eline(&self) -> Option<&ELine> {
        self.eline.as_deref()
    }

    /// State of energy `SOE = E_s/E_cap` as a fraction (2.12).
    pub fn soe(&self) -> f64 {
        self.e_s / self.vehicle.battery.e_cap
    }

    /// Battery terminal power bounds for a step of `h` \[s\]: the power limits
    /// and the SOE limits reached at the end of the step.
    fn p_b_bounds(&self, h: f64) -> (f64, f64) {
        let b = &self.vehicle.battery;
        let p_s_lo = (b.soe_min * b.e_cap - self.e_s) / h;
        let p_s_hi = (b.soe_max * b.e_cap - self.e_s) / h;
        // On the monotone branch of (2.15) only: below it P_b(P_s) rises
        // again, and an SOE bound far away would read as a charging bound.
        let lo = b
            .p_b_min
            .max(b.p_b_of_p_s(p_s_lo.min(0.0).max(b.p_s_min_monotone())));
        let hi = b.p_b_max.min(b.p_b_of_p_s(p_s_hi.max(0.0)));
        (lo.min(hi), hi)
    }

    /// The demand and speeds of a step over `segments`, without taking it.
    pub fn preview(&self, segments: &[Segment]) -> Preview {
        self.preview_of(&self.demand_of(segments))
    }

    /// The drive train's demand of a step over `segments` (2.6).
    pub fn demand_of(&self, segments: &[Segment]) -> StepDemand {
        self.vehicle.drivetrain.step(segments)
    }

    /// [`Plant::preview`] of a step whose demand is `d` ([`Plant::demand_of`]).
    pub fn preview_of(&self, d: &StepDemand) -> Preview {
        Preview {
            p_d: d.p_d,
            v_mean: d.v_mean,
            omega_d: self.gear_speed(d).unwrap_or(0.0),
            gear: self.gear_of(d),
        }
    }

    /// Simulates one step whose speed profile is `segments` (from
    /// [`crate::cycle::Cycle::segments_into`], or one segment built from
    /// external speed and acceleration inputs).
    pub fn step(&mut self, segments: &[Segment], sp: &Setpoints) -> StepReport {
        self.step_over(&self.demand_of(segments), sp)
    }

    /// [`Plant::step`] of a step whose demand is `d` ([`Plant::demand_of`]).
    pub fn step_over(&mut self, d: &StepDemand, sp: &Setpoints) -> StepReport {
        let report = self.evaluate(d, sp);
        if report.demand.h > 0.0 {
            self.ledger.add(d.h, H_F, &report.flows, d);
            self.e_s += report.flows.p_s * d.h;
            self.clamp_count += u64::from(report.clamped.count_ones());
        }
        report
    }

    /// The step over demand `d` with setpoints `sp`, without taking it: what
    /// a controller's control model asks of the vehicle. [`Plant::step`] is
    /// this plus the battery's integrator (2.11) and the ledger.
    pub fn evaluate(&self, d: &StepDemand, sp: &Setpoints) -> StepReport {
        self.evaluator(d).evaluate(sp)
    }

    /// The evaluations of several setpoints over one demand `d`: what they
    /// share found once — the powertrain's share and the battery's bounds;
    /// for the conventional vehicle and the P-HEV the crank's speeds and the
    /// engine map at its speed, the step's whatever the alternator's or the
    /// ISG's power (`Plant::crank_step`); for the conventional vehicle the
    /// alternator map at that speed too. [`StepEvaluator::evaluate`] gives
    /// the same numbers as [`Plant::evaluate`], which is it.
    pub fn evaluator(&self, d: &StepDemand) -> StepEvaluator<'_> {
        let valid = !(d.h.is_nan() || d.h <= 0.0 || !d.e_d.is_finite());
        let p_pt = self.powertrain_share(d.p_d);
        let (p_b_lo, p_b_hi) = if valid {
            self.p_b_bounds(d.h)
        } else {
            (0.0, 0.0)
        };
        let class = self.vehicle.class;
        let crank = (valid
            && matches!(
                class,
                VehicleClass::Conventional | VehicleClass::ParallelHev
            ))
        .then(|| self.crank_step(d, p_pt));
        let conventional = crank
            .as_ref()
            .filter(|_| class == VehicleClass::Conventional)
            .map(|c| self.conventional_step(c));
        StepEvaluator {
            plant: self,
            d: *d,
            valid,
            ctx: Ctx {
                p_pt,
                p_b_lo,
                p_b_hi,
                p_l: 0.0,
                tol: tol_at(p_b_lo.abs().max(p_b_hi.abs())),
            },
            crank,
            conventional,
        }
    }

    /// The setpoints that ask for the step `r` (a report of
    /// [`Plant::evaluate`] over demand `d`) as it was taken, with load
    /// setpoint `p_l` \[W\]: the machine powers applied — for the S/P-HEV
    /// with the engine on, the MG1 power that puts the engine at the speed
    /// it ran at (3.82) — so that a clamped step can be asked for again
    /// without a clamp.
    pub fn setpoints_of(&self, d: &StepDemand, r: &StepReport, p_l: f64) -> Setpoints {
        let mut sp = Setpoints {
            engine_on: r.engine_on,
            p_em1: r.p_em1,
            p_em2: r.p_em2,
            p_l: self.load_power(p_l, &mut 0),
        };
        if self.vehicle.class == VehicleClass::PowerSplitHev && r.engine_on {
            if let Some(p) = self.mg1_setpoint_at(d, r.p_em2, r.omega_m) {
                sp.p_em1 = p;
            }
        }
        sp
    }

    /// The S/P-HEV's MG1 setpoint \[W\] that puts the engine at `omega_m`
    /// \[rad/s\] in a step over demand `d` with MG2 at `p_em2` \[W\]: the
    /// inverse of the plant's reading of a setpoint (3.82), `P_em1 =
    /// τ_s·((Z + 1)·ω_m − Z·ω_r)` with the sun's torque of the demand;
    /// `None` without a planetary gear, at standstill or with no sun torque.
    pub fn mg1_setpoint_at(&self, d: &StepDemand, p_em2: f64, omega_m: f64) -> Option<f64> {
        let z = self.vehicle.planetary.as_ref()?.z;
        let omega_r = self.gear_speed(d).unwrap_or(0.0);
        let tau_s = (self.powertrain_share(d.p_d) + p_em2) / omega_r / z;
        (omega_r > SMALL && tau_s.abs() > SMALL)
            .then_some(tau_s * ((z + 1.0) * omega_m - z * omega_r))
    }

    /// The share of a demand the powertrain handles \[W\]: all of a traction
    /// demand, `regen_fraction` of a braking one (3.49), (3.72), (3.105).
    pub fn powertrain_share(&self, p_d: f64) -> f64 {
        if p_d < 0.0 {
            self.vehicle.regen_fraction * p_d
        } else {
            p_d
        }
    }

    /// Battery terminal power bounds for a step of `h` \[s\] from the current
    /// state of energy (public for control models).
    pub fn battery_bounds(&self, h: f64) -> (f64, f64) {
        self.p_b_bounds(h)
    }

    /// The load power `P_L` \[W\] the plant applies for the setpoint
    /// `p_l_set` \[W\]: the setpoint within `[P_L,min, P_L,max]` with flexible
    /// loads (6.43), else the vehicle's `P_L`; a clamp sets `clamp::P_L` in
    /// `clamped`.
    pub(crate) fn load_power(&self, p_l_set: f64, clamped: &mut u32) -> f64 {
        let loads = &self.vehicle.loads;
        if self.flexible_loads {
            let x = finite_or(p_l_set, loads.p_l, clamp::P_L, clamped);
            clamp_to(x, loads.p_l_min, loads.p_l_max, clamp::P_L, clamped)
        } else {
            loads.p_l
        }
    }

    /// The S-HEV's MG2 power \[W\] for the powertrain's share `p_pt` \[W\]
    /// and the setpoint `p_em2_set` \[W\]: traction follows the demand, in
    /// braking MG2 recovers what the setpoint asks within the share; both
    /// within MG2's limits (a clamp sets `clamp::P_EM2` in braking).
    pub(crate) fn series_p_em2(&self, p_pt: f64, p_em2_set: f64, clamped: &mut u32) -> f64 {
        let mg2 = self.vehicle.machine2.as_ref().expect("validated: machine2");
        let p_em2 = if p_pt >= 0.0 {
            -p_pt
        } else {
            clamp_to(p_em2_set, 0.0, -p_pt, clamp::P_EM2, clamped)
        };
        if p_em2 < mg2.p_em_min || p_em2 > mg2.p_em_max {
            if p_pt < 0.0 {
                *clamped |= clamp::P_EM2;
            }
            return mg2.clamp(p_em2);
        }
        p_em2
    }

    /// The S-HEV's battery power `P_b = P_g(P_m) + P_e2(P_em2) − P_L` \[W\]
    /// (3.40) for engine power `p_m`, MG2 power `p_em2` and loads `p_l` \[W\].
    pub(crate) fn series_balance(&self, p_m: f64, p_em2: f64, p_l: f64) -> f64 {
        let v = &self.vehicle;
        let gen = v.generator.as_ref().expect("validated: generator");
        let mg2 = v.machine2.as_ref().expect("validated: machine2");
        gen.p_g(p_m) + mg2.p_e_of_p_em(p_em2) - p_l
    }

    /// Drive-train side speed for the step's gear \[rad/s\] (`None` in neutral).
    fn gear_speed(&self, d: &StepDemand) -> Option<f64> {
        let dt = &self.vehicle.drivetrain;
        let ratio = if dt.g_r.len() == 1 {
            Some(dt.g_r[0])
        } else {
            dt.gear_ratio(self.gear_of(d))
        };
        ratio.map(|r| dt.omega(d.v_mean, r))
    }

    /// Drive-train side speed of the machines in a step \[rad/s\] (`None` in
    /// neutral): (2.3) at the step's mean speed in its gear.
    pub fn gear_speed_of(&self, d: &StepDemand) -> Option<f64> {
        self.gear_speed(d)
    }

    /// The gear engaged in a step: the cycle's, or with [`Plant::auto_gear`]
    /// that of [`shift::economy_gear`] at the step's mean speed and demand.
    pub fn gear_of(&self, d: &StepDemand) -> i32 {
        let dt = &self.vehicle.drivetrain;
        if !self.auto_gear || dt.g_r.len() <= 1 || d.v_mean <= 0.0 {
            return d.gear;
        }
        shift::economy_gear(dt, &self.engine, d.v_mean, d.p_d)
    }

    /// The engine on the crank of a manual gearbox with a clutch, driving
    /// the wheels' share `p_pt` and an accessory taking `p_aux` from the
    /// crank (alternator `P_g`, ISG `P_em`). Sets the engine point, wheel
    /// power, clutch loss and fuel of `o`, and returns the power the
    /// accessory gets: `p_aux`, unless the clutch is open and the engine's
    /// torque range cannot carry it. The plant takes it in its two parts,
    /// [`Plant::crank_step`] once per step ([`Plant::evaluator`]) and
    /// [`Plant::crank_at`] per setpoint; the tests' reference paths whole.
    #[cfg(test)]
    fn crank(&self, d: &StepDemand, p_pt: f64, p_aux: f64, o: &mut Outcome) -> f64 {
        self.crank_at(&self.crank_step(d, p_pt), p_aux, o)
    }

    /// What the crank finds for a step before the accessory's power:
    /// the speeds, the wheels' torque and the engine map at the speed.
    fn crank_step(&self, d: &StepDemand, p_pt: f64) -> CrankStep {
        let map = &self.engine;
        let w_idle = map.omega_idle();
        let gear = self.gear_speed(d).filter(|w| *w > SMALL);
        // Speed of the crank and of the gear side of the clutch; None: open.
        let (omega, omega_g) = match gear {
            Some(wg) if wg >= w_idle => (wg.min(map.omega_max()), Some(wg.min(map.omega_max()))),
            Some(wg) if p_pt > 0.0 => (w_idle, Some(wg)),
            _ => (w_idle, None),
        };
        CrankStep {
            gear,
            omega,
            omega_g,
            tau_w_req: omega_g.map_or(0.0, |wg| p_pt / wg),
            at: map.at_speed(omega),
        }
    }

    /// The engine on the crank with the step's part `c` found
    /// ([`Plant::crank_step`]), driving the wheels' share and an accessory
    /// taking `p_aux` from the crank (alternator `P_g`, ISG `P_em`). Sets the
    /// engine point, wheel power, clutch loss and fuel of `o`, and returns
    /// the power the accessory gets: `p_aux`, unless the clutch is open and
    /// the engine's torque range cannot carry it.
    fn crank_at(&self, c: &CrankStep, p_aux: f64, o: &mut Outcome) -> f64 {
        let omega = c.omega;
        let tau_aux = p_aux / omega;
        let tau_total = c.tau_w_req + tau_aux;
        // τ_drag(ω) and τ_max(ω) (the crank speed is within the map's range).
        let (lo, hi) = (c.at.tau_drag, c.at.tau_max);
        let tau = if tau_total > hi {
            o.clamped |= clamp::ENGINE;
            hi
        } else if tau_total < lo {
            lo
        } else {
            tau_total
        };
        let (tau_w, p_aux) = if c.omega_g.is_some() {
            (tau - tau_aux, p_aux)
        } else {
            if (tau - tau_aux).abs() > SMALL {
                o.clamped |= clamp::ENGINE;
            }
            (0.0, tau * omega)
        };
        let wg = c.omega_g.unwrap_or(0.0);
        o.on = true;
        o.omega_m = omega;
        o.tau_m = tau;
        o.p_m = tau * omega;
        o.p_wheels = tau_w * wg;
        o.p_clutch_loss = tau_w * (omega - wg);
        o.fuel_rate = self.engine.fuel_rate_at(&c.at, tau);
        o.omega_d = c.gear.unwrap_or(0.0);
        p_aux
    }

    /// Fuel of the run so far \[g\].
    pub fn m_fuel(&self) -> f64 {
        self.ledger.m_fuel
    }
}

/// [`Plant::evaluate`] for several setpoints over one demand
/// ([`Plant::evaluator`]).
pub struct StepEvaluator<'a> {
    plant: &'a Plant,
    d: StepDemand,
    /// Whether the step has a length and a finite demand.
    valid: bool,
    /// The step's context (`p_l` set per setpoint).
    ctx: Ctx,
    /// The crank's speeds and the engine map at its speed, whatever the
    /// accessory's power (the conventional vehicle and the P-HEV).
    crank: Option<CrankStep>,
    /// The conventional vehicle's alternator at the crank's speed.
    conventional: Option<ConventionalStep>,
}

/// Candidates a conventional [`StepEvaluator::evaluate_each`] takes at a
/// time: each half of the step for all of them, then the next half (the
/// processor overlaps the independent candidates' chains).
const BATCH: usize = 8;

impl StepEvaluator<'_> {
    /// The step with setpoints `sp`, without taking it: [`Plant::evaluate`].
    pub fn evaluate(&self, sp: &Setpoints) -> StepReport {
        let Some((ctx, sp, clamped)) = self.prelude(sp) else {
            return self.invalid();
        };
        let plant = self.plant;
        let d = &self.d;
        let o = match (plant.vehicle.class, &self.crank, &self.conventional) {
            (VehicleClass::Conventional, Some(k), Some(cs)) => {
                plant.conventional_at(cs, k, &ctx, &sp)
            }
            (VehicleClass::SeriesHev, _, _) => plant.series(d, &ctx, &sp),
            (VehicleClass::ParallelHev, Some(k), _) => plant.parallel(d, &ctx, k, &sp),
            (VehicleClass::PowerSplitHev, _, _) => plant.power_split(d, &ctx, &sp),
            _ => unreachable!("valid steps prepare the crank"),
        };
        self.report(o, clamped)
    }

    /// [`StepEvaluator::evaluate`] of each of `sps`, in order, handed to
    /// `f` with its setpoints: the same reports; the conventional vehicle's
    /// `BATCH` at a time, half a step for each before the other half.
    pub fn evaluate_each(&self, sps: &[Setpoints], mut f: impl FnMut(&Setpoints, StepReport)) {
        let (Some(k), Some(cs), true) = (&self.crank, &self.conventional, self.valid) else {
            for sp in sps {
                f(sp, self.evaluate(sp));
            }
            return;
        };
        let plant = self.plant;
        let mut halves = [(self.ctx, conventional::AlternatorHalf::default(), 0); BATCH];
        for chunk in sps.chunks(BATCH) {
            for (sp, h) in chunk.iter().zip(halves.iter_mut()) {
                let (ctx, sp, clamped) = self.prelude(sp).expect("a valid step");
                *h = (ctx, plant.conventional_alternator(cs, &ctx, &sp), clamped);
            }
            for (sp, &(ctx, h, clamped)) in chunk.iter().zip(halves.iter()) {
                let o = plant.conventional_crank(cs, k, &ctx, h);
                f(sp, self.report(o, clamped));
            }
        }
    }

    /// The report of a step without length or with a non-finite demand.
    fn invalid(&self) -> StepReport {
        let mut report = StepReport {
            demand: self.d,
            ..StepReport::default()
        };
        report.demand.h = 0.0;
        report
    }

    /// The context and the setpoints the plant applies for `sp`, with the
    /// clamp flags of their checks; `None` for an invalid step.
    #[inline]
    fn prelude(&self, sp: &Setpoints) -> Option<(Ctx, Setpoints, u32)> {
        if !self.valid {
            return None;
        }
        let mut clamped = 0;
        let p_l = self.plant.load_power(sp.p_l, &mut clamped);
        let ctx = Ctx { p_l, ..self.ctx };
        let sp = Setpoints {
            engine_on: sp.engine_on,
            p_em1: finite_or(sp.p_em1, 0.0, clamp::P_EM1, &mut clamped),
            p_em2: finite_or(sp.p_em2, 0.0, clamp::P_EM2, &mut clamped),
            p_l,
        };
        Some((ctx, sp, clamped))
    }

    /// The report of outcome `o` with the setpoints' clamp flags `clamped`.
    #[inline]
    fn report(&self, mut o: Outcome, clamped: u32) -> StepReport {
        let d = &self.d;
        o.clamped |= clamped;
        let p_s = self.plant.vehicle.battery.p_s_of_p_b(o.p_b);
        let diff = o.p_wheels - d.p_d;
        StepReport {
            demand: *d,
            flows: StepFlows {
                fuel_rate: o.fuel_rate,
                p_m: o.p_m,
                p_clutch_loss: o.p_clutch_loss,
                p_machine_loss: o.p_machine_loss,
                p_b: o.p_b,
                p_s,
                p_l: o.p_l,
                p_brake: diff.max(0.0),
                p_unmet: (-diff).max(0.0),
                p_unmet_load: o.p_unmet_load,
            },
            engine_on: o.on,
            tau_m: o.tau_m,
            omega_m: o.omega_m,
            p_em1: o.p_em1,
            p_em2: o.p_em2,
            p_e1: o.p_e1,
            p_e2: o.p_e2,
            omega_d: o.omega_d,
            clamped: o.clamped,
        }
    }
}

#[cfg(test)]
mod tests;
