//! The series HEV's forward drive train (thesis 3.1 and Fig. 3.1 for the
//! components, 2.2.1 for the forward structure): the engine–generator set
//! on one shaft, MG2 on the drive train through the single fixed
//! reduction, then the shared [`Chassis`]. No clutch, no gearbox: the
//! driver stays in gear 1.
//!
//! ```text
//! dτ_e/dt = (τ_cmd − τ_e)/T_e                                 engine torque response
//! (J_e + J_gen)·dω_e/dt = τ_e − τ_gen                         engine–generator shaft
//! dτ_m/dt = (τ_m,cmd − τ_m)/T_m                               MG2 torque response
//! (J_t + i²·J_m)·dω_t/dt = i·τ_m − τ_s,  i = g_r·f_r,  ω_m = i·ω_t    MG2 on the shaft's input
//! ```
//!
//! The reduction is lossless: the quasi-static MG2 efficiency of (2.9)
//! lumps the drive's losses, which a gear loss here would count twice.
//!
//! Local control, once per sub-step:
//!
//! * **Genset.** With the engine on, the e-line's point for the setpoint
//!   `P_mg` (3.8), `(τ_op, ω_op)`, gives the engine's command `τ_cmd = τ_op`
//!   (within `[τ_drag, τ_max]` at the shaft's speed) and the speed
//!   reference, which ramps to `ω_op` at most at `α_ref`; the generator's
//!   torque holds the speed: `τ_gen = τ_e − J_set·dω_ref/dt − K_P·e − K_I·∫e`,
//!   `e = ω_ref − ω_e`, with the gains of a critically damped loop of
//!   bandwidth `ω_n` (`K_P = 2ω_n J_set`, `K_I = ω_n² J_set`). A set at rest
//!   is cranked by the generator at `τ_crank` with the fuel cut off until it
//!   turns at `k_fire·ω_idle`. With the engine off the fuel is cut off, the
//!   generator brakes the set (`τ_gen = K_P·ω_e ≥ 0`), and below `ω_stop`
//!   it is held at rest (the kinetic energy left goes to the engine's
//!   friction, `e_set_stop`).
//! * **MG2.** A force request `F_req ≥ 0` asks `τ_m,cmd = F_req·w_r/i` within
//!   MG2's limits: `τ_m,max`, its power limits `P_em,min`, `P_em,max` over
//!   `ω_m`, and what the bus can give or take now. Braking (`F_req < 0`):
//!   MG2 recovers `regen_fraction` of the braking torque, at most the
//!   setpoint `P_em2` and its limits (the quasi-static rule of
//!   `Plant::series_p_em2`, per sub-step); the friction brakes take the rest.

use super::chassis::{idx, smooth_sign, Chassis, Dissipation, Loads};
use super::conventional::visit_bool;
use super::driver::{Driver, Observation};
use super::midpoint;
use super::powertrain::cut_fuel;
use crate::engine::{ELine, EngineMap, H_F};
use crate::machine::{ElectricMachine, Generator};
use crate::numeric::SMALL;

/// Index of the engine–generator shaft's speed `ω_e` \[rad/s\].
pub const W_E: usize = idx::N;
/// Index of the engine torque `τ_e` \[N·m\].
pub const TAU_E: usize = idx::N + 1;
/// Index of MG2's torque `τ_m` \[N·m\] at its rotor, motoring positive.
pub const TAU_M: usize = idx::N + 2;
/// Number of states.
pub const N: usize = idx::N + 3;

/// The speed loop's integral is held within `±INTEGRAL_MAX` \[rad\]
/// (anti-windup, our choice: ±300 N·m of `K_I·∫e` at the defaults).
const INTEGRAL_MAX: f64 = 20.0;

/// The series powertrain's parameters (all our choice; `docs/dynamic.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeriesParams {
    /// Engine crankshaft and flywheel inertia `J_e` \[kg·m²\].
    pub j_e: f64,
    /// Generator rotor inertia `J_gen` \[kg·m²\].
    pub j_gen: f64,
    /// MG2 rotor inertia `J_m` \[kg·m²\].
    pub j_m: f64,
    /// Engine torque time constant `T_e` \[s\].
    pub t_e: f64,
    /// MG2 torque time constant `T_m` \[s\].
    pub t_m: f64,
    /// MG2 torque limit `τ_m,max` \[N·m\], both directions.
    pub tau_m_max: f64,
    /// Generator torque limit `τ_gen,max` \[N·m\], both directions.
    pub tau_gen_max: f64,
    /// Bandwidth of the set's speed loop `ω_n` \[rad/s\].
    pub omega_n: f64,
    /// Largest rate of the set's speed reference `α_ref` \[rad/s²\].
    pub alpha_ref: f64,
    /// Generator torque cranking the set `τ_crank` \[N·m\].
    pub tau_crank: f64,
    /// Speed at which the engine fires, against idle `k_fire` \[-\].
    pub k_fire: f64,
    /// Speed below which a set spinning down is held at rest `ω_stop` \[rad/s\].
    pub omega_stop: f64,
}

