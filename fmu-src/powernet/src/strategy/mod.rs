//! Causal energy-management strategies (thesis ch. 3 and 6) on a control
//! model of the vehicle.
//!
//! A [`Controller`] holds its own [`Plant`] as control model (thesis
//! Fig. 2.1): the same components and parameters as a plant, but it sees
//! only the measurements a controller gets (`P_d`, `w_d`, `gear`, `P_L`,
//! `SOE`) and never the plant's internals. Each decision evaluates candidate
//! setpoints on the control model's operating point of the coming step and
//! takes the one of least equivalent fuel
//!
//! ```text
//! J = F(P_s, S | P_d, P_L, ω) − λ·P_s + ½·μ·|P_s|        (3.43), (3.69), (3.102), (3.117)
//! ```
//!
//! with the engine on (S = 1: modes BL, MA, C, PSM) against the engine-off
//! modes (S = 0: MO, R) (3.53), (3.78), (3.113). With the battery's linear
//! losses (β = 0) `J` is piecewise linear in the setpoint at a given
//! operating point (bilinear maps, piecewise-linear machine and battery
//! losses), and the candidates of each class are its breakpoints, so the
//! minimum over them is exact:
//!
//! * series HEV: every power of the tabulated e-line (the engine runs on it),
//!   the power of zero battery power (3.43)–(3.54) and the powers where the
//!   battery power reaches a bound or zero; the plant evaluates the few that
//!   can hold the minimum (`Controller::series_powers`: `J` of a table power
//!   is known exactly until a battery bound clamps), with the decision of
//!   all of them;
//! * parallel HEV: the ISG powers that put the engine torque on a torque
//!   line of the map or on its limits, zero ISG power, zero battery power,
//!   the battery's bounds and the ISG's limits (3.69)–(3.79);
//! * series/parallel HEV: the minimisation (3.102)–(3.103) of
//!   [`power_split`], skipped where engine-off costs less than its floor
//!   over the feasible set (`Controller::off_screen`), with the decision
//!   of the full search;
//! * conventional (PSM): the alternator outputs at the columns of its table,
//!   at its output limit, at zero battery power and at the battery's
//!   bounds, and those that put the engine torque on a torque line of the
//!   map or on its limits (6.36)–(6.42).
//!
//! With quadratic losses (2.15), β > 0, `J` is convex between those
//! breakpoints and its minimum may lie inside a piece: the stationary point
//! on each piece that can beat the best breakpoint is evaluated too
//! (`Controller::stationary_points`; the S/P-HEV's search has its own).
//!
//! Drivability first: a candidate that delivers more of the demand (traction
//! and loads) wins over any that delivers less, whatever their costs; among
//! those that deliver as much, the least `J` wins, ties to the lowest battery
//! activity. The setpoints sent are the ones the control model applied, so
//! that with plant and controller sharing their parameters the plant has
//! nothing to clamp. λ is given (ECMS) or estimated by a PI controller on
//! the state of energy (3.55), [`PiTuning`].

mod ask;
mod conventional;
mod hull;
mod parallel;
pub mod power_split;
mod power_split_candidates;
mod refine;
mod series;
pub(crate) mod tie;

use ask::{Ask, Candidates};
use refine::{Evaluated, UNMET_TIE};

use crate::cycle::Cycle;
use crate::drivetrain::StepDemand;
use crate::numeric::Clampf;
use crate::plant::{Plant, Preview, Setpoints, StepReport};
use crate::schedule::Schedule;
use crate::vehicle::{Vehicle, VehicleClass};
use std::path::Path;
use std::sync::Arc;

/// Operating mode of a step (thesis 3.1.2, 3.2.2, ch. 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(i32)]
pub enum Mode {
    /// Baseline: engine on, no battery power.
    BL = 1,
    /// Motor only: engine off, the battery drives.
    MO = 2,
    /// Motor assist: engine on, a machine adds traction from the battery.
    MA = 3,
    /// Charging: engine on, the battery takes power.
    C = 4,
    /// Power supply management: engine on, the battery supplies loads or
    /// generation is reduced.
    PSM = 5,
    /// Regenerative braking: engine off, braking recovered.
    R = 6,
}

