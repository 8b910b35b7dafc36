//! The series HEV's step: the engine-generator set on its e-line, MG2
//! driving the wheels (thesis 2.1.2).

use super::clamp::{self, clamp_to, shed_load};
use super::{Ctx, Outcome, Plant, Setpoints};
use crate::drivetrain::StepDemand;

impl Plant {
    pub(super) fn series(&self, d: &StepDemand, c: &Ctx, sp: &Setpoints) -> Outcome {
        let v = &self.vehicle;
        let gen = v.generator.as_ref().expect("validated: generator");
        let mg2 = v.machine2.as_ref().expect("validated: machine2");
        let eline = self.eline.as_ref().expect("series HEV has an e-line");
        let mut o = Outcome {
            omega_d: self.gear_speed(d).unwrap_or(0.0),
            ..Outcome::default()
        };
        // Engine-generator set.
        let mut p_m = if sp.engine_on {
            clamp_to(
                sp.p_em1,
                0.0,
                gen.p_max.min(eline.p_max()),
                clamp::P_EM1,
                &mut o.clamped,
            )
        } else {
            if sp.p_em1.abs() > 1.0 {
                o.clamped |= clamp::P_EM1;
            }
            0.0
        };
        // MG2 follows the traction demand; in braking it recovers what the
        // setpoint asks within its share.
        let mut p_em2 = self.series_p_em2(c.p_pt, sp.p_em2, &mut o.clamped);
        let mut p_l = c.p_l;
        let balance = |p_m: f64, p_em2: f64, p_l: f64| self.series_balance(p_m, p_em2, p_l);
        let mut p_b = balance(p_m, p_em2, p_l);
        if p_b < c.p_b_lo - c.tol {
            o.clamped |= clamp::BATTERY;
            // Less traction from MG2 (unmet), then less load.
            if p_em2 < 0.0 {
                let need_e2 = c.p_b_lo + p_l - gen.p_g(p_m);
                p_em2 = mg2.p_em_of_p_e(need_e2.min(0.0)).max(p_em2);
            }
            let (delivered, b, short) = shed_load(balance(p_m, p_em2, 0.0), p_l, c.p_b_lo);
            p_l = delivered;
            p_b = b;
            o.p_unmet_load = short;
        } else if p_b > c.p_b_hi + c.tol {
            o.clamped |= clamp::BATTERY;
            // Less regeneration (more friction braking), then less generation.
            if p_em2 > 0.0 {
                let allow_e2 = c.p_b_hi + p_l - gen.p_g(p_m);
                p_em2 = mg2.p_em_of_p_e(allow_e2.max(0.0)).min(p_em2);
            }
            p_b = balance(p_m, p_em2, p_l);
            if p_b > c.p_b_hi {
                let allow_g = (c.p_b_hi + p_l - mg2.p_e_of_p_em(p_em2)).max(0.0);
                p_m = (allow_g / gen.eta_g).min(p_m);
                p_b = balance(p_m, p_em2, p_l);
            }
        }
        if sp.engine_on {
            let (tau, omega) = eline.operating_point(p_m);
            o.on = true;
            o.tau_m = tau;
            o.omega_m = omega;
            o.fuel_rate = eline.fuel_rate(p_m);
        }
        o.p_m = p_m;
        o.p_em1 = p_m;
        o.p_e1 = gen.p_g(p_m);
        o.p_em2 = p_em2;
        o.p_e2 = mg2.p_e_of_p_em(p_em2);
        o.p_wheels = -p_em2;
        o.p_machine_loss = gen.loss(p_m) + mg2.loss(p_em2);
        o.p_b = p_b;
        o.p_l = p_l;
        o
    }
}
