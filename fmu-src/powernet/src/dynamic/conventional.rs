//! The conventional vehicle's forward drive train (thesis 2.2.1, Fig. 2.7):
//! engine with crankshaft inertia and a torque response, idle-speed control
//! and fuel cut-off; a dry clutch that sticks or slips; a 5-speed gearbox
//! and the final drive with gear-dependent losses; then the shared
//! [`Chassis`].
//!
//! ```text
//! dτ_e/dt = (τ_cmd − τ_e)/T_e                                  torque response
//! J_e·dω_e/dt = τ_e − τ_alt − τ_c                              crankshaft (slip)
//! τ_c = T_c·tanh((ω_e − i·ω_t)/ω_c),  T_c = min(c·τ_c,max, τ_want)   clutch slipping
//! (J_t + i²·J_g)·dω_t/dt = τ_p − τ_s                           gearbox input rides the shaft
//! τ_p = i·τ_c − τ_loss − c_spin·ω_t,  i = g_r·f_r              gearbox and final drive
//! τ_loss = (1 − η_g(gear)·η_fd)·i·|τ_c|·sign(ω_t)
//! ```
//!
//! The clutch's friction sign is smoothed over `ω_c` (a stiff but smooth
//! slip law the implicit scheme can take; below `ω_lock` with the torque
//! within the capacity the clutch locks); while it slips the sub-step is a
//! fifth of the nominal.
//!
//! With the clutch stuck, `ω_e = i·ω_t`: the crankshaft's inertia moves to
//! the shaft's input (`J_p = i²·(J_e + J_g)`) and `τ_p = i·(τ_e − τ_alt) − τ_loss −
//! c_spin·ω_t`, with `τ_loss` on the engine's net torque `τ_e − τ_alt` (our
//! choice: the loss of the torque the engine gives, not of the clutch torque
//! less the crankshaft's inertial torque, which keeps the equations
//! explicit). In neutral the gearbox's input (clutch disc and shaft, `J_g`)
//! spins freely; engaging a gear brings it to the gear's speed at once, a
//! synchroniser whose work is the gearbox's loss.
//!
//! The crank may carry a machine, the parallel HEV's ISG
//! ([`super::parallel`]): its rotor adds to `J_e`, its torque `τ_isg` is a
//! state taken from the crank next to `τ_alt`, and the engine can be off.

use super::chassis::{idx, smooth_sign, Chassis, Loads};
use super::driver::{Driver, DriverMode, Observation};
use super::midpoint;
use super::parallel::{engine_only, CrankRequest, Isg, IsgCommand};
use super::powertrain::cut_fuel;
pub(crate) use super::powertrain::{visit_bool, visit_i32};
pub use super::powertrain::{DynLedger, PowertrainParams};
use crate::engine::{EngineMap, H_F};
use crate::numeric::SMALL;
use crate::plant::shift::economy_gear;

/// Index of the crankshaft speed `ω_e` \[rad/s\] in the state.
pub const W_E: usize = idx::N;
/// Index of the engine torque `τ_e` \[N·m\] in the state.
pub const TAU_E: usize = idx::N + 1;
/// Index of the ISG's torque `τ_isg` \[N·m\] (generator-positive: taken
/// from the crank; 0 without an ISG).
pub const TAU_ISG: usize = idx::N + 2;
/// Number of states.
pub const N: usize = idx::N + 3;

/// The conventional vehicle's forward plant.
#[derive(Clone, Debug)]
pub struct ConventionalDynamic {
    pub chassis: Chassis,
    pub map: EngineMap,
    pub p: PowertrainParams,
    pub driver: Driver,
    /// Continuous state.
    pub x: [f64; N],
    /// Whether the clutch is stuck.
    pub locked: bool,
    /// Whether the hold brake keeps the car at rest.
    pub held: bool,
    /// Gear engaged (0: neutral).
    pub gear: i32,
    /// Speed of the free gearbox input in neutral \[rad/s\].
    w_g_free: f64,
    /// Idle-speed control's integral \[rad\].
    isc_integral: f64,
    /// The ISG on the crank (the parallel HEV), if any.
    pub isg: Option<Isg>,
    /// Whether the engine runs on fuel (always, without an ISG).
    pub fired: bool,
    /// Whether the ISG gave the driver's torque at its limit in the last
    /// sub-step (the driver's anti-windup).
    pub isg_at_limit: bool,
    /// Whether the ISG's torque was held within a limit since the flag was
    /// last cleared.
    pub isg_limited: bool,
    pub ledger: DynLedger,
    /// What the solves have cost so far (not a state: it changes no result).
    pub effort: midpoint::Effort,
    /// The midpoint rule's Newton solver with its kept iteration matrix.
    solver: midpoint::Solver<N>,
    /// Time \[s\].
    pub t: f64,
}