/// Which strategy a controller runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StrategyKind {
    /// Engine always on, no battery power (S-HEV: engine on the e-line).
    Baseline,
    /// ECMS with a fixed incremental fuel cost λ.
    Ecms,
    /// ECMS with λ estimated by the PI controller (3.55).
    EcmsPi,
    /// Replays [`Controller::schedule`] (e.g. the DP optimum).
    Schedule,
}

/// What a controller measures at a communication point (its inputs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurement {
    /// Time of the communication point `t` \[s\] (the start of the coming step).
    pub t: f64,
    /// Vehicle speed `v` \[m/s\].
    pub v: f64,
    /// Demand of the coming step `P_d` \[W\] (2.6).
    pub p_d: f64,
    /// Drive-train side speed of the machines `ω_d` \[rad/s\] (2.3).
    pub w_d: f64,
    /// Engaged gear (0 neutral).
    pub gear: i32,
    /// Electric load power `P_L` \[W\].
    pub p_l: f64,
    /// State of energy as a fraction (2.12).
    pub soe: f64,
}

impl Measurement {
    /// What a controller wired to `plant` measures at time `t` \[s\] of
    /// `cycle`, the coming step's `preview` given (the co-simulation's
    /// signals, in process).
    pub fn of(plant: &Plant, cycle: &Cycle, t: f64, preview: &Preview) -> Measurement {
        Measurement {
            t,
            v: cycle.sample(t).v,
            p_d: preview.p_d,
            w_d: preview.omega_d,
            gear: preview.gear,
            p_l: plant.vehicle().loads.p_l,
            soe: plant.soe(),
        }
    }
}

/// One decision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decision {
    pub setpoints: Setpoints,
    pub mode: Mode,
    /// Expected net battery power `P_s` \[W\] and fuel rate \[g/s\].
    pub p_s: f64,
    pub fuel_rate: f64,
    /// The λ used \[g/J\].
    pub lambda: f64,
    /// Its equivalent fuel cost `J` \[g/s\].
    pub cost: f64,
}

/// PI estimate of λ (3.55): `λ̂ = λ₀ + K_P·e + K_I·∫e dt`, clamped to
/// `[lambda_min, lambda_max]`, with the SOE error
///
/// ```text
/// e = SOE_ref − w_kin·ΔSOE_rec(v) − SOE        (SOE as a fraction)
/// ```
///
/// where `ΔSOE_rec(v)` is the share of the battery a stop from speed `v`
/// would recover ([`recoverable_soe`]; `w_kin` = [`PiTuning::kinetic`]). Two
/// anti-windup measures: conditional integration (the integral stops while
/// λ̂ is saturated in the direction the error pushes) and a band on the
/// integral term, `|K_I·∫e dt| ≤ integral_max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PiTuning {
    /// Initial guess `λ₀` \[g/J\].
    pub lambda_0: f64,
    /// Gain `k` = `K_P` \[g/J\] (A.6).
    pub k: f64,
    /// Time constant `τ` \[s\]; `K_I = k/τ` (A.6).
    pub tau: f64,
    pub lambda_min: f64,
    pub lambda_max: f64,
    /// Bound of the integral term `|K_I·∫e dt|` \[g/J\] (`f64::INFINITY`: none).
    pub integral_max: f64,
    /// Weight `w_kin` of the recoverable kinetic energy in the SOE target \[-\]
    /// (0: the thesis' fixed target).
    pub kinetic: f64,
}

