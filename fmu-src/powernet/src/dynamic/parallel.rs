//! The parallel HEV's ISG on the crank of the conventional drive train
//! (thesis 2.1.3, 3.3): the machine sits between the engine and the
//! clutch, its rotor adds to the crankshaft's inertia and its torque
//! follows a command with a first-order response,
//!
//! ```text
//! dτ_isg/dt = (τ_isg,cmd − τ_isg)/T_isg                       ISG torque response
//! (J_e + J_isg)·dω_e/dt = τ_e − τ_isg,eff − τ_c               crank, clutch slipping
//! τ_isg,eff = clamp(τ_isg, P_lo/ω_e, P_hi/ω_e)                the inverter's power limit
//! P_em = τ_isg,eff·ω_e,  P_e,isg = P_e(P_em)                   (2.9), generator-positive
//! ```
//!
//! `[P_lo, P_hi]` is the sub-step's power range ([`Isg::power_range`]):
//! the torque that acts keeps it at the actual speed while the torque
//! state lags its command.
//!
//! With the engine off the fuel is cut and the engine has no drag (the
//! thesis' (3.58)): it turns with the crank, decoupled from its friction
//! (our choice, as valves held open; its inertia stays on the crank, so a
//! restart is firing the engine once the ISG has the crank at
//! `k_fire·ω_idle`). A crank without a running engine follows the gear at
//! any speed (at rest at a standstill), and the driver lets the clutch in
//! while braking, so that the ISG recovers through it.
//!
//! The split of the crank's torque between engine and ISG, once per
//! sub-step ([`Isg::split`]): `raw` is what the conventional control asks
//! of the crank (the driver's torque through a stuck clutch, or the
//! idle-speed control's with the clutch open).
//!
//! * **Engine on.** The ISG's setpoint torque `τ_set = P_em1/ω_e` within
//!   its limits; the engine is commanded `raw + τ_set` within `[τ_drag,
//!   τ_max]` and the ISG takes what the engine gives beyond `raw`, at most
//!   `τ_set` (so that while the engine's torque builds up the ISG fills the
//!   gap). Braking through a stuck clutch: the engine at `τ_drag` with the
//!   fuel cut off, the ISG at `τ_set`.
//! * **Engine off** (or on and not yet fired): no fuel, no drag; the ISG
//!   gives `raw` within its limits. Braking through a stuck clutch: the
//!   ISG recovers `regen_fraction` of the braking torque at the crank, at
//!   most `P_em1/ω_e` and its limits (the quasi-static rule), faded out
//!   near standstill; the friction brakes take the rest.
//!
//! The ISG's torque range at crank speed `ω_e`: `±τ_isg,max`, its power
//! limits `P_em,min/ω_e … P_em,max/ω_e` (2.10) and what the bus can give or
//! take now.

use super::chassis::smooth_sign;
use crate::machine::ElectricMachine;
use crate::numeric::SMALL;

/// The ISG's dynamics' parameters (our choice; `docs/dynamic.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsgParams {
    /// Rotor inertia `J_isg` \[kg·m²\].
    pub j_isg: f64,
    /// Torque time constant `T_isg` \[s\].
    pub t_isg: f64,
    /// Torque limit `τ_isg,max` \[N·m\], both directions.
    pub tau_isg_max: f64,
    /// Crank speed, against idle, from which the engine fires `k_fire` \[-\].
    pub k_fire: f64,
}

impl Default for IsgParams {
    /// `J_isg = 0.03 kg·m²` (a crankshaft-mounted disc rotor), `T_isg =
    /// 15 ms` (as the series HEV's MG2: current loop and inverter),
    /// `τ_isg,max = 60 N·m` (a 5 kW ISG's torque up to its corner speed of
    /// about 800 rpm), `k_fire = 0.8`: our choices.
    fn default() -> Self {
        IsgParams {
            j_isg: 0.03,
            t_isg: 0.015,
            tau_isg_max: 60.0,
            k_fire: 0.8,
        }
    }
}

/// The ISG on the crank.
#[derive(Clone, Debug, PartialEq)]
pub struct Isg {
    /// The machine's efficiencies and power limits (2.7)–(2.10).
    pub machine: ElectricMachine,
    pub p: IsgParams,
    /// Share of a braking request the ISG may recover (3.72) \[-\].
    pub regen_fraction: f64,
}

/// What the plant asks of the ISG over a sub-step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IsgCommand {
    /// Engine running `S`.
    pub engine_on: bool,
    /// The ISG's mechanical power `P_em1` \[W\] (generator-positive); with
    /// the engine off the largest recovery in braking.
    pub p_em1: f64,
    /// The ISG's electric output the bus allows, `P_b,lo + P_L … P_b,hi +
    /// P_L` \[W\].
    pub p_e_lo: f64,
    pub p_e_hi: f64,
}

