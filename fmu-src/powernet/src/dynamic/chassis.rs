//! What every forward plant shares from the drive shaft on: the drive
//! shaft as a spring and damper, the driven (front) wheels with inertia and
//! tire slip (2.16)–(2.17), the chassis with air drag, rolling resistance,
//! slope and rear brakes (2.18).
//!
//! ```text
//! τ_s       = k_s·φ + d_s·(ω_t − ω_w)                        drive shaft
//! (J_t + J_p)·dω_t/dt = τ_p − τ_s                            shaft input (J_p, τ_p from the powertrain)
//! dφ/dt     = ω_t − ω_w
//! J_w·dω_w/dt = τ_s − w_r·F_x − τ_roll,f − τ_br,f            (2.16)
//! m_eq·dv/dt  = F_x − F_drag − F_climb − F_roll,r − τ_br,r/w_r   (2.18)
//! ```
//!
//! with `m_eq = m + J_r/w_r²` (the rear wheels roll with the car), the
//! normal force of the front axle `F_z = x_f·m·g·cos α` (static weight
//! split, no load transfer: our choice), rolling resistance `C_r` of (2.5)
//! on each axle's share and the friction brake torque split `b_f` to the
//! front. Signs of the resisting torques are smoothed over `ω_ε` so the
//! equations stay differentiable through zero speed.

use super::tire::Tire;
use crate::drivetrain::DriveTrain;

/// Index of each chassis state in a plant's state vector.
pub mod idx {
    /// Vehicle speed `v` \[m/s\].
    pub const V: usize = 0;
    /// Front-wheel speed `ω_w` \[rad/s\].
    pub const W_W: usize = 1;
    /// Drive-shaft twist `φ` \[rad\].
    pub const PHI: usize = 2;
    /// Transient tire slip `κ` \[-\].
    pub const KAPPA: usize = 3;
    /// Speed of the shaft's input (final-drive output) `ω_t` \[rad/s\].
    pub const W_T: usize = 4;
    /// Number of chassis states.
    pub const N: usize = 5;
}

/// The chassis' parameters beyond the drive train of (2.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChassisParams {
    /// Inertia of the two front wheels `J_w` \[kg·m²\].
    pub j_w: f64,
    /// Inertia of the two rear wheels `J_r` \[kg·m²\].
    pub j_r: f64,
    /// Inertia at the shaft's input (differential, final-drive output) `J_t` \[kg·m²\].
    pub j_t: f64,
    /// Torsional stiffness of the drive shafts `k_s` \[N·m/rad\].
    pub k_s: f64,
    /// Torsional damping of the drive shafts `d_s` \[N·m·s/rad\].
    pub d_s: f64,
    /// Front axle's share of the weight `x_f` \[-\].
    pub x_f: f64,
    /// Front axle's share of the friction brake torque `b_f` \[-\].
    pub b_f: f64,
    /// Speed over which the signs of friction torques are smoothed `ω_ε` \[rad/s\].
    pub omega_eps: f64,
    pub tire: Tire,
}

impl Default for ChassisParams {
    /// ADVISOR's wheel (`WH_PRIUS_JPN`: 82 kg of wheels and tires as
    /// uniform discs, `m r²/2`, at the Mondeo's `w_r = 0.3 m`: 1.85 kg·m²
    /// per axle); `J_t = 0.05 kg·m²`, two shafts of 7500 N·m/rad each
    /// (typical of a passenger car's half shafts) with a weak damper of
    /// 50 N·m·s/rad; 60 % of the weight and 70 % of the braking on the
    /// front axle of a front-wheel-drive car: our choices.
    fn default() -> Self {
        ChassisParams {
            j_w: 1.85,
            j_r: 1.85,
            j_t: 0.05,
            k_s: 15_000.0,
            d_s: 50.0,
            x_f: 0.6,
            b_f: 0.7,
            omega_eps: 0.1,
            tire: Tire::advisor(),
        }
    }
}

/// What the powertrain and the driver put on the chassis over a sub-step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loads {
    /// Powertrain torque at the shaft's input `τ_p` \[N·m\] (without its inertia).
    pub tau_p: f64,
    /// The powertrain's inertia reflected to the shaft's input `J_p` \[kg·m²\].
    pub j_p: f64,
    /// Friction brake torque, both axles `τ_br` \[N·m\], ≥ 0.
    pub tau_br: f64,
    /// Road slope `α` \[rad\].
    pub alpha: f64,
}

/// The chassis' forces and torques at a state: the terms of (2.16)–(2.18).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces {
    /// Shaft torque `τ_s` \[N·m\].
    pub tau_s: f64,
    /// Tire force `F_x` \[N\].
    pub f_x: f64,
    /// Slip speed `w_r·ω_w − v` \[m/s\].
    pub slip: f64,
    /// Front rolling-resistance torque `τ_roll,f` \[N·m\].
    pub tau_roll_f: f64,
    /// Front brake torque `τ_br,f` \[N·m\].
    pub tau_br_f: f64,
    /// Rear rolling resistance `F_roll,r` \[N\].
    pub f_roll_r: f64,
    /// Rear brake force `τ_br,r/w_r` \[N\].
    pub f_br_r: f64,
    /// Air drag `F_drag` \[N\].
    pub f_drag: f64,
    /// Climbing force `F_climb = m·g·sin α` \[N\].
    pub f_climb: f64,
}