/// Thesis λ₀ \[g/J\] (A.2, the S-HEV on the NEDC).
pub const LAMBDA_0: f64 = 7.0e-5;
/// Curvature `c` of (A.2) the default gain is designed for \[g·s/J²\]: inside
/// the thesis' range for the S-HEV, `1e-12 ≤ c ≤ 4e-9` (A.1.1).
pub const C_PI: f64 = 1.0e-9;
/// Default PI time constant `τ` \[s\]: closed-loop bandwidth `2/τ` (A.11).
pub const TAU_PI: f64 = 60.0;
/// Default bound of the integral term as a share of `λ₀` \[-\].
pub const INTEGRAL_BAND: f64 = 0.1;

impl PiTuning {
    /// The thesis' S-HEV tuning (k = 2.4e-5 g/J, τ = 85 s, A.2) carried to a
    /// battery of `e_cap` \[J\] by the critical-damping rule (A.10),
    /// `k = 8·c·E_cap/τ`: the same `c` and `τ`, so `k` scales with `E_cap`.
    /// Fixed SOE target, no band on the integral.
    pub fn thesis(e_cap: f64) -> PiTuning {
        PiTuning {
            lambda_0: LAMBDA_0,
            k: 2.4e-5 * e_cap / 4.0e6,
            tau: 85.0,
            lambda_min: 0.0,
            lambda_max: 1.0e-3,
            integral_max: f64::INFINITY,
            kinetic: 0.0,
        }
    }

    /// The gain of critical damping (A.10) for a battery of `e_cap` \[J\]
    /// and the time constant `tau` \[s\]: `k = 8·c·E_cap/τ` \[g/J\], with
    /// `c` = [`C_PI`].
    pub fn critical_gain(e_cap: f64, tau: f64) -> f64 {
        8.0 * C_PI * e_cap / tau
    }

    /// The default for a battery of `e_cap` \[J\]: critical damping (A.10) for
    /// `c` = [`C_PI`] and `τ` = [`TAU_PI`], `k = 8·c·E_cap/τ`, the SOE target
    /// lowered by the recoverable kinetic energy (`w_kin = 1`) and the
    /// integral term held within ±[`INTEGRAL_BAND`]·λ₀ (docs/controller.md
    /// gives the study behind these choices).
    pub fn critical(e_cap: f64) -> PiTuning {
        PiTuning {
            lambda_0: LAMBDA_0,
            k: PiTuning::critical_gain(e_cap, TAU_PI),
            tau: TAU_PI,
            lambda_min: 0.0,
            lambda_max: 1.0e-3,
            integral_max: INTEGRAL_BAND * LAMBDA_0,
            kinetic: 1.0,
        }
    }
}

/// Deceleration of the stop [`recoverable_soe`] assumes `a_b` \[m/s²\].
pub const A_BRAKE: f64 = 1.0;

/// Share of the battery a stop from speed `v` \[m/s\] at deceleration
/// `a_b` = [`A_BRAKE`] would recover, `ΔSOE_rec(v)` \[-\]:
///
/// ```text
/// ΔSOE_rec = [η_gm·η⁺·∫₀^v min(r·max(0, m·a_b − F_res(u))·u, P_rg) du/a_b − P_L·v/(η⁻·a_b)]⁺ / E_cap
/// F_res(u) = ½·ρ·C_d·A_d·u² + C_r·m·g                                   (2.4)–(2.5)
/// P_rg = min(P_em,max, P_b,max/η_gm)
/// ```
///
/// with `r` the regenerative share of braking (60 %), the machine that
/// recovers (MG2, else the ISG) and the loads' power drawn during the stop;
/// 0 for the conventional vehicle (no traction machine).
pub fn recoverable_soe(veh: &Vehicle, v: f64) -> f64 {
    let Some(mach) = veh.machine2.as_ref().or(veh.machine1.as_ref()) else {
        return 0.0;
    };
    if !v.is_finite() || v <= 0.0 {
        return 0.0;
    }
    let dt = &veh.drivetrain;
    let b = &veh.battery;
    let p_regen = mach.p_em_max.min(b.p_b_max / mach.eta_gm);
    let n = 200;
    let du = v / n as f64;
    let mut e = 0.0;
    for i in 0..n {
        let u = (i as f64 + 0.5) * du;
        let f_res = 0.5 * dt.rho * dt.c_d * dt.a_d * u * u + dt.c_r * dt.m * dt.g;
        let p_brake = (dt.m * A_BRAKE - f_res).max(0.0) * u;
        let p_mech = (veh.regen_fraction * p_brake).min(p_regen);
        e += p_mech * mach.eta_gm * b.eta_plus * du / A_BRAKE;
    }
    e -= veh.loads.p_l / b.eta_minus * v / A_BRAKE;
    e.max(0.0) / b.e_cap
}