impl Default for SeriesParams {
    /// `J_e = 0.1 kg·m²` (ADVISOR's `fc_inertia`), `J_gen = 0.05 kg·m²`,
    /// `J_m = 0.05 kg·m²`, `T_e = 0.1 s` (as the conventional engine),
    /// `T_m = 15 ms` (a vector-controlled machine's current loop and
    /// inverter), `τ_m,max = 400 N·m` (the Prius THS II MG2 of 50 kW),
    /// `τ_gen,max = 200 N·m` (twice the 50 kW engine's peak torque),
    /// `ω_n = 10 rad/s`, `α_ref = 200 rad/s²`, `τ_crank = 40 N·m`,
    /// `k_fire = 0.8`, `ω_stop = 10 rad/s`: our choices.
    fn default() -> Self {
        SeriesParams {
            j_e: 0.1,
            j_gen: 0.05,
            j_m: 0.05,
            t_e: 0.1,
            t_m: 0.015,
            tau_m_max: 400.0,
            tau_gen_max: 200.0,
            omega_n: 10.0,
            alpha_ref: 200.0,
            tau_crank: 40.0,
            k_fire: 0.8,
            omega_stop: 10.0,
        }
    }
}

/// Energies since the start \[J\] (fuel also in g): every flow of the
/// series drive train.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SeriesLedger {
    /// Fuel energy `H_f·m_f`.
    pub e_fuel: f64,
    /// Fuel mass \[g\].
    pub m_fuel: f64,
    /// Engine work `∫τ_e·ω_e`.
    pub w_e: f64,
    /// Generator's mechanical input `∫τ_gen·ω_e` (negative while cranking).
    pub w_gen: f64,
    /// Generator's electric output `∫P_e,gen`.
    pub e_gen_out: f64,
    /// Generator loss `∫|P_mg − P_e,gen|`.
    pub e_gen_loss: f64,
    /// MG2's mechanical output to the shaft `∫τ_m·ω_m` (negative regenerating).
    pub w_mg2: f64,
    /// MG2's electric input from the bus `∫P_e,mg2`.
    pub e_mg2_in: f64,
    /// MG2 loss.
    pub e_mg2_loss: f64,
    /// The set's kinetic energy left when it is stopped (engine friction).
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

impl SeriesLedger {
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
            &mut self.w_gen,
            &mut self.e_gen_out,
            &mut self.e_gen_loss,
            &mut self.w_mg2,
            &mut self.e_mg2_in,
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
pub struct GensetCommand {
    /// Engine running `S`.
    pub engine_on: bool,
    /// The set's mechanical power `P_mg` \[W\], within the limits.
    pub p_mg: f64,
    /// MG2's largest recovery in braking, `P_em2` \[W\], ≥ 0.
    pub p_em2: f64,
}

pub use super::nimh_bus::BusLimits;

/// A sub-step's electric energies \[J\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SubStep {
    /// Length \[s\].
    pub dt: f64,
    /// Generator's electric output.
    pub e_gen: f64,
    /// MG2's electric input.
    pub e_mg2: f64,
}

/// What one sub-step holds constant.
#[derive(Clone, Copy, Debug)]
struct Held {
    tau_cmd: f64,
    tau_gen: f64,
    tau_m_cmd: f64,
    /// Whether the fuel is on (the engine fired, not cut off).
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
    p_gen: f64,
    p_gen_e: f64,
    p_m2: f64,
    p_m2_e: f64,
    chassis: Dissipation,
}

