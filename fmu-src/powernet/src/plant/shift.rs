//! The plants' shift rule where the cycle prescribes no gears: one rule for
//! the quasi-static plants (per step, at the step's mean speed and demand)
//! and for the forward plants' driver (at the reference speed and the power
//! the coming reference asks for).
//!
//! The highest gear that keeps the engine at or above [`OMEGA_SHIFT`] and
//! at or below its top speed with the torque asked within 90 % of the
//! engine's maximum at that speed; where none does, the gear of the most
//! power (a kick-down). The thesis drives the NEDC's regulation schedule
//! only; the rule is ours.

use crate::drivetrain::DriveTrain;
use crate::engine::EngineMap;

/// Lowest engine speed the automatic gear choice shifts up to \[rad/s\] (1200 rpm).
pub const OMEGA_SHIFT: f64 = 1200.0 * std::f64::consts::PI / 30.0;

/// Share of the engine's maximum torque a gear may ask for \[-\].
pub const TORQUE_MARGIN: f64 = 0.9;

/// The gear of the shift rule at vehicle speed `v` \[m/s\] with the power
/// `p` \[W\] asked at the wheels (2.6): the highest that meets the rule,
/// else the one in which the engine gives the most power (first gear at
/// low speed); 1 at or below standstill.
pub fn economy_gear(dt: &DriveTrain, map: &EngineMap, v: f64, p: f64) -> i32 {
    if v <= 0.0 {
        return 1;
    }
    let mut most = (f64::NEG_INFINITY, 1);
    for (k, r) in dt.g_r.iter().enumerate().rev() {
        let (w, gear) = (dt.omega(v, *r), k as i32 + 1);
        if w > map.omega_max() {
            continue;
        }
        let tau_max = map.tau_max(w);
        if w >= OMEGA_SHIFT && p.max(0.0) / w <= TORQUE_MARGIN * tau_max {
            return gear;
        }
        if tau_max * w > most.0 {
            most = (tau_max * w, gear);
        }
    }
    most.1
}