/// A function of the vehicle speed tabulated every 0.25 m/s from 0 to
/// 60 m/s and interpolated linearly (speeds outside held at the ends), for
/// a per-step lookup of a closed form such as [`recoverable_soe`].
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedTable(Vec<f64>);

impl SpeedTable {
    /// Speed step \[m/s\].
    const DV: f64 = 0.25;
    /// Entries (0 to 60 m/s).
    const N: usize = 241;

    /// `f` tabulated.
    pub fn new(f: impl Fn(f64) -> f64) -> SpeedTable {
        SpeedTable((0..Self::N).map(|i| f(i as f64 * Self::DV)).collect())
    }

    /// The table at speed `v` \[m/s\] (NaN gives the value at 0).
    pub fn at(&self, v: f64) -> f64 {
        let t = &self.0;
        let x = if v > 0.0 {
            (v / Self::DV).min((t.len() - 1) as f64)
        } else {
            0.0
        };
        let i = (x as usize).min(t.len() - 2); // x ≥ 0: the cast floors
        t[i] + (t[i + 1] - t[i]) * (x - i as f64)
    }
}

/// An energy-management controller with its control model.
#[derive(Clone, Debug)]
pub struct Controller {
    model: Plant,
    pub kind: StrategyKind,
    /// Fixed incremental fuel cost of [`StrategyKind::Ecms`] `λ` \[g/J\].
    pub lambda: f64,
    pub pi: PiTuning,
    /// Battery-wear weight `μ` \[g/J\] of `½·μ·|P_s|` (3.117)–(3.118); 0: off.
    pub mu: f64,
    /// Fuel charged for starting the engine `m_start` \[g\], spread over the
    /// step the start happens in (the thesis' recommendation in 4.3.2 against
    /// frequent stop/start); 0 (off) reproduces the thesis' results.
    pub start_penalty: f64,
    /// Power demand management (conventional, (6.43)–(6.47)): the average
    /// power the flexible load must take above `P_L,min` \[W\] (0: PSM only,
    /// the loads take `P_L`). With it the controller sets `P_L_set` to the
    /// load power of least equivalent fuel in `[P_L,min(t), P_L,max]`, where
    /// `P_L,min(t)` rises by this average while the load's energy lags
    /// behind it (6.46)–(6.47).
    pub pdm_extra: f64,
    /// Energy the flexible load took above `P_L,min` so far \[J\], and the
    /// time it had \[s\] (6.46).
    pdm_energy: f64,
    pdm_time: f64,
    /// The load power of the last decision \[W\].
    decided_p_l: f64,
    /// Whether the engine ran in the last step taken.
    engine_was_on: bool,
    /// Whether the last decision started it (committed by [`Controller::advance`]).
    decided_on: bool,
    /// Restricts the engine-on modes to baseline (the thesis' BL+R+MO
    /// variant, Table 4.3).
    pub bl_r_mo_only: bool,
    /// Whether candidates that cannot win are screened out before the
    /// plant evaluates them — the S-HEV's engine powers
    /// (`Controller::series_powers`), the S/P-HEV's engine-on search where
    /// engine-off costs less than its floor
    /// ([`power_split::PowerSplitModel::cost_floor`]) — (the same decision;
    /// `false` for the tests that show it).
    screen: bool,
    /// Setpoints replayed by [`StrategyKind::Schedule`] (none: baseline).
    pub schedule: Option<Schedule>,
    /// Integral of the SOE error `∫e dt` \[s\].
    integral: f64,
    /// [`recoverable_soe`] of the control model's vehicle \[-\].
    rec_table: SpeedTable,
    /// The candidates of the step being decided (a buffer kept between
    /// steps; no state).
    candidates: Vec<Setpoints>,
    /// The candidates evaluated (a buffer as `candidates`).
    evals: Vec<Evaluated>,
    /// The floors of the control model's engine map for the S/P-HEV's
    /// engine-on search, derived once (none for another class).
    ps_floors: Option<Arc<power_split::MapFloors>>,
    /// The lower convex hulls of the S-HEV's e-line over the ranges of its
    /// table powers, derived once (`Controller::series_powers`; none for
    /// another class).
    series_hulls: Option<Arc<hull::RangeHulls>>,
}