impl Flows {
    fn add(&mut self, f: &Flows, dt: f64) {
        self.fuel_rate += f.fuel_rate * dt;
        self.p_e += f.p_e * dt;
        self.p_gen += f.p_gen * dt;
        self.p_gen_e += f.p_gen_e * dt;
        self.p_m2 += f.p_m2 * dt;
        self.p_m2_e += f.p_m2_e * dt;
        let (a, b) = (&mut self.chassis, &f.chassis);
        a.p_shaft += b.p_shaft * dt;
        a.p_tire += b.p_tire * dt;
        a.p_roll += b.p_roll * dt;
        a.p_brake += b.p_brake * dt;
        a.p_aero += b.p_aero * dt;
        a.p_slope += b.p_slope * dt;
    }
}

/// The generator's electric output \[W\] for mechanical input `p_mg` \[W\]:
/// `η_g·P_mg` generating (3.5), `P_mg/η_g` motoring (cranking, our choice:
/// the same efficiency the other way).
pub fn generator_p_e(gen: &Generator, p_mg: f64) -> f64 {
    if p_mg >= 0.0 {
        gen.p_g(p_mg)
    } else {
        p_mg / gen.eta_g
    }
}

/// The end of the next sub-step from `t` towards `end` \[s\] of nominal
/// length `h_sub`, on a grid of its multiples (so that where the
/// communication points fall does not change the sub-steps).
pub fn next_time(t: f64, end: f64, h_sub: f64) -> f64 {
    let next = ((t / h_sub + 1e-9).floor() + 1.0) * h_sub;
    if next > end - 1e-9 * h_sub {
        end
    } else {
        next
    }
}

/// The series HEV's forward drive train.
#[derive(Clone, Debug)]
pub struct SeriesDynamic {
    pub chassis: Chassis,
    pub map: EngineMap,
    pub eline: ELine,
    pub generator: Generator,
    pub mg2: ElectricMachine,
    /// Share of a braking request MG2 may recover (3.49) \[-\].
    pub regen_fraction: f64,
    pub p: SeriesParams,
    pub driver: Driver,
    /// Continuous state.
    pub x: [f64; N],
    /// Whether the hold brake keeps the car at rest.
    pub held: bool,
    /// Whether the set is held at rest.
    pub set_held: bool,
    /// Whether the engine has fired (runs on fuel).
    pub fired: bool,
    /// The set's speed reference `ω_ref` \[rad/s\].
    pub omega_ref: f64,
    /// The speed loop's integral `∫e dt` \[rad\].
    integral: f64,
    /// Whether MG2's torque or a braking recovery was held within a limit
    /// since the flag was last cleared.
    pub mg2_limited: bool,
    pub ledger: SeriesLedger,
    /// Time \[s\].
    pub t: f64,
}

