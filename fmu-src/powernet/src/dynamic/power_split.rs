//! The series/parallel (power-split) HEV's forward drive train (thesis
//! 3.3, Fig. 3.12 for the components, 2.2.1 for the forward structure):
//! the engine on the carrier, MG1 on the sun, MG2 and the final drive on
//! the ring of the planetary set, then the shared [`Chassis`]. No clutch,
//! no gearbox: the driver stays in gear 1.
//!
//! # Equations of motion
//!
//! The planetary set is rigid, lossless and its planets' own inertia is
//! lumped into the carrier's, so with the kinematics (3.82) it has two
//! degrees of freedom, the engine (carrier) speed `ω_e` and the speed of
//! the shaft's input `ω_t`, the ring turning at `ω_r = i·ω_t` (`i = g_r·f_r`,
//! the final drive) and the sun at
//!
//! ```text
//! ω_s = (Z + 1)·ω_e − Z·ω_r                                   (3.82)
//! ```
//!
//! The kinetic energy of carrier + engine (`J_c`), sun + MG1 (`J_1`) and
//! ring + MG2 (`J_2`), `T = ½J_c ω_e² + ½J_1 ω_s² + ½J_2 ω_r²`, is
//! `½ωᵀMω` with `ω = (ω_e, ω_t)` and
//!
//! ```text
//! M = | J_c + (Z+1)²J_1     −(Z+1)·Z·i·J_1   |
//!     | −(Z+1)·Z·i·J_1      i²·(J_2 + Z²J_1) |   (+ J_t of the chassis)
//! ```
//!
//! and Lagrange's equations with the torques `τ_e` on the carrier, `τ_1`
//! on the sun and `τ_2` on the ring (each motoring positive) and the
//! shaft's torque `τ_s` against `ω_t` give
//!
//! ```text
//! M·dω/dt = (Q_e, Q_t)
//! Q_e = τ_e + (Z + 1)·τ_1                                     carrier
//! Q_t = i·(τ_2 − Z·τ_1) − τ_s                                 ring, through the final drive
//! dτ_x/dt = (τ_x,cmd − τ_x)/T_x,  x = e, 1, 2                  torque responses
//! ```
//!
//! In steady state (`M` → 0) they are the thesis' torque balance: `τ_1 =
//! −τ_e/(Z+1)` (3.88) and the ring torque `−Z·τ_1 = Z·τ_e/(Z+1)` (3.87).
//! The chassis takes the second row as its shaft's input: eliminating
//! `dω_e/dt` gives `(J_t + J_p)·dω_t/dt = τ_p − τ_s` with `J_p = M_22 −
//! M_12²/M_11` and `τ_p = i·(τ_2 − Z·τ_1) − (M_12/M_11)·Q_e`, then `dω_e/dt
//! = (Q_e − M_12·dω_t/dt)/M_11`. With the engine at rest its carrier is
//! held (below): `ω_e ≡ 0`, one degree of freedom, `J_p = M_22`, `τ_p =
//! i·(τ_2 − Z·τ_1)`; the hold brake at a standstill holds `ω_t ≡ 0` and
//! leaves `M_11·dω_e/dt = Q_e`. `M` is constant, so the implicit midpoint
//! rule changes `T` by exactly the sub-step times the torques' powers at
//! the midpoint (`τ_e ω_e + τ_1 ω_s + τ_2 ω_r − τ_s ω_t`) and the ledger closes.
//!
//! # Local control, once per sub-step
//!
//! * **Engine and MG1.** The plant turns the setpoints into the engine's
//!   operating point `(τ_op, ω_op)` of Table 3.1 at the step's start. The
//!   engine is commanded `τ_op` within `[τ_drag, τ_max]` and within what MG1
//!   can react; MG1's torque holds the engine speed at a reference that
//!   ramps to `ω_op` at most at `α_ref`: `τ_1 = (M_11·dω_ref/dt + K_P·e +
//!   K_I·∫e − τ_e)/(Z + 1)`, `e = ω_ref − ω_e`, `K_P = 2ω_n M_11`, `K_I =
//!   ω_n² M_11` (the engine torque fed forward through the planetary's
//!   torque ratio), within `±τ_1,max` and MG1's power limits at the sun's
//!   speed. A carrier at rest is spun up by the same loop with the fuel
//!   cut off; the engine fires at `k_fire·ω_idle`. Engine off: fuel cut,
//!   the reference ramps to 0, and below `ω_stop` the carrier is held at
//!   rest (a carrier lock; the kinetic energy the stop takes is the
//!   engine's friction, `e_set_stop`), MG1 idle.
//! * **MG2.** It closes the torque balance at the ring for the driver's
//!   force: `τ_2,cmd = F_req·w_r/i + Z·τ_1,cmd` within `τ_2,max`, its power
//!   limits and what the bus can give or take now. Braking (`F_req < 0`):
//!   the ring recovers `regen_fraction` of the braking torque, at most the
//!   setpoint's recovery over `ω_r` (the quasi-static rule), faded out near
//!   a standstill; the friction brakes take the rest, and whatever the
//!   ring pushes beyond the driver's force when MG2 is at a limit.