/// The chassis' dissipated (and climbing) powers at a state \[W\]: the
/// flows of a plant's ledger from the drive shaft on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dissipation {
    /// Drive-shaft damper `d_s·(ω_t − ω_w)²`.
    pub p_shaft: f64,
    /// Tire slip `F_x·(w_r·ω_w − v)`.
    pub p_tire: f64,
    /// Rolling resistance `τ_roll,f·ω_w + F_roll,r·v`.
    pub p_roll: f64,
    /// Friction brakes `τ_br,f·ω_w + τ_br,r·v/w_r`.
    pub p_brake: f64,
    /// Air drag `F_drag·v`.
    pub p_aero: f64,
    /// Climbing `F_climb·v`.
    pub p_slope: f64,
}

/// The chassis: the drive train of (2.5) and the parameters above.
#[derive(Clone, Debug, PartialEq)]
pub struct Chassis {
    pub dt: DriveTrain,
    pub p: ChassisParams,
}

/// A sign smoothed over `eps`: `tanh(x/eps)`.
#[inline]
pub fn smooth_sign(x: f64, eps: f64) -> f64 {
    (x / eps).tanh()
}

impl Chassis {
    /// Torque of the hold brake at a standstill \[N·m\]: 0.3 g of
    /// deceleration's torque at the wheels, twice over (our choice: enough
    /// to hold the car on any road of the cycles).
    pub fn hold_torque(&self) -> f64 {
        let d = &self.dt;
        2.0 * d.m * d.g * d.w_r * 0.3
    }

    /// Equivalent mass `m_eq = m + J_r/w_r²` \[kg\].
    pub fn m_eq(&self) -> f64 {
        self.dt.m + self.p.j_r / (self.dt.w_r * self.dt.w_r)
    }

    /// The forces at chassis state `x` under `l`.
    pub fn forces(&self, x: &[f64], l: &Loads) -> Forces {
        let (d, p) = (&self.dt, &self.p);
        let (v, w_w, phi, kappa, w_t) = (
            x[idx::V],
            x[idx::W_W],
            x[idx::PHI],
            x[idx::KAPPA],
            x[idx::W_T],
        );
        let weight = d.m * d.g * l.alpha.cos();
        let f_z = p.x_f * weight;
        let slip = d.w_r * w_w - v;
        let s_w = smooth_sign(w_w, p.omega_eps);
        let s_v = smooth_sign(v, p.omega_eps * d.w_r);
        Forces {
            tau_s: p.k_s * phi + p.d_s * (w_t - w_w),
            f_x: p.tire.force(kappa, slip, v, f_z),
            slip,
            tau_roll_f: d.w_r * d.c_r * f_z * s_w,
            tau_br_f: p.b_f * l.tau_br * s_w,
            f_roll_r: d.c_r * (1.0 - p.x_f) * weight * s_v,
            f_br_r: (1.0 - p.b_f) * l.tau_br / d.w_r * s_v,
            f_drag: 0.5 * d.rho * d.c_d * d.a_d * v * v.abs(),
            f_climb: d.m * d.g * l.alpha.sin(),
        }
    }

    /// The chassis states' derivatives at `x` into `dx` (the first
    /// [`idx::N`] entries of both).
    pub fn derivatives(&self, x: &[f64], l: &Loads, dx: &mut [f64]) {
        let f = self.forces(x, l);
        let (d, p) = (&self.dt, &self.p);
        dx[idx::W_T] = (l.tau_p - f.tau_s) / (p.j_t + l.j_p);
        dx[idx::PHI] = x[idx::W_T] - x[idx::W_W];
        dx[idx::W_W] = (f.tau_s - d.w_r * f.f_x - f.tau_roll_f - f.tau_br_f) / p.j_w;
        dx[idx::V] = (f.f_x - f.f_drag - f.f_climb - f.f_roll_r - f.f_br_r) / self.m_eq();
        dx[idx::KAPPA] = p.tire.kappa_rate(x[idx::KAPPA], f.slip, x[idx::V]);
    }

    /// The dissipated and climbing powers at chassis state `x` under `l`
    /// (its brake torque and slope).
    pub fn dissipation(&self, x: &[f64], l: &Loads) -> Dissipation {
        let c = self.forces(x, l);
        let (v, w_w, w_t) = (x[idx::V], x[idx::W_W], x[idx::W_T]);
        Dissipation {
            p_shaft: self.p.d_s * (w_t - w_w) * (w_t - w_w),
            p_tire: c.f_x * c.slip,
            p_roll: c.tau_roll_f * w_w + c.f_roll_r * v,
            p_brake: c.tau_br_f * w_w + c.f_br_r * v,
            p_aero: c.f_drag * v,
            p_slope: c.f_climb * v,
        }
    }

    /// Kinetic energy of the car, its wheels and the shaft's input, and the
    /// shaft's spring energy, at `x` \[J\] (without the powertrain's).
    pub fn stored_energy(&self, x: &[f64]) -> f64 {
        let p = &self.p;
        0.5 * self.m_eq() * x[idx::V] * x[idx::V]
            + 0.5 * p.j_w * x[idx::W_W] * x[idx::W_W]
            + 0.5 * p.j_t * x[idx::W_T] * x[idx::W_T]
            + 0.5 * p.k_s * x[idx::PHI] * x[idx::PHI]
    }
}
