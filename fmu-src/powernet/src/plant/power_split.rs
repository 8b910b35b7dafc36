//! The series/parallel (power-split) HEV's step: the engine, MG1 and MG2
//! on the planetary set (thesis 2.1.4, Table 3.1).

use super::clamp::{self, clamp_to, limit, shed_load, tol_at};
use super::{Ctx, Outcome, Plant, Setpoints};
use crate::drivetrain::StepDemand;
use crate::engine::EngineMap;
use crate::machine::ElectricMachine;
use crate::numeric::Clampf;
use crate::numeric::SMALL;
use crate::planetary::Planetary;

impl Plant {
    pub(super) fn power_split(&self, d: &StepDemand, c: &Ctx, sp: &Setpoints) -> Outcome {
        let v = &self.vehicle;
        let mg1 = v.machine1.as_ref().expect("validated: machine1");
        let mg2 = v.machine2.as_ref().expect("validated: machine2");
        let pg = v.planetary.as_ref().expect("validated: planetary");
        let map = &self.engine;
        let omega_r = self.gear_speed(d).unwrap_or(0.0);
        let mut o = Outcome {
            omega_d: omega_r,
            ..Outcome::default()
        };
        let mut p_l = c.p_l;
        if sp.engine_on && omega_r > SMALL {
            let p_em1_set = clamp_to(
                sp.p_em1,
                mg1.p_em_min,
                mg1.p_em_max,
                clamp::P_EM1,
                &mut o.clamped,
            );
            let p_em2_set = clamp_to(
                sp.p_em2,
                mg2.p_em_min,
                mg2.p_em_max,
                clamp::P_EM2,
                &mut o.clamped,
            );
            // Table 3.1 with engine limits, for a given MG2 power.
            let point = |p_em2: f64, flags: &mut u32| -> Outcome {
                let mut q = Outcome {
                    on: true,
                    omega_d: omega_r,
                    p_em2,
                    ..Outcome::default()
                };
                let (tau_m, omega_m) =
                    engine_operating_point(pg, map, mg1, c.p_pt + p_em2, p_em1_set, omega_r, flags);
                let omega_s = pg.omega_sun(omega_m, omega_r);
                let tau_s = pg.sun_torque_of_engine(tau_m);
                q.tau_m = tau_m;
                q.omega_m = omega_m;
                q.p_m = tau_m * omega_m;
                q.p_em1 = tau_s * omega_s;
                // Ring power to the wheels and MG2: P_r = τ_r ω_r = P_wheels + P_em2.
                q.p_wheels = pg.ring_power(tau_s, omega_r) - p_em2;
                q.p_e1 = mg1.p_e_of_p_em(q.p_em1);
                q.p_e2 = mg2.p_e_of_p_em(p_em2);
                q.fuel_rate = map.fuel_rate(tau_m, omega_m);
                q
            };
            let mut flags = 0;
            let mut q = point(p_em2_set, &mut flags);
            let p_b_of = |q: &Outcome, p_l: f64| q.p_e1 + q.p_e2 - p_l;
            let p_b = p_b_of(&q, p_l);
            if p_b < c.p_b_lo - c.tol || p_b > c.p_b_hi + c.tol {
                flags |= clamp::BATTERY;
                // MG2 generates more (or less) and the engine follows.
                let target = if p_b < c.p_b_lo { c.p_b_lo } else { c.p_b_hi };
                let g = |x: f64| {
                    let mut f = 0;
                    target - p_b_of(&point(x, &mut f), p_l)
                };
                let x = if p_b < c.p_b_lo {
                    // smallest x ≥ set with P_b ≥ lo: g decreasing in x when MG2 generates more
                    let xs = crate::numeric::largest_feasible(-mg2.p_em_max, -p_em2_set, |y| g(-y));
                    -xs
                } else {
                    crate::numeric::largest_feasible(mg2.p_em_min, p_em2_set, |y| -g(y))
                };
                let mut f2 = 0;
                q = point(x, &mut f2);
                flags |= f2;
            }
            let (delivered, p_b, short) = shed_load(p_b_of(&q, 0.0), p_l, c.p_b_lo);
            p_l = delivered;
            o.p_unmet_load = short;
            q.clamped = o.clamped | flags;
            q.p_unmet_load = o.p_unmet_load;
            q.p_machine_loss = mg1.loss(q.p_em1) + mg2.loss(q.p_em2);
            q.p_b = p_b;
            q.p_l = p_l;
            return q;
        }
        // Engine off (or the vehicle stands still): no carrier torque, so no
        // sun torque (3.88): MG1 carries nothing, MG2 drives or recovers.
        if sp.p_em1.abs() > 1.0 {
            o.clamped |= clamp::P_EM1;
        }
        let (target, phys_lo, phys_hi) = if c.p_pt >= 0.0 {
            (-c.p_pt, mg2.p_em_min, 0.0)
        } else {
            (
                clamp_to(sp.p_em2, 0.0, -c.p_pt, clamp::P_EM2, &mut o.clamped),
                0.0,
                mg2.p_em_max.min(-c.p_pt),
            )
        };
        let p_em2_lo = mg2.p_em_of_p_e(p_l + c.p_b_lo);
        let p_em2_hi = mg2.p_em_of_p_e(p_l + c.p_b_hi);
        let p_em2 = limit(target, phys_lo, phys_hi, p_em2_lo, p_em2_hi, &mut o.clamped);
        let p_e2 = mg2.p_e_of_p_em(p_em2);
        o.shed_load(p_e2, p_l, c.p_b_lo);
        if sp.engine_on {
            // Standing still with the engine on: it idles, the sun turns freely.
            o.on = true;
            o.omega_m = map.omega_idle();
            o.fuel_rate = map.fuel_rate(0.0, o.omega_m);
        }
        o.p_em2 = p_em2;
        o.p_e2 = p_e2;
        o.p_wheels = -p_em2;
        o.p_machine_loss = mg2.loss(p_em2);
        o
    }
}