use super::chassis::{idx, smooth_sign, Chassis, Dissipation, Loads};
use super::conventional::visit_bool;
use super::driver::{Driver, Observation};
use super::midpoint;
use super::nimh_bus::BusLimits;
use super::powertrain::cut_fuel;
use crate::engine::{EngineMap, H_F};
use crate::machine::ElectricMachine;
use crate::numeric::SMALL;
use crate::planetary::Planetary;

/// Index of the engine (carrier) speed `ω_e` \[rad/s\].
pub const W_E: usize = idx::N;
/// Index of the engine torque `τ_e` \[N·m\].
pub const TAU_E: usize = idx::N + 1;
/// Index of MG1's torque on the sun `τ_1` \[N·m\], motoring positive.
pub const TAU_1: usize = idx::N + 2;
/// Index of MG2's torque on the ring `τ_2` \[N·m\], motoring positive.
pub const TAU_2: usize = idx::N + 3;
/// Number of states.
pub const N: usize = idx::N + 4;
/// Number of the speeds and the shaft's twist and slip (the states before
/// the torques), which Newton's method solves for.
const M: usize = idx::N + 1;

/// The speed loop's integral is held within `±INTEGRAL_MAX` \[rad\]
/// (anti-windup, our choice as the series set's).
const INTEGRAL_MAX: f64 = 20.0;

/// The power-split powertrain's parameters (all our choice; `docs/dynamic.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerSplitParams {
    /// Inertia of engine, flywheel and carrier `J_c` \[kg·m²\].
    pub j_c: f64,
    /// Inertia of sun and MG1's rotor `J_1` \[kg·m²\].
    pub j_1: f64,
    /// Inertia of ring and MG2's rotor `J_2` \[kg·m²\].
    pub j_2: f64,
    /// Engine torque time constant `T_e` \[s\].
    pub t_e: f64,
    /// MG1 torque time constant `T_1` \[s\].
    pub t_1: f64,
    /// MG2 torque time constant `T_2` \[s\].
    pub t_2: f64,
    /// MG1 torque limit `τ_1,max` \[N·m\], both directions.
    pub tau_1_max: f64,
    /// MG2 torque limit `τ_2,max` \[N·m\], both directions.
    pub tau_2_max: f64,
    /// Bandwidth of the engine-speed loop `ω_n` \[rad/s\].
    pub omega_n: f64,
    /// Largest rate of the engine-speed reference `α_ref` \[rad/s²\].
    pub alpha_ref: f64,
    /// Speed at which the engine fires, against idle `k_fire` \[-\].
    pub k_fire: f64,
    /// Speed below which a carrier spinning down is held `ω_stop` \[rad/s\].
    pub omega_stop: f64,
}

