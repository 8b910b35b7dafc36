//! The parallel HEV's step: the engine and the ISG on one crank behind
//! the clutch and gearbox (thesis 2.1.3).

use super::clamp::{self, clamp_to, limit};
use super::{CrankStep, Ctx, Outcome, Plant, Setpoints};
use crate::drivetrain::StepDemand;
use crate::numeric::SMALL;

impl Plant {
    /// The P-HEV's step with setpoints `sp` in context `c`, the crank's
    /// speeds and map look-ups `crank` found ([`Plant::crank_step`]).
    pub(super) fn parallel(
        &self,
        d: &StepDemand,
        c: &Ctx,
        crank: &CrankStep,
        sp: &Setpoints,
    ) -> Outcome {
        let isg = self.vehicle.machine1.as_ref().expect("validated: machine1");
        let mut o = Outcome::default();
        if sp.p_em2.abs() > 1.0 {
            o.clamped |= clamp::P_EM2; // a P-HEV has no second machine
        }
        let p_l = c.p_l;
        // ISG power that keeps the battery within its bounds: P_e = P_L + P_b.
        let p_em_lo = isg.p_em_of_p_e(p_l + c.p_b_lo).max(isg.p_em_min);
        let p_em_hi = isg.p_em_of_p_e(p_l + c.p_b_hi).min(isg.p_em_max);
        let gear = self.gear_speed(d).filter(|w| *w > SMALL);
        let p_em;
        if sp.engine_on {
            let want = clamp_to(
                sp.p_em1,
                isg.p_em_min,
                isg.p_em_max,
                clamp::P_EM1,
                &mut o.clamped,
            );
            let allowed = clamp_to(
                want,
                p_em_lo,
                p_em_hi.max(p_em_lo),
                clamp::BATTERY,
                &mut o.clamped,
            );
            p_em = self.crank_at(crank, allowed, &mut o);
        } else {
            // Engine off, no drag (3.58): the ISG alone drives or recovers
            // through the clutch and gearbox, within what the battery allows.
            o.omega_d = gear.unwrap_or(0.0);
            let (target, phys_lo, phys_hi) = match gear {
                None => (0.0, 0.0, 0.0),
                Some(_) if c.p_pt >= 0.0 => (-c.p_pt, isg.p_em_min, 0.0),
                Some(_) => (
                    clamp_to(sp.p_em1, 0.0, -c.p_pt, clamp::P_EM1, &mut o.clamped),
                    0.0,
                    isg.p_em_max.min(-c.p_pt),
                ),
            };
            p_em = limit(target, phys_lo, phys_hi, p_em_lo, p_em_hi, &mut o.clamped);
            o.p_wheels = if gear.is_some() { -p_em } else { 0.0 };
        }
        let p_e = isg.p_e_of_p_em(p_em);
        o.shed_load(p_e, p_l, c.p_b_lo);
        o.p_em1 = p_em;
        o.p_e1 = p_e;
        o.p_machine_loss = isg.loss(p_em);
        o
    }
}