/// The engine's operating point `(τ_m, ω_m)` \[N·m, rad/s\] of Table 3.1
/// for the ring's power `p_r = P_pt + P_em2` \[W\] (3.90), MG1's power
/// `p_em1` \[W\] and the ring speed `omega_r` \[rad/s\] (> 0): `τ_s = P_r/(Z ω_r)`
/// (3.87), `τ_m = (Z + 1) τ_s` (3.88), `ω_m` from `ω_s = P_em1/τ_s` (3.82)
/// within `[ω_idle, ω_max]`, `τ_m` within `[τ_drag, τ_max]` and cut to
/// what MG1 can react within its power limits. `flags` collects
/// [`clamp::P_EM1`] (the speed held) and [`clamp::ENGINE`].
pub(crate) fn engine_operating_point(
    pg: &Planetary,
    map: &EngineMap,
    mg1: &ElectricMachine,
    p_r: f64,
    p_em1: f64,
    omega_r: f64,
    flags: &mut u32,
) -> (f64, f64) {
    let tau_s = pg.sun_torque(p_r, omega_r);
    let mut tau_m = pg.engine_torque(tau_s);
    // MG1 sets the sun's speed, hence the engine's (3.82).
    let mut omega_m = if tau_s.abs() > SMALL {
        pg.omega_carrier(p_em1 / tau_s, omega_r)
    } else {
        map.omega_idle()
    };
    // (A speed on a limit up to rounding is on it.)
    let (w_lo, w_hi) = (map.omega_idle(), map.omega_max());
    if omega_m < w_lo * (1.0 - SMALL) || omega_m > w_hi * (1.0 + SMALL) {
        *flags |= clamp::P_EM1;
    }
    omega_m = omega_m.clampf(w_lo, w_hi);
    let (lo, hi) = (map.tau_drag(omega_m), map.tau_max(omega_m));
    if tau_m > hi {
        *flags |= clamp::ENGINE;
        tau_m = hi;
    } else if tau_m < lo {
        tau_m = lo;
    }
    // MG1 reacts the sun's torque τ_m/(Z+1) at the sun's speed
    // (3.82): beyond its power limits it cannot hold the
    // engine's speed, so the engine's torque is cut to what MG1
    // can react (not below the drag torque).
    let omega_s = pg.omega_sun(omega_m, omega_r);
    let p1 = pg.sun_torque_of_engine(tau_m) * omega_s;
    let p1_lim = p1.clampf(mg1.p_em_min, mg1.p_em_max);
    if (p1 - p1_lim).abs() > tol_at(p1) && omega_s.abs() > SMALL {
        *flags |= clamp::ENGINE;
        tau_m = pg.engine_torque_of_mg1(p1_lim, omega_s).clampf(lo, hi);
    }
    (tau_m, omega_m)
}