/// What the crank's control asks for a sub-step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CrankRequest {
    /// Torque asked of the crank's sources together `raw` \[N·m\].
    pub raw: f64,
    /// The engine's torque range at the crank's speed `τ_drag`, `τ_max` \[N·m\].
    pub drag: f64,
    pub tau_max: f64,
    /// Whether the driver brakes through a stuck clutch.
    pub braking: bool,
    /// The braking torque the driver asks, at the crank \[N·m\], ≥ 0.
    pub tau_brake: f64,
    /// Crank speed `ω_e` \[rad/s\].
    pub w_e: f64,
    /// Shaft input speed `ω_t` \[rad/s\] (for the fade near standstill) and
    /// its smoothing speed \[rad/s\].
    pub w_t: f64,
    pub omega_eps: f64,
}

/// The crank's commands for a sub-step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CrankSplit {
    /// Engine torque command `τ_cmd` \[N·m\].
    pub tau_cmd: f64,
    /// ISG torque command `τ_isg,cmd` \[N·m\], generator-positive.
    pub tau_isg_cmd: f64,
    /// Whether the engine runs on fuel.
    pub fuel: bool,
    /// The crank's braking torque through a stuck clutch \[N·m\], ≥ 0.
    pub crank_brake: f64,
    /// Whether the ISG's torque was held within a limit.
    pub limited: bool,
    /// Whether the ISG gives the driver's torque at its limit.
    pub at_limit: bool,
    /// The ISG's mechanical power range over the sub-step \[W\]
    /// ([`Isg::power_range`]; unbounded without an ISG).
    pub p_lo: f64,
    pub p_hi: f64,
}

/// The engine alone on the crank (the conventional vehicle): `raw` within
/// `[τ_drag, τ_max]`; in braking the engine's drag.
pub fn engine_only(r: &CrankRequest) -> CrankSplit {
    CrankSplit {
        tau_cmd: r.raw.clamp(r.drag, r.tau_max),
        fuel: true,
        crank_brake: if r.braking { -r.drag } else { 0.0 },
        p_lo: f64::NEG_INFINITY,
        p_hi: f64::INFINITY,
        ..CrankSplit::default()
    }
}

impl Isg {
    /// The ISG's mechanical power range \[W\] within its limits (2.10)
    /// and the electric output `p_e_lo … p_e_hi` \[W\] the bus allows (it
    /// need not motor or generate against the bus).
    pub fn power_range(&self, p_e_lo: f64, p_e_hi: f64) -> (f64, f64) {
        let m = &self.machine;
        (
            m.p_em_min.max(m.p_em_of_p_e(p_e_lo.min(0.0))),
            m.p_em_max.min(m.p_em_of_p_e(p_e_hi.max(0.0))),
        )
    }

    /// The ISG's torque range at crank speed `w` \[rad/s\] within the
    /// machine's torque and power limits and the bus' `c` \[N·m\].
    pub fn torque_range(&self, w: f64, c: &IsgCommand) -> (f64, f64) {
        let w = w.abs().max(SMALL);
        let (p_lo, p_hi) = self.power_range(c.p_e_lo, c.p_e_hi);
        let t = self.p.tau_isg_max;
        ((p_lo / w).clamp(-t, 0.0), (p_hi / w).clamp(0.0, t))
    }

    /// The split of the crank's torque (module documentation); `fired`:
    /// whether the engine runs, `tau_e` its torque now \[N·m\].
    pub fn split(&self, r: &CrankRequest, c: &IsgCommand, fired: bool, tau_e: f64) -> CrankSplit {
        let s = self.split_torque(r, c, fired, tau_e);
        let (p_lo, p_hi) = self.power_range(c.p_e_lo, c.p_e_hi);
        CrankSplit { p_lo, p_hi, ..s }
    }

    /// [`Isg::split`]'s torques.
    fn split_torque(
        &self,
        r: &CrankRequest,
        c: &IsgCommand,
        fired: bool,
        tau_e: f64,
    ) -> CrankSplit {
        let (lo, hi) = self.torque_range(r.w_e, c);
        let want = if c.p_em1.is_finite() { c.p_em1 } else { 0.0 } / r.w_e.abs().max(SMALL);
        if fired {
            let tau_set = want.clamp(lo, hi);
            let limited = tau_set != want;
            if r.braking {
                return CrankSplit {
                    tau_cmd: r.drag,
                    tau_isg_cmd: tau_set,
                    fuel: true,
                    crank_brake: tau_set - r.drag,
                    limited,
                    ..CrankSplit::default()
                };
            }
            let tau_cmd = (r.raw + tau_set).clamp(r.drag, r.tau_max);
            return CrankSplit {
                tau_cmd,
                tau_isg_cmd: (tau_e - r.raw).min(tau_set).clamp(lo, hi),
                fuel: true,
                crank_brake: 0.0,
                limited,
                ..CrankSplit::default()
            };
        }
        if r.braking {
            // No recovery against the motion near a standstill.
            let ahead = smooth_sign(r.w_t, r.omega_eps).max(0.0);
            let regen = ahead
                * (self.regen_fraction * r.tau_brake)
                    .min(want.max(0.0))
                    .min(hi);
            return CrankSplit {
                tau_isg_cmd: regen,
                crank_brake: regen,
                ..CrankSplit::default()
            };
        }
        let tau = (-r.raw).clamp(lo, hi);
        CrankSplit {
            tau_isg_cmd: tau,
            limited: tau != -r.raw,
            at_limit: tau <= lo && r.raw > 0.0,
            ..CrankSplit::default()
        }
    }
}