/// What one sub-step holds constant.
#[derive(Clone, Copy, Debug)]
struct Held {
    /// Clamped engine torque command \[N·m\].
    tau_cmd: f64,
    /// Whether the engine runs on fuel.
    fuel: bool,
    /// ISG torque command \[N·m\] (generator-positive).
    tau_isg_cmd: f64,
    /// The ISG's mechanical power range \[W\] (generator-positive).
    p_isg_lo: f64,
    p_isg_hi: f64,
    /// Accessory torque on the crankshaft \[N·m\].
    tau_alt: f64,
    /// Total gear ratio `i` (0 in neutral) \[-\].
    i: f64,
    /// Gear and final-drive efficiency \[-\].
    eta: f64,
    /// Clutch torque capacity in use while slipping `T_c` \[N·m\].
    tau_c: f64,
    locked: bool,
    held: bool,
    alpha: f64,
    tau_br: f64,
}

/// How close to a point of the sub-steps' grid, in sub-steps \[-\], the
/// time counts as on it ([`ConventionalDynamic::advance`]).
const GRID_SNAP: f64 = 1e-4;

/// The flows of a state under a sub-step's held values, \[W\] (or, summed
/// over a sub-step by [`Flows::add`], their energies \[J\], the fuel \[g\]).
#[derive(Clone, Copy, Debug, Default)]
struct Flows {
    fuel_rate: f64,
    p_e: f64,
    p_alt: f64,
    p_isg: f64,
    p_isg_e: f64,
    p_clutch: f64,
    p_gear: f64,
    p_shaft: f64,
    p_tire: f64,
    p_roll: f64,
    p_brake: f64,
    p_aero: f64,
    p_slope: f64,
}

impl Flows {
    /// Adds `f` over `dt` \[s\].
    fn add(&mut self, f: &Flows, dt: f64) {
        self.fuel_rate += f.fuel_rate * dt;
        self.p_e += f.p_e * dt;
        self.p_alt += f.p_alt * dt;
        self.p_isg += f.p_isg * dt;
        self.p_isg_e += f.p_isg_e * dt;
        self.p_clutch += f.p_clutch * dt;
        self.p_gear += f.p_gear * dt;
        self.p_shaft += f.p_shaft * dt;
        self.p_tire += f.p_tire * dt;
        self.p_roll += f.p_roll * dt;
        self.p_brake += f.p_brake * dt;
        self.p_aero += f.p_aero * dt;
        self.p_slope += f.p_slope * dt;
    }
}

impl ConventionalDynamic {
    /// A car at rest with the engine idling.
    pub fn new(chassis: Chassis, map: EngineMap, p: PowertrainParams, driver: Driver) -> Self {
        let mut x = [0.0; N];
        x[W_E] = map.omega_idle();
        x[TAU_E] = -map.tau_drag(map.omega_idle());
        let mut s = ConventionalDynamic {
            chassis,
            map,
            p,
            driver,
            x,
            locked: false,
            held: true,
            gear: 0,
            w_g_free: 0.0,
            isc_integral: 0.0,
            isg: None,
            fired: true,
            isg_at_limit: false,
            isg_limited: false,
            ledger: DynLedger::default(),
            effort: midpoint::Effort::default(),
            solver: midpoint::Solver::default(),
            t: 0.0,
        };
        s.ledger.e_stored_0 = s.stored_energy();
        s
    }