impl Default for PowerSplitParams {
    /// `J_c = 0.11 kg·m²` (ADVISOR's `fc_inertia` of 0.1 and 0.01 of
    /// carrier and planets), `J_1 = 0.03 kg·m²`, `J_2 = 0.05 kg·m²`,
    /// `T_e = 0.1 s`, `T_1 = T_2 = 15 ms`, `τ_1,max = 150 N·m`, `τ_2,max =
    /// 400 N·m`, `ω_n = 10 rad/s`, `α_ref = 200 rad/s²`, `k_fire = 0.8`,
    /// `ω_stop = 10 rad/s`: our choices.
    fn default() -> Self {
        PowerSplitParams {
            j_c: 0.11,
            j_1: 0.03,
            j_2: 0.05,
            t_e: 0.1,
            t_1: 0.015,
            t_2: 0.015,
            tau_1_max: 150.0,
            tau_2_max: 400.0,
            omega_n: 10.0,
            alpha_ref: 200.0,
            k_fire: 0.8,
            omega_stop: 10.0,
        }
    }
}

/// Energies since the start \[J\] (fuel also in g): every flow of the
/// power-split drive train.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PowerSplitLedger {
    /// Fuel energy `H_f·m_f`.
    pub e_fuel: f64,
    /// Fuel mass \[g\].
    pub m_fuel: f64,
    /// Engine work `∫τ_e·ω_e`.
    pub w_e: f64,
    /// MG1's mechanical output to the sun `∫τ_1·ω_s` (negative generating).
    pub w_mg1: f64,
    /// MG1's electric output to the bus `∫P_e1` (negative motoring).
    pub e_mg1: f64,
    /// MG1 loss.
    pub e_mg1_loss: f64,
    /// MG2's mechanical output to the ring `∫τ_2·ω_r` (negative generating).
    pub w_mg2: f64,
    /// MG2's electric output to the bus `∫P_e2` (negative motoring).
    pub e_mg2: f64,
    /// MG2 loss.
    pub e_mg2_loss: f64,
    /// Kinetic energy taken when the carrier is locked (engine friction).
    pub e_set_stop: f64,
    /// Drive-shaft damper loss.
    pub e_shaft: f64,
    /// Tire slip.
    pub e_tire: f64,
    /// Rolling resistance.
    pub e_roll: f64,
    /// Friction brakes, with the hold brake's stops.
    pub e_brake: f64,
    /// Air drag.
    pub e_aero: f64,
    /// Climbing (potential energy).
    pub e_slope: f64,
    /// Kinetic and spring energy at the start.
    pub e_stored_0: f64,
}

impl PowerSplitLedger {
    /// The engine's loss `E_fuel − W_e` \[J\].
    pub fn e_engine_loss(&self) -> f64 {
        self.e_fuel - self.w_e
    }

    /// Visits every field in one order.
    pub fn visit(&mut self, f: &mut dyn FnMut(&mut f64)) {
        for x in [
            &mut self.e_fuel,
            &mut self.m_fuel,
            &mut self.w_e,
            &mut self.w_mg1,
            &mut self.e_mg1,
            &mut self.e_mg1_loss,
            &mut self.w_mg2,
            &mut self.e_mg2,
            &mut self.e_mg2_loss,
            &mut self.e_set_stop,
            &mut self.e_shaft,
            &mut self.e_tire,
            &mut self.e_roll,
            &mut self.e_brake,
            &mut self.e_aero,
            &mut self.e_slope,
            &mut self.e_stored_0,
        ] {
            f(x);
        }
    }
}

/// What the plant asks of the drive train over a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PowerSplitCommand {
    /// Engine running `S`.
    pub engine_on: bool,
    /// The engine's operating point: torque `τ_op` \[N·m\] and speed `ω_op` \[rad/s\].
    pub tau_op: f64,
    pub omega_op: f64,
    /// The ring's largest recovery in braking \[W\], ≥ 0 (`∞`: the whole
    /// share of (3.105)).
    pub p_regen: f64,
}

/// A sub-step's electric energies \[J\], bus-positive.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SubStep {
    /// MG1's and MG2's electric outputs.
    pub e_1: f64,
    pub e_2: f64,
}

/// What one sub-step holds constant.
#[derive(Clone, Copy, Debug)]
struct Held {
    tau_cmd: f64,
    tau_1_cmd: f64,
    tau_2_cmd: f64,
    fuel: bool,
    set_held: bool,
    held: bool,
    alpha: f64,
    tau_br: f64,
}