/// Equivalent fuel rate charged per watt of unmet demand \[g/J\]: far above
/// any λ, so a candidate that leaves demand unmet never wins.
const UNMET_COST: f64 = 1.0e-2;

impl Controller {
    /// A controller whose control model is `vehicle`, with the engine map
    /// from `<data_dir>/engine/`.
    pub fn new(
        vehicle: Vehicle,
        data_dir: &Path,
        kind: StrategyKind,
    ) -> Result<Controller, String> {
        let e_cap = vehicle.battery.e_cap;
        let rec_table = SpeedTable::new(|v| recoverable_soe(&vehicle, v));
        let model = Plant::new(vehicle, data_dir)?;
        let ps_floors = (model.vehicle().class == VehicleClass::PowerSplitHev)
            .then(|| Arc::new(power_split::MapFloors::of(model.engine())));
        let series_hulls = (model.vehicle().class == VehicleClass::SeriesHev)
            .then(|| Controller::series_hulls_of(&model).map(Arc::new))
            .flatten();
        Ok(Controller {
            model,
            kind,
            lambda: LAMBDA_0,
            pi: PiTuning::critical(e_cap),
            mu: 0.0,
            start_penalty: 0.0,
            pdm_extra: 0.0,
            pdm_energy: 0.0,
            pdm_time: 0.0,
            decided_p_l: 0.0,
            engine_was_on: true,
            decided_on: true,
            bl_r_mo_only: false,
            screen: true,
            schedule: None,
            integral: 0.0,
            rec_table,
            candidates: Vec::with_capacity(64),
            evals: Vec::with_capacity(64),
            ps_floors,
            series_hulls,
        })
    }

    pub fn vehicle(&self) -> &Vehicle {
        self.model.vehicle()
    }