    /// The car with `isg` on its crank (the parallel HEV).
    pub fn with_isg(mut self, isg: Isg) -> Self {
        self.isg = Some(isg);
        self.ledger.e_stored_0 = self.stored_energy();
        self
    }

    /// The crank's inertia `J_e + J_isg` \[kg·m²\].
    pub fn j_crank(&self) -> f64 {
        self.p.j_e + self.isg.as_ref().map_or(0.0, |g| g.p.j_isg)
    }

    /// The ISG's torque at `x` \[N·m\] (0 without one): its torque state,
    /// held by the inverter within the sub-step's power range `[P_lo, P_hi]`
    /// at the crank's speed, so that its power keeps the bus' bounds.
    fn tau_isg(&self, x: &[f64; N], h: &Held) -> f64 {
        if self.isg.is_some() {
            let w = x[W_E].max(SMALL);
            x[TAU_ISG].clamp(h.p_isg_lo / w, h.p_isg_hi / w)
        } else {
            0.0
        }
    }

    /// Kinetic and spring energy of the whole drive train \[J\].
    pub fn stored_energy(&self) -> f64 {
        let w_g = self.gear_input_speed();
        self.chassis.stored_energy(&self.x)
            + 0.5 * self.j_crank() * self.x[W_E] * self.x[W_E]
            + 0.5 * self.p.j_g * w_g * w_g
    }

    /// Speed of the gearbox input \[rad/s\].
    fn gear_input_speed(&self) -> f64 {
        if self.gear > 0 {
            self.ratio(self.gear) * self.x[idx::W_T]
        } else {
            self.w_g_free
        }
    }

    /// The clutch torque while slipping at `x` \[N·m\].
    fn slip_torque(&self, x: &[f64; N], h: &Held) -> f64 {
        h.tau_c * ((x[W_E] - h.i * x[idx::W_T]) / self.p.omega_c).tanh()
    }

    fn ratio(&self, gear: i32) -> f64 {
        self.chassis.dt.gear_ratio(gear).unwrap_or(0.0) * self.chassis.dt.f_r
    }

    fn eta(&self, gear: i32) -> f64 {
        let k = usize::try_from(gear - 1).unwrap_or(0).min(4);
        self.p.eta_g[k] * self.p.eta_fd
    }

    /// The powertrain's torque and reflected inertia at the shaft's input,
    /// the clutch torque and the gearbox loss torque at `x`.
    fn powertrain(&self, x: &[f64; N], h: &Held) -> (f64, f64, f64, f64) {
        let w_t = x[idx::W_T];
        let s_t = smooth_sign(w_t, self.chassis.p.omega_eps);
        if h.i == 0.0 {
            return (-self.p.c_spin * w_t, 0.0, 0.0, 0.0);
        }
        let net = x[TAU_E] - h.tau_alt - self.tau_isg(x, h);
        let i2 = h.i * h.i;
        if h.locked {
            let loss = (1.0 - h.eta) * h.i * net.abs() * s_t;
            (
                h.i * net - loss - self.p.c_spin * w_t,
                i2 * (self.j_crank() + self.p.j_g),
                net,
                loss,
            )
        } else {
            let tau_c = self.slip_torque(x, h);
            let loss = (1.0 - h.eta) * h.i * tau_c.abs() * s_t;
            (
                h.i * tau_c - loss - self.p.c_spin * w_t,
                i2 * self.p.j_g,
                tau_c,
                loss,
            )
        }
    }

    fn derivatives(&self, x: &[f64; N], h: &Held, dx: &mut [f64; N]) {
        let (tau_p, j_p, tau_c, _) = self.powertrain(x, h);
        if h.held {
            dx[..idx::N].fill(0.0);
        } else {
            let l = Loads {
                tau_p,
                j_p,
                tau_br: h.tau_br,
                alpha: h.alpha,
            };
            self.chassis.derivatives(x, &l, dx);
        }
        dx[TAU_E] = (h.tau_cmd - x[TAU_E]) / self.p.t_e;
        dx[TAU_ISG] = match &self.isg {
            Some(g) => (h.tau_isg_cmd - x[TAU_ISG]) / g.p.t_isg,
            None => 0.0,
        };
        dx[W_E] = if h.locked && !h.held {
            h.i * dx[idx::W_T]
        } else {
            let tc = if h.i == 0.0 || h.held { 0.0 } else { tau_c };
            (x[TAU_E] - h.tau_alt - self.tau_isg(x, h) - tc) / self.j_crank()
        };
    }

