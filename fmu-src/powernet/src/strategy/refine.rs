//! The decision beyond a class' candidates: the drivability rule that
//! compares them ([`Evaluated::beats`]), the setpoints the control model
//! applied ([`Controller::applied`]), the stationary points of `J` with the
//! battery's quadratic losses ([`Controller::stationary_points`]) and the
//! fallback for the most delivery ([`Controller::most_delivery`]).

use super::tie::{self, Choice};
use super::{power_split, Controller, Measurement};
use crate::drivetrain::StepDemand;
use crate::plant::{Setpoints, StepReport};
use crate::vehicle::VehicleClass;

/// A candidate with the control model's report of it and its cost `J`
/// \[g/s\].
#[derive(Clone, Copy, Debug)]
pub(super) struct Evaluated {
    pub(super) sp: Setpoints,
    pub(super) r: StepReport,
    pub(super) cost: f64,
}

/// Points of the grid of [`Controller::most_delivery`].
const MOST_DELIVERY_GRID: usize = 64;

/// Unmet power \[W\] below which two candidates count as delivering the
/// same: the rounding of the plant's clamps.
pub(super) const UNMET_TIE: f64 = 1e-6;

impl Evaluated {
    /// Demand it leaves unmet, traction and loads \[W\].
    pub(super) fn short(&self) -> f64 {
        self.r.flows.p_unmet + self.r.flows.p_unmet_load
    }

    /// Drivability first: whether `self` leaves less demand (traction and
    /// load) unmet than `other` (beyond [`UNMET_TIE`]), or as much at a
    /// lower cost (ties to the lower battery activity, [`tie::better`]).
    pub(super) fn beats(&self, other: &Evaluated) -> bool {
        let (a, b) = (self.short(), other.short());
        if a < b - UNMET_TIE {
            return true;
        }
        if a > b + UNMET_TIE {
            return false;
        }
        tie::better(
            Choice::new(self.cost, self.r.flows.p_b),
            Choice::new(other.cost, other.r.flows.p_b),
        )
    }
}

impl Controller {
    /// `e` with the setpoints the control model applied in place of the
    /// ones asked for, where the model clamped them and the applied ones
    /// give the same step unclamped: the plant then has nothing to clamp
    /// (a candidate beyond a limit the controller knows, e.g. a charging
    /// power above `P_b,max`, stands for the limit itself).
    pub(super) fn applied(&self, d: &StepDemand, e: Evaluated, lambda: f64) -> Evaluated {
        if e.r.clamped == 0 {
            return e;
        }
        let sp = self.model.setpoints_of(d, &e.r, e.sp.p_l);
        let r = self.model.evaluate(d, &sp);
        let again = Evaluated {
            sp,
            cost: self.cost(&r, lambda),
            r,
        };
        // The same step up to the rounding of the map's inversions.
        let same = again.cost <= e.cost + 1e-9 * e.cost.abs().max(1e-3)
            && again.short() <= e.short() + UNMET_TIE;
        if r.clamped.count_ones() < e.r.clamped.count_ones() && same {
            again
        } else {
            e
        }
    }

    /// Where every candidate leaves demand unmet (a climb or a cycle beyond
    /// the vehicle, an empty battery): the setpoints that deliver the most
    /// are not among the breakpoints of `J`, so a grid of the engine-on
    /// setpoint over its range (for the S/P-HEV: the point of the largest
    /// feasible demand, `Controller::power_split_most`) and engine-off are
    /// evaluated; appended to
    /// `evals`, whose best by the drivability rule then wins.
    pub(super) fn most_delivery(
        &self,
        d: &StepDemand,
        m: &Measurement,
        lambda: f64,
        evals: &mut Vec<Evaluated>,
    ) {
        let v = self.model.vehicle();
        let on = |p_em1: f64, p_em2: f64| Setpoints {
            engine_on: true,
            p_em1,
            p_em2,
            p_l: m.p_l,
        };
        let mut sps: Vec<Setpoints> = Vec::with_capacity(80);
        let grid = |lo: f64, hi: f64| {
            (0..=MOST_DELIVERY_GRID)
                .map(move |k| lo + (hi - lo) * k as f64 / MOST_DELIVERY_GRID as f64)
        };
        match v.class {
            VehicleClass::Conventional => {
                let alt = v.alternator.as_ref().expect("validated");
                let w = self.crank_speed(d);
                sps.extend(grid(0.0, alt.p_e_max(w)).map(|p_e| on(alt.p_g(p_e, w), 0.0)));
            }
            VehicleClass::SeriesHev => {
                let gen = v.generator.as_ref().expect("validated");
                let p_max = gen
                    .p_max
                    .min(self.model.eline().expect("series HEV").p_max());
                sps.extend(grid(0.0, p_max).map(|p| on(p, 0.0)));
            }
            VehicleClass::ParallelHev => {
                let isg = v.machine1.as_ref().expect("validated");
                sps.extend(grid(isg.p_em_min, isg.p_em_max).map(|p| on(p, 0.0)));
            }
            VehicleClass::PowerSplitHev => {
                if let Some(sp) = self.power_split_most(d, m, lambda) {
                    sps.push(sp);
                }
            }
        }
        if v.class != VehicleClass::Conventional {
            let mach = v
                .machine2
                .as_ref()
                .or(v.machine1.as_ref())
                .expect("validated");
            let off = |p: f64| Setpoints {
                engine_on: false,
                ..on(p, p)
            };
            sps.push(off(0.0));
            sps.push(off(mach.p_em_min));
        }
        let model = self.model.evaluator(d);
        for sp in sps {
            let r = model.evaluate(&sp);
            evals.push(Evaluated {
                sp,
                cost: self.cost(&r, lambda),
                r,
            });
        }
    }