    /// The S/P-HEV's engine-on search on the control model (none for
    /// another class).
    fn power_split_model(&self) -> Option<power_split::PowerSplitModel<'_>> {
        let floors = self.ps_floors.as_deref()?;
        power_split::PowerSplitModel::of(self.model.vehicle(), self.model.engine(), floors)
    }

    /// The SOE the PI controller aims at for speed `v` \[m/s\]:
    /// `SOE_ref − w_kin·ΔSOE_rec(v)` ([`PiTuning`]).
    pub fn soe_target(&self, soe_ref: f64, v: f64) -> f64 {
        if self.pi.kinetic == 0.0 || !v.is_finite() || v <= 0.0 {
            return soe_ref;
        }
        soe_ref - self.pi.kinetic * self.rec_table.at(v)
    }

    /// The λ the next decision uses \[g/J\] at measurement `m`.
    pub fn lambda_hat(&self, m: &Measurement, soe_ref: f64) -> f64 {
        match self.kind {
            StrategyKind::Baseline | StrategyKind::Schedule => 0.0,
            StrategyKind::Ecms => self.lambda,
            StrategyKind::EcmsPi => {
                let e = self.soe_target(soe_ref, m.v) - m.soe;
                let p = &self.pi;
                (p.lambda_0 + p.k * e + p.k / p.tau * self.integral)
                    .clampf(p.lambda_min, p.lambda_max)
            }
        }
    }

    /// Advances the PI integrator over a step of `h` \[s\] (after the step was
    /// taken with the decision made at measurement `m`).
    pub fn advance(&mut self, m: &Measurement, soe_ref: f64, h: f64) {
        self.engine_was_on = self.decided_on;
        if self.pdm_extra > 0.0 && h > 0.0 {
            self.pdm_energy += (self.decided_p_l - self.model.vehicle().loads.p_l_min) * h;
            self.pdm_time += h;
        }
        if self.kind != StrategyKind::EcmsPi || h.is_nan() || h <= 0.0 || !m.soe.is_finite() {
            return;
        }
        let e = self.soe_target(soe_ref, m.v) - m.soe;
        let p = self.pi;
        let raw = p.lambda_0 + p.k * e + p.k / p.tau * self.integral;
        let saturated = (raw >= p.lambda_max && e > 0.0) || (raw <= p.lambda_min && e < 0.0);
        if !saturated {
            self.integral += e * h;
        }
        // Band on the integral term: |K_I·∫e dt| ≤ integral_max.
        let k_i = p.k / p.tau;
        if k_i > 0.0 && p.integral_max.is_finite() {
            let bound = p.integral_max.max(0.0) / k_i;
            self.integral = self.integral.clampf(-bound, bound);
        }
    }

    /// The integral state (for FMU state saving).
    pub fn integral(&self) -> f64 {
        self.integral
    }

    pub fn set_integral(&mut self, x: f64) {
        self.integral = x;
    }

    /// The control model's operating point of the coming step of length
    /// `h`, rebuilt from the measurements.
    fn demand(&self, m: &Measurement, h: f64) -> StepDemand {
        let dt = &self.model.vehicle().drivetrain;
        let ratio = if dt.g_r.len() == 1 {
            Some(dt.g_r[0])
        } else {
            dt.gear_ratio(m.gear)
        };
        let v_mean = match ratio {
            Some(r) if m.w_d > 0.0 => m.w_d / dt.omega(1.0, r),
            _ => 0.0,
        };
        StepDemand {
            h,
            distance: v_mean * h,
            v_mean,
            v_end: v_mean,
            e_d: m.p_d * h,
            p_d: m.p_d,
            gear: m.gear,
            ..StepDemand::default()
        }
    }

    fn cost(&self, r: &StepReport, lambda: f64) -> f64 {
        let f = &r.flows;
        self.cost_of(
            f.fuel_rate,
            f.p_s,
            f.p_unmet + f.p_unmet_load,
            r.engine_on,
            r.demand.h,
            lambda,
        )
    }

    /// The cost rate \[g/s\] of a step of length `h` \[s\] with fuel rate
    /// `fuel_rate` \[g/s\], internal battery power `p_s` \[W\] and unmet power
    /// `p_unmet` \[W\]: `f − λ P_s + ½ μ |P_s|` (3.118) plus the unmet power's
    /// and an engine start's charges.
    fn cost_of(
        &self,
        fuel_rate: f64,
        p_s: f64,
        p_unmet: f64,
        engine_on: bool,
        h: f64,
        lambda: f64,
    ) -> f64 {
        let start = if engine_on && !self.engine_was_on && h > 0.0 {
            self.start_penalty / h
        } else {
            0.0
        };
        fuel_rate - lambda * p_s + 0.5 * self.mu * p_s.abs() + UNMET_COST * p_unmet + start
    }

    /// The PDM load's energy above `P_L,min` and its time (for FMU state saving).
    pub fn pdm_state(&self) -> (f64, f64) {
        (self.pdm_energy, self.pdm_time)
    }

    pub fn set_pdm_state(&mut self, energy: f64, time: f64) {
        self.pdm_energy = energy;
        self.pdm_time = time;
    }

    /// Whether the engine ran in the last step taken (for FMU state saving).
    pub fn engine_was_on(&self) -> bool {
        self.engine_was_on
    }

    pub fn set_engine_was_on(&mut self, on: bool) {
        self.engine_was_on = on;
        self.decided_on = on;
    }

    /// Decides the setpoints of the coming step of length `h` \[s\].
    pub fn decide(&mut self, m: &Measurement, soe_ref: f64, h: f64) -> Decision {
        if self.kind == StrategyKind::Schedule {
            if let Some(sp) = self.schedule.as_ref().map(|s| s.at(m.t, m.p_l)) {
                return self.decide_given(m, h, sp);
            }
            return self.decide_baseline(m, h);
        }
        let lambda = self.lambda_hat(m, soe_ref);
        self.decide_with(m, h, lambda, self.kind == StrategyKind::Baseline)
    }

    /// The baseline decision (engine on, no battery power), whatever the
    /// strategy: the safe setpoints for unusable inputs.
    pub fn decide_baseline(&mut self, m: &Measurement, h: f64) -> Decision {
        self.decide_with(m, h, 0.0, true)
    }

    /// The decision of setpoints `sp` (a schedule's): what the control model
    /// expects of them.
    pub fn decide_given(&mut self, m: &Measurement, h: f64, sp: Setpoints) -> Decision {
        self.model.flexible_loads = self.pdm_extra > 0.0;
        self.model.e_s = self.model.vehicle().battery.e_s_of_soe(m.soe);
        let d = self.demand(m, h);
        let r = self.model.evaluate(&d, &sp);
        let c = self.cost(&r, 0.0);
        self.decision(sp, &r, c, 0.0, m.p_d)
    }

    /// Commits a decision: the engine state and load power it leaves.
    fn decision(
        &mut self,
        sp: Setpoints,
        r: &StepReport,
        cost: f64,
        lambda: f64,
        p_d: f64,
    ) -> Decision {
        self.decided_on = r.engine_on;
        self.decided_p_l = sp.p_l;
        Decision {
            setpoints: sp,
            mode: mode_of(self.model.vehicle().class, r, p_d),
            p_s: r.flows.p_s,
            fuel_rate: r.flows.fuel_rate,
            lambda,
            cost,
        }
    }

    fn decide_with(&mut self, m: &Measurement, h: f64, lambda: f64, baseline: bool) -> Decision {
        self.model.flexible_loads = self.pdm_extra > 0.0 && !baseline;
        self.model.e_s = self.model.vehicle().battery.e_s_of_soe(m.soe);
        let d = self.demand(m, h);
        let p_l = m.p_l;
        // The candidates' buffers are kept between steps (no allocation per step).
        let mut candidates = Candidates::new(std::mem::take(&mut self.candidates));
        let mut evals = std::mem::take(&mut self.evals);
        evals.clear();
        self.candidates_into(m, &d, lambda, baseline, &mut candidates);
        // What the candidates' evaluations share, found once.
        let model = self.model.evaluator(&d);
        match candidates.evaluated {
            None => model.evaluate_each(&candidates.list, |&sp, r| {
                evals.push(Evaluated {
                    sp,
                    cost: self.cost(&r, lambda),
                    r,
                })
            }),
            Some((e, report)) => {
                for &sp in &candidates.list {
                    let r = if e == sp { report } else { model.evaluate(&sp) };
                    evals.push(Evaluated {
                        sp,
                        cost: self.cost(&r, lambda),
                        r,
                    });
                }
            }
        }
        if self.model.vehicle().battery.beta > 0.0 && !baseline {
            self.stationary_points(&d, lambda, &mut evals);
        }
        // The first of the best, compared in place (the reports are large).
        let mut best = evals
            .iter()
            .reduce(|b, e| if e.beats(b) { e } else { b })
            .copied();
        if best.is_some_and(|b| b.short() > UNMET_TIE) {
            // Short of demand: the setpoints that deliver the most.
            let from = evals.len();
            self.most_delivery(&d, m, lambda, &mut evals);
            for e in &evals[from..] {
                if best.map_or(true, |b| e.beats(&b)) {
                    best = Some(*e);
                }
            }
        }
        self.candidates = candidates.list;
        self.evals = evals;
        let Some(best) = best else {
            let sp = Setpoints {
                engine_on: true,
                p_l,
                ..Setpoints::default()
            };
            return self.decision(sp, &StepReport::default(), 0.0, lambda, m.p_d);
        };
        let best = self.applied(&d, best, lambda);
        self.decision(best.sp, &best.r, best.cost, lambda, m.p_d)
    }

    /// The candidate setpoints of a step (see the module doc), appended to
    /// `out`, each class' from its own file (with the one the plant
    /// evaluated on the way, if any).
    fn candidates_into(
        &self,
        m: &Measurement,
        d: &StepDemand,
        lambda: f64,
        baseline: bool,
        out: &mut Candidates,
    ) {
        let v = self.model.vehicle();
        let s = Ask {
            m,
            d,
            lambda,
            baseline,
            p_l: m.p_l,
            p_pt: self.model.powertrain_share(m.p_d),
            engine_off_allowed: !baseline && v.class != VehicleClass::Conventional,
            restricted: baseline || self.bl_r_mo_only,
        };
        let class_candidates = match v.class {
            VehicleClass::Conventional => Controller::conventional_candidates,
            VehicleClass::SeriesHev => Controller::series_candidates,
            VehicleClass::ParallelHev => Controller::parallel_candidates,
            VehicleClass::PowerSplitHev => Controller::power_split_candidates,
        };
        class_candidates(self, &s, out);
        // Braking without regeneration: cheaper than recovering where the
        // wear charge ½μ exceeds λ (the value of what is stored).
        if s.engine_off_allowed && s.p_pt < 0.0 && self.mu > 2.0 * lambda {
            out.push(s.off(0.0, 0.0));
        }
    }

    /// Engine speed `ω` \[rad/s\] of a coupled engine in the step
    /// ([`Controller::crank_speed`]) and the power the wheels' share
    /// `p_pt` \[W\] takes from its crank \[W\]: `p_pt` with the clutch
    /// closed, its torque at idle speed while the clutch slips in a launch,
    /// none with the clutch open (the plant's crank).
    fn crank_load(&self, d: &StepDemand, p_pt: f64) -> (f64, f64) {
        let w = self.crank_speed(d);
        let p_crank = match self.model.gear_speed_of(d) {
            Some(wg) if wg >= self.model.engine().omega_idle() => p_pt,
            Some(wg) if p_pt > 0.0 && wg > 0.0 => p_pt / wg * w,
            _ => 0.0,
        };
        (w, p_crank)
    }

    /// Engine speed of a coupled engine in the step (idle below idle speed).
    fn crank_speed(&self, d: &StepDemand) -> f64 {
        let idle = self.model.engine().omega_idle();
        match self.model.gear_speed_of(d) {
            Some(w) if w >= idle => w.min(self.model.engine().omega_max()),
            _ => idle,
        }
    }
}

/// The mode a decision puts the vehicle in.
fn mode_of(class: VehicleClass, r: &StepReport, p_d: f64) -> Mode {
    let p_b = r.flows.p_b;
    if !r.engine_on {
        return if p_d < 0.0 { Mode::R } else { Mode::MO };
    }
    let tol = 1.0;
    let assisting = match class {
        VehicleClass::ParallelHev => r.p_em1 < -tol,
        VehicleClass::PowerSplitHev => r.p_em2 < -tol,
        _ => false,
    };
    if p_b > tol {
        Mode::C
    } else if p_b < -tol {
        if assisting && p_d > 0.0 {
            Mode::MA
        } else {
            Mode::PSM
        }
    } else {
        Mode::BL
    }
}

#[cfg(test)]
mod tests;