    fn flows(&self, x: &[f64; N], h: &Held) -> Flows {
        let (_, _, tau_c, loss) = self.powertrain(x, h);
        let (w_e, w_t) = (x[W_E], x[idx::W_T]);
        let mut f = Flows {
            fuel_rate: if !h.fuel || h.tau_cmd <= self.map.tau_drag(w_e) + SMALL {
                0.0
            } else {
                self.map.fuel_rate(x[TAU_E], w_e)
            },
            p_e: x[TAU_E] * w_e,
            p_alt: h.tau_alt * w_e,
            p_isg: self.tau_isg(x, h) * w_e,
            p_isg_e: self
                .isg
                .as_ref()
                .map_or(0.0, |g| g.machine.p_e_of_p_em(self.tau_isg(x, h) * w_e)),
            ..Flows::default()
        };
        if h.i != 0.0 && !h.locked && !h.held {
            f.p_clutch = tau_c * (w_e - h.i * w_t);
        }
        f.p_gear = loss * w_t + self.p.c_spin * w_t * w_t;
        if !h.held {
            let l = Loads {
                tau_br: h.tau_br,
                alpha: h.alpha,
                ..Loads::default()
            };
            let d = self.chassis.dissipation(x, &l);
            (f.p_shaft, f.p_tire, f.p_roll) = (d.p_shaft, d.p_tire, d.p_roll);
            (f.p_brake, f.p_aero, f.p_slope) = (d.p_brake, d.p_aero, d.p_slope);
        }
        f
    }

    /// Simulates `[t, t + h]` in sub-steps of at most `h_sub` \[s\]:
    /// `reference(t)` gives `(v_ref, α, gear_ref)` of the cycle, `alt(ω_e)`
    /// the alternator's mechanical input and electric output `(P_g, P_e)`
    /// \[W\] at crankshaft speed `ω_e` \[rad/s\] (held over a sub-step).
    pub fn advance(
        &mut self,
        h: f64,
        h_sub: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        alt: &dyn Fn(f64) -> (f64, f64),
    ) {
        // Sub-steps on a grid of multiples of their length, so that where
        // the communication points fall does not change them. The
        // communication points gather rounding over a run of short steps
        // (1e-11 s after 10⁴ steps of 10 ms): a point of the grid within
        // GRID_SNAP of the step's end is taken for it, so that neither a
        // sliver of a sub-step nor the rounding enters the plant's time.
        if !(h > 0.0 && h.is_finite() && self.t.is_finite()) {
            return;
        }
        let end = self.t + h;
        loop {
            let (next, last) = self.next_time(end, h_sub);
            self.sub_step(next - self.t, reference, alt, None);
            self.t = next;
            if last {
                break;
            }
        }
    }

    /// The end of the next sub-step towards `end` \[s\] of nominal length
    /// `h_sub` \[s\] (a fifth of it while the clutch slips), on the grid of
    /// its multiples ([`ConventionalDynamic::advance`]), and whether it is
    /// the step's last.
    pub fn next_time(&self, end: f64, h_sub: f64) -> (f64, bool) {
        let slipping = self.gear > 0 && !self.locked && self.driver.clutch > 0.0;
        let nominal = if slipping { h_sub / 5.0 } else { h_sub };
        let snap = GRID_SNAP * nominal;
        let grid = ((self.t / nominal + GRID_SNAP).floor() + 1.0) * nominal;
        // (a time so large that the grid rounds away: one sub-step)
        let next = if grid > self.t && grid <= end + snap {
            grid
        } else {
            end
        };
        (next, next >= end - snap)
    }