/// The flows at a state \[W\] (summed over a sub-step: \[J\], fuel \[g\]).
#[derive(Clone, Copy, Debug, Default)]
struct Flows {
    fuel_rate: f64,
    p_e: f64,
    p_1: f64,
    p_1e: f64,
    p_2: f64,
    p_2e: f64,
    chassis: Dissipation,
}

impl Flows {
    fn add(&mut self, f: &Flows, dt: f64) {
        self.fuel_rate += f.fuel_rate * dt;
        self.p_e += f.p_e * dt;
        self.p_1 += f.p_1 * dt;
        self.p_1e += f.p_1e * dt;
        self.p_2 += f.p_2 * dt;
        self.p_2e += f.p_2e * dt;
        let (a, b) = (&mut self.chassis, &f.chassis);
        a.p_shaft += b.p_shaft * dt;
        a.p_tire += b.p_tire * dt;
        a.p_roll += b.p_roll * dt;
        a.p_brake += b.p_brake * dt;
        a.p_aero += b.p_aero * dt;
        a.p_slope += b.p_slope * dt;
    }
}

/// The power-split HEV's forward drive train.
#[derive(Clone, Debug)]
pub struct PowerSplitDynamic {
    pub chassis: Chassis,
    pub map: EngineMap,
    pub pg: Planetary,
    pub mg1: ElectricMachine,
    pub mg2: ElectricMachine,
    /// Share of a braking request the ring may recover (3.105) \[-\].
    pub regen_fraction: f64,
    pub p: PowerSplitParams,
    pub driver: Driver,
    /// Continuous state.
    pub x: [f64; N],
    /// Whether the hold brake keeps the car at rest.
    pub held: bool,
    /// Whether the carrier is held at rest.
    pub set_held: bool,
    /// Whether the engine has fired (runs on fuel).
    pub fired: bool,
    /// The engine-speed reference `ω_ref` \[rad/s\].
    pub omega_ref: f64,
    /// The speed loop's integral `∫e dt` \[rad\].
    integral: f64,
    /// Whether MG2's traction was held within a limit since the flag was
    /// last cleared.
    pub mg2_limited: bool,
    pub ledger: PowerSplitLedger,
    /// Time \[s\].
    pub t: f64,
}

