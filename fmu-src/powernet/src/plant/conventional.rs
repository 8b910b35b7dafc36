//! The conventional vehicle's step: the engine on a manual gearbox with
//! the alternator on its crank (thesis 2.1.1).

use super::clamp::{self, clamp_to};
use super::{CrankStep, Ctx, Outcome, Plant, Setpoints};
use crate::machine::AltRow;
use crate::numeric::Clampf;
use crate::numeric::SMALL;

/// What the conventional vehicle's evaluations over one demand share
/// beside the crank's ([`Plant::conventional_step`]): the alternator map at
/// the crank speed and its limits there.
#[derive(Clone, Copy, Debug)]
pub(super) struct ConventionalStep {
    /// The alternator map's row at the crank speed ω, its columns
    /// interpolated.
    alt: AltRow,
    /// Maximum electric output `P_e,max(ω)` \[W\] (6.10).
    p_e_max: f64,
    /// Mechanical input at no output `P_g(0 | ω)` \[W\] (6.2).
    p_g_min: f64,
    /// Mechanical input at the maximum output `P_g(P_e,max | ω)` \[W\] (6.2).
    p_g_max: f64,
}

impl Plant {
    /// The conventional step's shared part beside the crank's `crank`
    /// ([`Plant::crank_step`]; the alternator's map depends on its speed):
    /// the alternator at the crank speed.
    pub(super) fn conventional_step(&self, crank: &CrankStep) -> ConventionalStep {
        let alt = self
            .vehicle
            .alternator
            .as_ref()
            .expect("validated: alternator");
        let row = alt.row_at(crank.omega);
        let a = &row.at;
        let p_e_max = alt.p_e_max_at(a);
        ConventionalStep {
            p_e_max,
            p_g_min: alt.p_g_at(0.0, a),
            p_g_max: alt.p_g_at(p_e_max, a),
            alt: row,
        }
    }

    /// The conventional vehicle's step with setpoints `sp` in context `c`,
    /// its shared parts `s` and `crank` found ([`Plant::conventional_step`],
    /// [`Plant::crank_step`]).
    pub(super) fn conventional_at(
        &self,
        s: &ConventionalStep,
        crank: &CrankStep,
        c: &Ctx,
        sp: &Setpoints,
    ) -> Outcome {
        let half = self.conventional_alternator(s, c, sp);
        self.conventional_crank(s, crank, c, half)
    }

    /// The first half of [`Plant::conventional_at`]: the alternator's
    /// output for the setpoints and the battery's bounds, and its input.
    #[inline]
    pub(super) fn conventional_alternator(
        &self,
        s: &ConventionalStep,
        c: &Ctx,
        sp: &Setpoints,
    ) -> AlternatorHalf {
        let alt = self
            .vehicle
            .alternator
            .as_ref()
            .expect("validated: alternator");
        let mut clamped = 0;
        if !sp.engine_on {
            clamped |= clamp::ENGINE_ON; // no stop-start: the engine runs
        }
        let (row, p_e_max) = (&s.alt, s.p_e_max);
        let p_g_req = clamp_to(sp.p_em1, s.p_g_min, s.p_g_max, clamp::P_EM1, &mut clamped);
        // The inversion in the row's cells, (6.2) solved for P_e.
        let (p_e_asked, p_g_asked) = alt.p_e_of_p_g_row(p_g_req, row, p_e_max, s.p_g_max);
        // The battery takes P_b = P_e − P_L within its bounds.
        let lo = (c.p_l + c.p_b_lo).clampf(0.0, p_e_max);
        let hi = (c.p_l + c.p_b_hi).clampf(lo, p_e_max.max(lo));
        let p_e = clamp_to(p_e_asked, lo, hi, clamp::BATTERY, &mut clamped);
        // P_g(P_e | ω) (6.2), known unless the battery moved P_e.
        let p_g_want = if p_e.to_bits() == p_e_asked.to_bits() {
            p_g_asked
        } else {
            alt.p_g_at(p_e, &row.at)
        };
        AlternatorHalf {
            clamped,
            p_e,
            p_g_want,
        }
    }

    /// The second half of [`Plant::conventional_at`]: the crank with the
    /// alternator's input `h.p_g_want` on it, and the loads.
    #[inline]
    pub(super) fn conventional_crank(
        &self,
        s: &ConventionalStep,
        crank: &CrankStep,
        c: &Ctx,
        h: AlternatorHalf,
    ) -> Outcome {
        let mut o = Outcome {
            clamped: h.clamped,
            ..Outcome::default()
        };
        let (mut p_e, p_g_want) = (h.p_e, h.p_g_want);
        let p_g = self.crank_at(crank, p_g_want, &mut o);
        if p_g < p_g_want - SMALL {
            let alt = self
                .vehicle
                .alternator
                .as_ref()
                .expect("validated: alternator");
            p_e = alt.p_e_of_p_g_row(p_g, &s.alt, p_e, p_g_want).0;
        }
        // Alternator at its limit and the battery empty: loads go short.
        o.shed_load(p_e, c.p_l, c.p_b_lo);
        o.p_em1 = p_g;
        o.p_e1 = p_e;
        o.p_machine_loss = p_g - p_e;
        o
    }
}

/// The alternator's half of a conventional step
/// ([`Plant::conventional_alternator`]).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct AlternatorHalf {
    /// Clamp flags so far.
    clamped: u32,
    /// Electric output `P_e` \[W\] within the battery's bounds.
    p_e: f64,
    /// Its mechanical input `P_g(P_e | ω)` \[W\] (6.2).
    p_g_want: f64,
}