    /// One sub-step of `dt` \[s\] (as [`ConventionalDynamic::advance`]);
    /// `isg`: the ISG's command where the crank has one. Returns the ISG's
    /// electric output over the sub-step \[J\].
    pub fn sub_step(
        &mut self,
        dt: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        alt: &dyn Fn(f64) -> (f64, f64),
        isg: Option<&IsgCommand>,
    ) -> f64 {
        let t = self.t;
        self.effort.sub_steps += 1;
        let (v_ref, alpha, gear_ref) = reference(t);
        let (v_ahead, alpha_ahead, _) = reference(t + self.driver.params.t_preview);
        // The road load of (2.5) at the coming reference, without inertia.
        let f_res = self.chassis.dt.force(v_ahead, 0.0, alpha_ahead);
        let rule = |v: f64, p: f64| economy_gear(&self.chassis.dt, &self.map, v, p);
        let w_e = self.x[W_E];
        let obs = Observation {
            t,
            v: self.x[idx::V],
            v_ref,
            v_ref_ahead: v_ahead,
            f_res,
            gear_ref,
            clutch_locked: self.locked,
            // (an engine that is off does not stall: the ISG turns the crank
            // at any speed)
            engine_low: self.fired
                && self.gear > 0
                && self.ratio(self.gear) * self.x[idx::W_T] < 1.1 * self.map.omega_idle(),
            engine_high: self.gear > 0
                && self.ratio(self.gear) * self.x[idx::W_T] > self.map.omega_max(),
            saturated: (self.locked && self.x[TAU_E] >= 0.97 * self.map.tau_max(w_e))
                || self.isg_at_limit,
            rule: Some(&rule),
            recover: self.isg.is_some() && !self.fired,
        };
        let cmd = self.driver.command(&obs, dt);
        let idle = self.map.omega_idle();
        // Gear and clutch.
        if cmd.gear != self.gear {
            self.shift(cmd.gear);
        }
        let i = self.ratio(self.gear);
        let eta = self.eta(self.gear);
        if cmd.clutch < 1.0 {
            self.locked = false;
        }
        // The hold brake: at rest, the car is held.
        if cmd.hold && self.x[idx::V].abs() < self.driver.params.v_stop {
            if !self.held {
                let before = self.chassis.stored_energy(&self.x);
                self.x[..idx::N].fill(0.0);
                self.ledger.e_brake += before;
                self.held = true;
            }
        } else {
            self.held = false;
        }
        let w_r = self.chassis.dt.w_r;
        let tau_w = cmd.f_req * w_r;
        // The accessories take their power at speed; a stalling crankshaft
        // drives none.
        let (p_g, p_alt_e) = if w_e > 0.5 * idle {
            alt(w_e)
        } else {
            (0.0, 0.0)
        };
        let tau_alt = if w_e > 0.5 * idle { p_g / w_e } else { 0.0 };
        // Torque the driver wants through the clutch, and the brakes.
        let tau_want = if i > 0.0 {
            (tau_w / (i * eta)).max(0.0)
        } else {
            0.0
        };
        let drag = self.map.tau_drag(w_e);
        // Engine command: the driver's torque when the clutch is stuck; the
        // idle-speed control (rev-matching to the gear) otherwise.
        let omega_target = if self.driver.mode == DriverMode::Launch && self.x[idx::V] < 2.0 {
            idle * self.p.launch_factor
        } else {
            // Rev-matching: the speed of the gear engaged or, during a
            // shift, of the gear to come.
            let coming = if self.driver.mode == DriverMode::Shift {
                self.ratio(if gear_ref >= 0 {
                    gear_ref
                } else {
                    self.driver.target
                })
            } else {
                i
            };
            // (a crank without a running engine follows the gear: the ISG
            // turns it at any speed)
            let floor = if self.fired { idle } else { 0.0 };
            floor.max(coming * self.x[idx::W_T])
        };
        let tau_c_slip = if i > 0.0 {
            tau_want.min(cmd.clutch * self.p.tau_c_max)
        } else {
            0.0
        };
        let raw = if self.locked {
            if cmd.f_req >= 0.0 {
                tau_want + tau_alt
            } else {
                drag
            }
        } else {
            let e = omega_target - w_e;
            self.isc_integral = (self.isc_integral + e * dt).clamp(-50.0, 50.0);
            tau_c_slip.max(0.0) + tau_alt + self.p.isc_kp * e + self.p.isc_ki * self.isc_integral
        };
        // The crank's sources: the engine alone, or engine and ISG.
        let req = CrankRequest {
            raw,
            drag,
            tau_max: self.map.tau_max(w_e),
            braking: self.locked && cmd.f_req < 0.0,
            tau_brake: if i > 0.0 { (-tau_w / i).max(0.0) } else { 0.0 },
            w_e,
            w_t: self.x[idx::W_T],
            omega_eps: self.chassis.p.omega_eps,
        };
        let split = match (&self.isg, isg) {
            (Some(g), Some(c)) => {
                if !c.engine_on {
                    self.fired = false;
                } else if !self.fired && w_e >= g.p.k_fire * idle {
                    self.fired = true;
                }
                g.split(&req, c, self.fired, self.x[TAU_E])
            }
            _ => engine_only(&req),
        };
        self.isg_limited |= split.limited;
        self.isg_at_limit = split.at_limit;
        let tau_cmd = split.tau_cmd;
        let tau_br = if cmd.f_req < 0.0 {
            (-tau_w - split.crank_brake * i * eta).max(0.0)
        } else {
            0.0
        };
        let hold = self.chassis.hold_torque();
        let tau_br = if cmd.hold { tau_br.max(hold) } else { tau_br };
        let held_values = Held {
            tau_cmd,
            fuel: split.fuel,
            tau_isg_cmd: split.tau_isg_cmd,
            p_isg_lo: split.p_lo,
            p_isg_hi: split.p_hi,
            tau_alt,
            i,
            eta,
            tau_c: tau_c_slip,
            locked: self.locked,
            held: self.held,
            alpha,
            tau_br,
        };
        if !split.fuel || tau_cmd <= drag + SMALL {
            cut_fuel(&mut self.x[TAU_E], tau_cmd);
        }
        let x0 = self.x;
        // The held values kept over every piece.
        let (mut effort, mut solver) = (self.effort, self.solver);
        let (x1, parts) = midpoint::in_pieces(|pieces| {
            self.integrate(&x0, dt, pieces, &held_values, &mut solver, &mut effort)
        });
        (self.effort, self.solver) = (effort, solver);
        let l = &mut self.ledger;
        let f = parts;
        l.m_fuel += f.fuel_rate;
        l.e_fuel += f.fuel_rate * H_F;
        l.w_e += f.p_e;
        l.w_alt += f.p_alt;
        l.e_alt_out += p_alt_e * dt;
        l.w_isg += f.p_isg;
        l.e_isg_out += f.p_isg_e;
        l.e_isg_loss += f.p_isg - f.p_isg_e;
        l.e_clutch += f.p_clutch;
        l.e_gear += f.p_gear;
        l.e_shaft += f.p_shaft;
        l.e_tire += f.p_tire;
        l.e_roll += f.p_roll;
        l.e_brake += f.p_brake;
        l.e_aero += f.p_aero;
        l.e_slope += f.p_slope;
        self.x = x1;
        self.t = t + dt;
        // The clutch locks when the slip speed has closed.
        if i > 0.0 && !self.locked && cmd.clutch > 0.0 {
            let (s0, s1) = (x0[W_E] - i * x0[idx::W_T], x1[W_E] - i * x1[idx::W_T]);
            if (s1.abs() < self.p.omega_lock || s0.signum() != s1.signum())
                && self.stick_torque(&held_values).abs() <= cmd.clutch * self.p.tau_c_max
            {
                self.lock(i);
            }
        } else if self.locked
            && !self.held
            && self.stick_torque(&held_values).abs() > cmd.clutch * self.p.tau_c_max
        {
            // With the clutch stuck, it slips when it cannot carry the torque.
            self.locked = false;
        }
        f.p_isg_e
    }