impl SeriesDynamic {
    /// A car at rest with the set at rest and the engine off.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        chassis: Chassis,
        map: EngineMap,
        eline: ELine,
        generator: Generator,
        mg2: ElectricMachine,
        regen_fraction: f64,
        p: SeriesParams,
        driver: Driver,
    ) -> Self {
        let mut s = SeriesDynamic {
            chassis,
            map,
            eline,
            generator,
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
            ledger: SeriesLedger::default(),
            t: 0.0,
        };
        s.ledger.e_stored_0 = s.stored_energy();
        s
    }

    /// The single reduction `i = g_r·f_r` \[-\].
    pub fn ratio(&self) -> f64 {
        self.chassis.dt.gear_ratio(1).unwrap_or(1.0) * self.chassis.dt.f_r
    }

    /// Inertia of the engine–generator set `J_set = J_e + J_gen` \[kg·m²\].
    pub fn j_set(&self) -> f64 {
        self.p.j_e + self.p.j_gen
    }

    /// Equivalent mass for the driver's feed-forward \[kg\]: the chassis'
    /// `m_eq` with MG2's rotor reflected to the wheels.
    pub fn m_eq(chassis: &Chassis, p: &SeriesParams) -> f64 {
        let i = chassis.dt.gear_ratio(1).unwrap_or(1.0) * chassis.dt.f_r;
        chassis.m_eq() + i * i * p.j_m / (chassis.dt.w_r * chassis.dt.w_r)
    }

    /// MG2's speed `ω_m = i·ω_t` \[rad/s\].
    pub fn omega_m(&self) -> f64 {
        self.ratio() * self.x[idx::W_T]
    }

    /// Kinetic and spring energy of the whole drive train \[J\].
    pub fn stored_energy(&self) -> f64 {
        let w_m = self.omega_m();
        self.chassis.stored_energy(&self.x)
            + 0.5 * self.j_set() * self.x[W_E] * self.x[W_E]
            + 0.5 * self.p.j_m * w_m * w_m
    }

    fn derivatives(&self, x: &[f64; N], h: &Held, dx: &mut [f64; N]) {
        let i = self.ratio();
        if h.held {
            dx[..idx::N].fill(0.0);
        } else {
            let l = Loads {
                tau_p: i * x[TAU_M],
                j_p: i * i * self.p.j_m,
                tau_br: h.tau_br,
                alpha: h.alpha,
            };
            self.chassis.derivatives(x, &l, dx);
        }
        dx[TAU_E] = (h.tau_cmd - x[TAU_E]) / self.p.t_e;
        dx[W_E] = if h.set_held {
            0.0
        } else {
            (x[TAU_E] - h.tau_gen) / self.j_set()
        };
        dx[TAU_M] = (h.tau_m_cmd - x[TAU_M]) / self.p.t_m;
    }

    fn flows(&self, x: &[f64; N], h: &Held) -> Flows {
        let w_e = x[W_E];
        let p_gen = h.tau_gen * w_e;
        let p_m2 = x[TAU_M] * self.ratio() * x[idx::W_T];
        let mut f = Flows {
            fuel_rate: if h.fuel {
                self.map.fuel_rate(x[TAU_E], w_e)
            } else {
                0.0
            },
            p_e: x[TAU_E] * w_e,
            p_gen,
            p_gen_e: generator_p_e(&self.generator, p_gen),
            p_m2,
            // MG2's P_em is generator-positive: −τ_m·ω_m.
            p_m2_e: -self.mg2.p_e_of_p_em(-p_m2),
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

    /// The end of the next sub-step towards `end` \[s\] ([`next_time`]).
    pub fn next_time(&self, end: f64, h_sub: f64) -> f64 {
        next_time(self.t, end, h_sub)
    }

    /// The generator's torque limit at shaft speed `w` \[N·m\]: `τ_gen,max`
    /// and the power limit `P_mg,max/|ω|`.
    fn tau_gen_limit(&self, w: f64) -> f64 {
        self.p
            .tau_gen_max
            .min(self.generator.p_max / w.abs().max(SMALL))
    }

    /// The set's local control for a sub-step of `dt`: `(τ_cmd, τ_gen, fuel)`.
    fn genset_control(&mut self, cmd: &GensetCommand, dt: f64) -> (f64, f64, bool) {
        let w_e = self.x[W_E];
        let idle = self.map.omega_idle();
        let j = self.j_set();
        let (k_p, k_i) = (
            2.0 * self.p.omega_n * j,
            self.p.omega_n * self.p.omega_n * j,
        );
        let lim = self.tau_gen_limit(w_e);
        if !cmd.engine_on {
            self.fired = false;
            self.integral = 0.0;
            self.omega_ref = 0.0;
            if self.set_held {
                return (0.0, 0.0, false);
            }
            return (self.map.tau_drag(w_e), (k_p * w_e).clamp(0.0, lim), false);
        }
        self.set_held = false;
        if !self.fired && w_e >= self.p.k_fire * idle {
            self.fired = true;
            self.integral = 0.0;
            self.omega_ref = w_e;
        }
        if !self.fired {
            let tau_g = (-self.p.tau_crank).max(-lim);
            return (self.map.tau_drag(w_e), tau_g, false);
        }
        let (tau_op, w_op) = self.eline.operating_point(cmd.p_mg);
        let step = (w_op - self.omega_ref).clamp(-self.p.alpha_ref * dt, self.p.alpha_ref * dt);
        self.omega_ref += step;
        let drag = self.map.tau_drag(w_e);
        let e = self.omega_ref - w_e;
        // The governor: never more torque than the generator can hold at
        // this speed, and less by the speed loop's gain when the set runs
        // fast (at `P_mg,max` the generator's limit `P_mg,max/ω` falls
        // below the engine's torque as soon as the set overshoots).
        let governor = lim + k_p * e.min(0.0);
        let tau_cmd = tau_op.min(governor).clamp(drag, self.map.tau_max(w_e));
        self.integral = (self.integral + e * dt).clamp(-INTEGRAL_MAX, INTEGRAL_MAX);
        let tau_g = self.x[TAU_E] - j * step / dt - k_p * e - k_i * self.integral;
        (tau_cmd, tau_g.clamp(-lim, lim), tau_cmd > drag + SMALL)
    }

    /// MG2's torque command and the friction brakes' torque for force
    /// request `f_req` \[N\] with the set giving `p_gen_e` \[W\] to the bus.
    fn mg2_control(
        &mut self,
        f_req: f64,
        cmd: &GensetCommand,
        bus: &BusLimits,
        p_gen_e: f64,
    ) -> (f64, f64) {
        let i = self.ratio();
        let w_m = self.omega_m().abs().max(SMALL);
        let mg2 = &self.mg2;
        // The electric power MG2 may take (−, motoring) or give (+) \[W\].
        let p_e2_lo = bus.p_b_lo + bus.p_l - p_gen_e;
        let p_e2_hi = bus.p_b_hi + bus.p_l - p_gen_e;
        let p_mot = (-mg2.p_em_min).min(-mg2.p_em_of_p_e(p_e2_lo.min(0.0)));
        let p_gen = mg2.p_em_max.min(mg2.p_em_of_p_e(p_e2_hi.max(0.0)));
        let tau_mot = self.p.tau_m_max.min(p_mot / w_m);
        let tau_gen = self.p.tau_m_max.min(p_gen / w_m);
        let tau_w = f_req * self.chassis.dt.w_r;
        if f_req >= 0.0 {
            let want = tau_w / i;
            self.mg2_limited |= want > tau_mot;
            (want.min(tau_mot), 0.0)
        } else {
            let brake = -tau_w;
            let share = self.regen_fraction * brake / i;
            // No recovery against the motion near a standstill.
            let ahead = smooth_sign(self.x[idx::W_T], self.chassis.p.omega_eps).max(0.0);
            let regen = ahead * share.min(cmd.p_em2 / w_m).min(tau_gen);
            (-regen, brake - i * regen)
        }
    }

    /// One sub-step of `dt` \[s\]: `reference(t)` gives `(v_ref, α, _)`;
    /// returns the electric energies for the bus.
    pub fn sub_step(
        &mut self,
        dt: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        cmd: &GensetCommand,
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
                let before = self.stored_energy();
                self.x[..idx::N].fill(0.0);
                self.ledger.e_brake += before - self.stored_energy();
                self.held = true;
            }
        } else {
            self.held = false;
        }
        let (tau_cmd, tau_gen, fuel) = self.genset_control(cmd, dt);
        let p_gen_e = generator_p_e(&self.generator, tau_gen * self.x[W_E]);
        let (tau_m_cmd, mut tau_br) = self.mg2_control(c.f_req, cmd, bus, p_gen_e);
        if c.hold {
            tau_br = tau_br.max(self.chassis.hold_torque());
        }
        let held = Held {
            tau_cmd,
            tau_gen,
            tau_m_cmd,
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
        l.w_gen += f.p_gen;
        l.e_gen_out += f.p_gen_e;
        l.e_gen_loss += f.p_gen - f.p_gen_e;
        l.w_mg2 += f.p_m2;
        l.e_mg2_in += f.p_m2_e;
        l.e_mg2_loss += f.p_m2_e - f.p_m2;
        let c = &f.chassis;
        l.e_shaft += c.p_shaft;
        l.e_tire += c.p_tire;
        l.e_roll += c.p_roll;
        l.e_brake += c.p_brake;
        l.e_aero += c.p_aero;
        l.e_slope += c.p_slope;
        self.x = x1;
        self.t = t + dt;
        // A set spinning down is held at rest below ω_stop.
        if !cmd.engine_on && !self.set_held && self.x[W_E] < self.p.omega_stop {
            let w = self.x[W_E];
            self.ledger.e_set_stop += 0.5 * self.j_set() * w * w;
            self.x[W_E] = 0.0;
            self.set_held = true;
        }
        SubStep {
            dt,
            e_gen: f.p_gen_e,
            e_mg2: f.p_m2_e,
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
        let mut effort = midpoint::Effort::default();
        for _ in 0..pieces {
            let (x1, ok) = midpoint::step(&x, d, |s, dx| self.derivatives(s, h, dx), &mut effort);
            all_ok &= ok;
            let mut mid = [0.0; N];
            for k in 0..N {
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

    /// Residual of the mechanical balance \[J\]: engine work less the
    /// generator's input, plus MG2's output, less every loss and the change
    /// of stored energy.
    pub fn residual(&self) -> f64 {
        let l = &self.ledger;
        l.w_e - l.w_gen + l.w_mg2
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