    /// The S/P-HEV's setpoints of the most delivery with the engine on: the
    /// largest share of the powertrain's demand for which the feasible set
    /// `Q` of [`power_split`] is not empty (bisection to 10⁻⁶ of the demand),
    /// its least-cost point, asked for at the step's true demand (MG1's
    /// power that holds that point's engine speed, (3.82); the engine then
    /// runs at full torque and the rest stays unmet). `None` where no share
    /// is feasible.
    pub(super) fn power_split_most(
        &self,
        d: &StepDemand,
        m: &Measurement,
        lambda: f64,
    ) -> Option<Setpoints> {
        let model = self.power_split_model()?;
        let (lo, hi) = self.model.battery_bounds(d.h);
        let (w_r, p_pt) = (m.w_d, self.model.powertrain_share(m.p_d));
        if !(w_r > 0.0 && p_pt > 0.0) {
            return None;
        }
        let at = |p_pt: f64| {
            model.minimize(&power_split::Step {
                p_pt,
                omega_r: w_r,
                p_l: m.p_l,
                p_b_lo: lo,
                p_b_hi: hi,
                lambda,
            })
        };
        let (mut a, mut b) = (0.0, p_pt);
        let mut best = at(a)?;
        while b - a > 1e-6 * p_pt {
            let mid = 0.5 * (a + b);
            match at(mid) {
                Some(c) => (a, best) = (mid, c),
                None => b = mid,
            }
        }
        Some(Setpoints {
            engine_on: true,
            p_em1: self.model.mg1_setpoint_at(d, best.p_em2, best.omega_m)?,
            p_em2: best.p_em2,
            p_l: m.p_l,
        })
    }

    /// With quadratic battery losses (2.15), `J` is convex, not linear,
    /// between two neighbouring breakpoints of the candidates' linear parts
    /// (fuel and `P_b` linear in the setpoint there): its minimum may lie
    /// inside. For each pair of candidates that differ in `P_em1` only
    /// (engine on, the same `P_em2` and load), unclamped and as short of
    /// demand as the best, the stationary point of `J` on the line through
    /// them ([`Battery::p_s_at_slope`](crate::battery::Battery::p_s_at_slope),
    /// the wear's `½μ|P_s|` folded into the side's λ) is evaluated by the
    /// model where that line predicts a cost below the best; appended to
    /// `evals`.
    pub(super) fn stationary_points(
        &self,
        d: &StepDemand,
        lambda: f64,
        evals: &mut Vec<Evaluated>,
    ) {
        let bat = &self.model.vehicle().battery;
        let Some(best) = evals
            .iter()
            .copied()
            .reduce(|b, e| if e.beats(&b) { e } else { b })
        else {
            return;
        };
        let key = |e: &Evaluated| (!e.r.engine_on, e.sp.p_l, e.sp.p_em2, e.sp.p_em1);
        evals.sort_by(|a, b| {
            key(a)
                .partial_cmp(&key(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        let n = evals.len();
        let mut bar = best.cost - 1e-12 * best.cost.abs().max(1e-9);
        for i in 1..n {
            let (a, b) = (evals[i - 1], evals[i]);
            let dx = b.sp.p_em1 - a.sp.p_em1;
            let usable = |e: &Evaluated| {
                e.r.engine_on && e.r.clamped == 0 && (e.short() - best.short()).abs() <= UNMET_TIE
            };
            if !(a.r.engine_on
                && a.sp.p_l == b.sp.p_l
                && a.sp.p_em2 == b.sp.p_em2
                && dx > 1e-9 * a.sp.p_em1.abs().max(1.0)
                && usable(&a)
                && usable(&b))
            {
                continue;
            }
            let (fa, pa) = (&a.r.flows, a.r.flows.p_b);
            let s_f = (b.r.flows.fuel_rate - fa.fuel_rate) / dx;
            let s_b = (b.r.flows.p_b - pa) / dx;
            if s_f == 0.0 || s_b == 0.0 {
                continue;
            }
            // Each side of P_s = 0 with its λ: J = f − (λ ∓ ½μ)·P_s + const
            // (one λ for both without wear).
            let at_a = fa.fuel_rate - lambda * fa.p_s + 0.5 * self.mu * fa.p_s.abs();
            for (lam, charging) in [
                (lambda - 0.5 * self.mu, true),
                (lambda + 0.5 * self.mu, false),
            ] {
                if self.mu == 0.0 && !charging {
                    break;
                }
                let Some(p_s) = bat.p_s_at_slope(lam * s_b / s_f) else {
                    continue;
                };
                if self.mu != 0.0 && (p_s > 0.0) != charging {
                    continue;
                }
                let x = a.sp.p_em1 + (bat.p_b_of_p_s(p_s) - pa) / s_b;
                if !(x > a.sp.p_em1 && x < b.sp.p_em1) {
                    continue;
                }
                let predicted = a.cost - at_a + fa.fuel_rate + s_f * (x - a.sp.p_em1) - lam * p_s;
                if predicted >= bar {
                    continue;
                }
                let sp = Setpoints { p_em1: x, ..a.sp };
                let r = self.model.evaluate(d, &sp);
                let e = Evaluated {
                    sp,
                    cost: self.cost(&r, lambda),
                    r,
                };
                bar = bar.min(e.cost);
                evals.push(e);
            }
        }
    }
}