    /// `x0` over `dt` in `pieces` equal midpoint steps under `h`: the end
    /// state, whether every Newton solve converged, and the flows'
    /// energies (each flow at each piece's midpoint times its length; the
    /// fuel in g).
    fn integrate(
        &self,
        x0: &[f64; N],
        dt: f64,
        pieces: usize,
        h: &Held,
        solver: &mut midpoint::Solver<N>,
        effort: &mut midpoint::Effort,
    ) -> ([f64; N], bool, Flows) {
        let d = dt / pieces as f64;
        // The Jacobian's structure: gear, clutch and hold brake.
        let key = [
            h.i,
            h.eta,
            f64::from(u8::from(h.locked)),
            f64::from(u8::from(h.held)),
        ];
        let (mut x, mut all_ok, mut e) = (*x0, true, Flows::default());
        for _ in 0..pieces {
            let (x1, ok) = solver.step(&x, d, key, |s, dx| self.derivatives(s, h, dx), effort);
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

    /// The torque a stuck clutch would carry at the present state \[N·m\].
    fn stick_torque(&self, h: &Held) -> f64 {
        let mut dx = [0.0; N];
        let stuck = Held { locked: true, ..*h };
        self.derivatives(&self.x, &stuck, &mut dx);
        self.x[TAU_E] - h.tau_alt - self.tau_isg(&self.x, h) - self.j_crank() * h.i * dx[idx::W_T]
    }

    /// Locks the clutch: crankshaft and shaft input take one speed with
    /// their angular momentum kept; the kinetic energy that goes is the
    /// clutch's.
    fn lock(&mut self, i: f64) {
        let before = self.stored_energy();
        let (j_t, j_e) = (self.chassis.p.j_t + i * i * self.p.j_g, self.j_crank());
        let w_t = (j_t * self.x[idx::W_T] + i * j_e * self.x[W_E]) / (j_t + i * i * j_e);
        self.x[idx::W_T] = w_t;
        self.x[W_E] = i * w_t;
        self.ledger.e_clutch += before - self.stored_energy();
        self.locked = true;
    }

    /// Engages `gear` (0: neutral) with the clutch open: the gearbox input
    /// comes to the new gear's speed at once, with the shaft's input, their
    /// angular momentum kept; the energy that goes is the synchroniser's.
    fn shift(&mut self, gear: i32) {
        let before = self.stored_energy();
        if self.gear > 0 {
            self.w_g_free = self.gear_input_speed();
        }
        self.gear = gear;
        self.locked = false;
        if gear > 0 {
            let i = self.ratio(gear);
            let (j_t, j_g) = (self.chassis.p.j_t, self.p.j_g);
            let w_t = (j_t * self.x[idx::W_T] + i * j_g * self.w_g_free) / (j_t + i * i * j_g);
            self.x[idx::W_T] = w_t;
        }
        self.ledger.e_gear += before - self.stored_energy();
    }

    /// Visits every state of the drive train and its driver in one order:
    /// what an FMU state saves and restores.
    pub fn visit_state(&mut self, f: &mut dyn FnMut(&mut f64)) {
        for x in self.x.iter_mut() {
            f(x);
        }
        visit_bool(&mut self.locked, f);
        visit_bool(&mut self.held, f);
        visit_i32(&mut self.gear, f);
        f(&mut self.w_g_free);
        f(&mut self.isc_integral);
        visit_bool(&mut self.fired, f);
        visit_bool(&mut self.isg_at_limit, f);
        visit_bool(&mut self.isg_limited, f);
        self.ledger.visit(f);
        f(&mut self.t);
        self.driver.visit_state(f);
        self.solver.visit(f);
    }

    /// Residual of the energy balance \[J\]: engine work less accessories
    /// and the ISG's input, less every loss and the change of stored energy.
    pub fn residual(&self) -> f64 {
        let l = &self.ledger;
        l.w_e
            - l.w_alt
            - l.w_isg
            - (self.stored_energy() - l.e_stored_0)
            - l.e_clutch
            - l.e_gear
            - l.e_shaft
            - l.e_tire
            - l.e_roll
            - l.e_brake
            - l.e_aero
            - l.e_slope
    }
}