impl PowerSplitDynamic {
    /// A car at rest with the carrier held and the engine off.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        chassis: Chassis,
        map: EngineMap,
        pg: Planetary,
        mg1: ElectricMachine,
        mg2: ElectricMachine,
        regen_fraction: f64,
        p: PowerSplitParams,
        driver: Driver,
    ) -> Self {
        let mut s = PowerSplitDynamic {
            chassis,
            map,
            pg,
            mg1,
            mg2,
            regen_fraction,
            p,
            driver,
            x: [0.0; N],
            held: true,
            set_held: true,
            fired: false,
            omega_ref: 0.0,
            integral: 0.0,
            mg2_limited: false,
            ledger: PowerSplitLedger::default(),
            t: 0.0,
        };
        s.ledger.e_stored_0 = s.stored_energy();
        s
    }

    /// The final drive `i = g_r·f_r` \[-\].
    pub fn ratio(chassis: &Chassis) -> f64 {
        chassis.dt.gear_ratio(1).unwrap_or(1.0) * chassis.dt.f_r
    }

    /// The inertia matrix' entries `(M_11, M_12, M_22)` \[kg·m²\] (module
    /// doc; `M_22` without the chassis' `J_t`).
    pub fn inertia(chassis: &Chassis, z: f64, p: &PowerSplitParams) -> (f64, f64, f64) {
        let i = Self::ratio(chassis);
        (
            p.j_c + (z + 1.0) * (z + 1.0) * p.j_1,
            -(z + 1.0) * z * i * p.j_1,
            i * i * (p.j_2 + z * z * p.j_1),
        )
    }

    /// Equivalent mass for the driver's feed-forward \[kg\]: the chassis'
    /// `m_eq` with the ring side's `M_22` (the engine speed held) reflected
    /// to the wheels.
    pub fn m_eq(chassis: &Chassis, z: f64, p: &PowerSplitParams) -> f64 {
        let w_r = chassis.dt.w_r;
        chassis.m_eq() + Self::inertia(chassis, z, p).2 / (w_r * w_r)
    }

    /// Ring (and MG2) speed `ω_r = i·ω_t` \[rad/s\].
    pub fn omega_r(&self) -> f64 {
        Self::ratio(&self.chassis) * self.x[idx::W_T]
    }

    /// Sun (MG1) speed `ω_s` \[rad/s\] (3.82).
    pub fn omega_s(&self) -> f64 {
        self.pg.omega_sun(self.x[W_E], self.omega_r())
    }

    /// Kinetic and spring energy of the whole drive train, `½ωᵀMω` and the
    /// chassis' \[J\].
    pub fn stored_energy(&self) -> f64 {
        let (m11, m12, m22) = Self::inertia(&self.chassis, self.pg.z, &self.p);
        let (w_e, w_t) = (self.x[W_E], self.x[idx::W_T]);
        self.chassis.stored_energy(&self.x)
            + 0.5 * m11 * w_e * w_e
            + m12 * w_e * w_t
            + 0.5 * m22 * w_t * w_t
    }

    fn derivatives(&self, x: &[f64; N], h: &Held, dx: &mut [f64; N]) {
        let i = Self::ratio(&self.chassis);
        let z = self.pg.z;
        let (m11, m12, m22) = Self::inertia(&self.chassis, z, &self.p);
        let q_e = x[TAU_E] + (z + 1.0) * x[TAU_1];
        let tau_ring = i * (x[TAU_2] - z * x[TAU_1]);
        let loads = |tau_p: f64, j_p: f64| Loads {
            tau_p,
            j_p,
            tau_br: h.tau_br,
            alpha: h.alpha,
        };
        if h.held {
            dx[..idx::N].fill(0.0);
            dx[W_E] = if h.set_held { 0.0 } else { q_e / m11 };
        } else if h.set_held {
            self.chassis.derivatives(x, &loads(tau_ring, m22), dx);
            dx[W_E] = 0.0;
        } else {
            let l = loads(tau_ring - m12 / m11 * q_e, m22 - m12 * m12 / m11);
            self.chassis.derivatives(x, &l, dx);
            dx[W_E] = (q_e - m12 * dx[idx::W_T]) / m11;
        }
        dx[TAU_E] = (h.tau_cmd - x[TAU_E]) / self.p.t_e;
        dx[TAU_1] = (h.tau_1_cmd - x[TAU_1]) / self.p.t_1;
        dx[TAU_2] = (h.tau_2_cmd - x[TAU_2]) / self.p.t_2;
    }

    fn flows(&self, x: &[f64; N], h: &Held) -> Flows {
        let w_e = x[W_E];
        let w_r = Self::ratio(&self.chassis) * x[idx::W_T];
        let w_s = self.pg.omega_sun(w_e, w_r);
        let (p_1, p_2) = (x[TAU_1] * w_s, x[TAU_2] * w_r);
        let mut f = Flows {
            fuel_rate: if h.fuel {
                self.map.fuel_rate(x[TAU_E], w_e)
            } else {
                0.0
            },
            p_e: x[TAU_E] * w_e,
            p_1,
            // P_em is generator-positive: −τ·ω.
            p_1e: self.mg1.p_e_of_p_em(-p_1),
            p_2,
            p_2e: self.mg2.p_e_of_p_em(-p_2),
            ..Flows::default()
        };
        if !h.held {
            let l = Loads {
                tau_br: h.tau_br,
                alpha: h.alpha,
                ..Loads::default()
            };
            f.chassis = self.chassis.dissipation(x, &l);
        }
        f
    }

    /// MG1's torque range at sun speed `w_s` \[rad/s\] \[N·m\]: `±τ_1,max`
    /// and the power limits, `P_em1 = −τ_1·ω_s` within `[P_em,min, P_em,max]`.
    fn tau_1_range(&self, w_s: f64) -> (f64, f64) {
        let m = self.p.tau_1_max;
        if w_s.abs() <= SMALL {
            return (-m, m);
        }
        let (a, b) = (-self.mg1.p_em_max / w_s, -self.mg1.p_em_min / w_s);
        ((-m).max(a.min(b)), m.min(a.max(b)))
    }

    /// The engine's and MG1's local control for a sub-step of `dt`:
    /// `(τ_cmd, τ_1,cmd, fuel)`.
    fn mg1_control(&mut self, cmd: &PowerSplitCommand, dt: f64) -> (f64, f64, bool) {
        let w_e = self.x[W_E];
        let z = self.pg.z;
        let idle = self.map.omega_idle();
        let (m11, _, _) = Self::inertia(&self.chassis, z, &self.p);
        let (k_p, k_i) = (
            2.0 * self.p.omega_n * m11,
            self.p.omega_n * self.p.omega_n * m11,
        );
        let (lo, hi) = self.tau_1_range(self.omega_s());
        let drag = self.map.tau_drag(w_e);
        let (target, firing) = if cmd.engine_on {
            if self.set_held {
                self.set_held = false;
                (self.omega_ref, self.integral) = (0.0, 0.0);
            }
            if !self.fired && w_e >= self.p.k_fire * idle {
                self.fired = true;
            }
            (cmd.omega_op, self.fired)
        } else {
            self.fired = false;
            if self.set_held {
                return (0.0, 0.0, false);
            }
            // The engine coasts down on its friction at least as fast as
            // the reference: the reference follows it down.
            self.omega_ref = self.omega_ref.min(w_e.max(0.0));
            self.integral = self.integral.min(0.0);
            (0.0, false)
        };
        let step = (target - self.omega_ref).clamp(-self.p.alpha_ref * dt, self.p.alpha_ref * dt);
        self.omega_ref += step;
        let e = self.omega_ref - w_e;
        self.integral = (self.integral + e * dt).clamp(-INTEGRAL_MAX, INTEGRAL_MAX);
        let q_want = m11 * step / dt + k_p * e + k_i * self.integral;
        let (tau_cmd, fuel) = if firing {
            // Within the map and what MG1 can react (τ_1 = −τ_e/(Z+1) ≥
            // lo), less what the loop wants to slow the engine by: at
            // MG1's limit the engine's torque gives way, or an engine
            // above its reference would stay there.
            let top = self.map.tau_max(w_e).min(q_want.min(0.0) - (z + 1.0) * lo);
            let tau = cmd.tau_op.min(top).max(drag);
            (tau, tau > drag + SMALL)
        } else {
            (drag, false)
        };
        let mut tau_1 = (q_want - self.x[TAU_E]) / (z + 1.0);
        if !cmd.engine_on {
            // Stopping, MG1 only slows the carrier (never holds it up).
            tau_1 = tau_1.min(0.0);
        }
        (tau_cmd, tau_1.clamp(lo, hi), fuel)
    }

    /// MG2's torque command and the friction brakes' torque for force
    /// request `f_req` \[N\] with MG1 at `tau_1` \[N·m\] giving `p_e1` \[W\]
    /// to the bus.
    fn mg2_control(
        &mut self,
        f_req: f64,
        tau_1: f64,
        cmd: &PowerSplitCommand,
        bus: &BusLimits,
        p_e1: f64,
    ) -> (f64, f64) {
        let i = Self::ratio(&self.chassis);
        let z = self.pg.z;
        let w = self.omega_r().abs().max(SMALL);
        let mg2 = &self.mg2;
        // MG2's generator-positive mechanical power within its limits and
        // what the bus can take (+) or give (−) with MG1 and the loads.
        let p_e2_lo = bus.p_b_lo + bus.p_l - p_e1;
        let p_e2_hi = bus.p_b_hi + bus.p_l - p_e1;
        let pm_lo = mg2.p_em_min.max(mg2.p_em_of_p_e(p_e2_lo.min(0.0)));
        let pm_hi = mg2.p_em_max.min(mg2.p_em_of_p_e(p_e2_hi.max(0.0)));
        let t_lo = (-self.p.tau_2_max).max(-pm_hi / w);
        let t_hi = self.p.tau_2_max.min(-pm_lo / w);
        let tau_w = f_req * self.chassis.dt.w_r;
        if f_req >= 0.0 {
            let want = tau_w / i + z * tau_1;
            let tau_2 = want.clamp(t_lo, t_hi);
            self.mg2_limited |= tau_2 < want;
            // What the ring pushes beyond the request goes to the brakes.
            let excess = i * (tau_2 - z * tau_1) - tau_w;
            (tau_2, excess.max(0.0))
        } else {
            let brake = -tau_w;
            // No recovery against the motion near a standstill.
            let ahead = smooth_sign(self.x[idx::W_T], self.chassis.p.omega_eps).max(0.0);
            let regen = ahead * (self.regen_fraction * brake / i).min(cmd.p_regen / w);
            let tau_2 = (z * tau_1 - regen).clamp(t_lo, t_hi);
            (tau_2, (brake + i * (tau_2 - z * tau_1)).max(0.0))
        }
    }

    /// One sub-step of `dt` \[s\]: `reference(t)` gives `(v_ref, α, _)`;
    /// returns the machines' electric energies for the bus.
    pub fn sub_step(
        &mut self,
        dt: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        cmd: &PowerSplitCommand,
        bus: &BusLimits,
    ) -> SubStep {
        let t = self.t;
        let (v_ref, alpha, _) = reference(t);
        let (v_ahead, alpha_ahead, _) = reference(t + self.driver.params.t_preview);
        let obs = Observation {
            t,
            v: self.x[idx::V],
            v_ref,
            v_ref_ahead: v_ahead,
            f_res: self.chassis.dt.force(v_ahead, 0.0, alpha_ahead),
            gear_ref: 1,
            clutch_locked: true,
            ..Observation::default()
        };
        let c = self.driver.command(&obs, dt);
        if c.hold && self.x[idx::V].abs() < self.driver.params.v_stop {
            if !self.held {
                // The ring's impulse keeps the carrier's momentum
                // `M_11·ω_e + M_12·ω_t`.
                let before = self.stored_energy();
                let (m11, m12, _) = Self::inertia(&self.chassis, self.pg.z, &self.p);
                if !self.set_held {
                    self.x[W_E] += m12 / m11 * self.x[idx::W_T];
                }
                self.x[..idx::N].fill(0.0);
                self.ledger.e_brake += before - self.stored_energy();
                self.held = true;
            }
        } else {
            self.held = false;
        }
        let (tau_cmd, tau_1_cmd, fuel) = self.mg1_control(cmd, dt);
        let p_e1 = self.mg1.p_e_of_p_em(-tau_1_cmd * self.omega_s());
        let (tau_2_cmd, mut tau_br) = self.mg2_control(c.f_req, tau_1_cmd, cmd, bus, p_e1);
        if c.hold {
            tau_br = tau_br.max(self.chassis.hold_torque());
        }
        let held = Held {
            tau_cmd,
            tau_1_cmd,
            tau_2_cmd,
            fuel,
            set_held: self.set_held,
            held: self.held,
            alpha,
            tau_br,
        };
        if !fuel {
            cut_fuel(&mut self.x[TAU_E], tau_cmd);
        }
        let x0 = self.x;
        let (x1, f) = midpoint::in_pieces(|pieces| self.integrate(&x0, dt, pieces, &held));
        let l = &mut self.ledger;
        l.m_fuel += f.fuel_rate;
        l.e_fuel += f.fuel_rate * H_F;
        l.w_e += f.p_e;
        l.w_mg1 += f.p_1;
        l.e_mg1 += f.p_1e;
        l.e_mg1_loss += -f.p_1 - f.p_1e;
        l.w_mg2 += f.p_2;
        l.e_mg2 += f.p_2e;
        l.e_mg2_loss += -f.p_2 - f.p_2e;
        let c = &f.chassis;
        l.e_shaft += c.p_shaft;
        l.e_tire += c.p_tire;
        l.e_roll += c.p_roll;
        l.e_brake += c.p_brake;
        l.e_aero += c.p_aero;
        l.e_slope += c.p_slope;
        self.x = x1;
        self.t = t + dt;
        // A carrier spinning down is locked below ω_stop.
        if !cmd.engine_on && !self.set_held && self.x[W_E] < self.p.omega_stop {
            // The lock's impulse keeps the shaft input's momentum
            // `M_12·ω_e + (J_t + M_22)·ω_t` (the car held: no momentum).
            let before = self.stored_energy();
            let (_, m12, m22) = Self::inertia(&self.chassis, self.pg.z, &self.p);
            if !self.held {
                self.x[idx::W_T] += m12 * self.x[W_E] / (self.chassis.p.j_t + m22);
            }
            self.x[W_E] = 0.0;
            self.ledger.e_set_stop += before - self.stored_energy();
            self.set_held = true;
        }
        SubStep {
            e_1: f.p_1e,
            e_2: f.p_2e,
        }
    }

    /// `x0` over `dt` in `pieces` equal midpoint steps under `h`: the end
    /// state, whether every Newton solve converged, and the flows'
    /// energies (each at its piece's midpoint).
    fn integrate(
        &self,
        x0: &[f64; N],
        dt: f64,
        pieces: usize,
        h: &Held,
    ) -> ([f64; N], bool, Flows) {
        let d = dt / pieces as f64;
        let (mut x, mut all_ok, mut e) = (*x0, true, Flows::default());
        let cmds = [
            (TAU_E, h.tau_cmd, self.p.t_e),
            (TAU_1, h.tau_1_cmd, self.p.t_1),
            (TAU_2, h.tau_2_cmd, self.p.t_2),
        ];
        for _ in 0..pieces {
            // The torque responses do not depend on the speeds: their
            // midpoint step is explicit, and Newton solves the speeds alone
            // (`M` states) with the torques at their midpoint.
            let mut mid = x;
            let mut x1 = x;
            for (k, cmd, tc) in cmds {
                let r = 0.5 * d / tc;
                x1[k] = (x[k] * (1.0 - r) + 2.0 * r * cmd) / (1.0 + r);
                mid[k] = 0.5 * (x[k] + x1[k]);
            }
            let y0: [f64; M] = std::array::from_fn(|k| x[k]);
            let (y1, ok) = midpoint::step(
                &y0,
                d,
                |y, dy| {
                    let mut s = mid;
                    s[..M].copy_from_slice(y);
                    let mut ds = [0.0; N];
                    self.derivatives(&s, h, &mut ds);
                    dy.copy_from_slice(&ds[..M]);
                },
                &mut midpoint::Effort::default(),
            );
            all_ok &= ok;
            x1[..M].copy_from_slice(&y1);
            for k in 0..M {
                mid[k] = 0.5 * (x[k] + x1[k]);
            }
            e.add(&self.flows(&mid, h), d);
            x = x1;
        }
        (x, all_ok, e)
    }

    /// Visits every state of the drive train and its driver in one order.
    pub fn visit_state(&mut self, f: &mut dyn FnMut(&mut f64)) {
        for x in self.x.iter_mut() {
            f(x);
        }
        visit_bool(&mut self.held, f);
        visit_bool(&mut self.set_held, f);
        visit_bool(&mut self.fired, f);
        visit_bool(&mut self.mg2_limited, f);
        f(&mut self.omega_ref);
        f(&mut self.integral);
        self.ledger.visit(f);
        f(&mut self.t);
        self.driver.visit_state(f);
    }

    /// Residual of the mechanical balance \[J\]: the engine's, MG1's and
    /// MG2's work less every loss and the change of stored energy.
    pub fn residual(&self) -> f64 {
        let l = &self.ledger;
        l.w_e + l.w_mg1 + l.w_mg2
            - (self.stored_energy() - l.e_stored_0)
            - l.e_set_stop
            - l.e_shaft
            - l.e_tire
            - l.e_roll
            - l.e_brake
            - l.e_aero
            - l.e_slope
    }
}
