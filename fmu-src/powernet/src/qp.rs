//! QP and MPC for the conventional vehicle (thesis 6.4–6.5): the
//! alternator power and, with PDM, the flexible load power over a known
//! cycle, as the quadratic programme (6.15)–(6.29), solved with Clarabel.
//!
//! Per period `k` (length `ΔT_k`, the cycle's steps) the decision variables
//! are `x(k) = [P_s, ΔP_L, P_a]` (6.20)–(6.21), in kW inside the solver:
//!
//! * engine: the fuel rate is the local linear fit (6.16) `α₁·P_g + α₀` of
//!   the plant's fuel over the alternator's input range at the period's
//!   engine speed (the plant evaluated at no and at full alternator output);
//! * alternator: the quadratic fit (6.17) `P_g ≈ γ₂P_e² + γ₁P_e + γ₀`
//!   ([`crate::machine::Alternator::quadratic_fit`]);
//! * battery (6.18)–(6.19): `P_b = β·P_s² + P_a`, `P_a ≥ η⁻·P_s`,
//!   `P_a ≥ P_s/η⁺`; the alternator's output `P_e = P_b + P̄_L + ΔP_L`.
//!
//! Cost (6.21)–(6.25): `ΔT·α₁·[γ₂(P_a + P̄_L + ΔP_L)² + γ₁(P_a + P̄_L + ΔP_L)
//! + (γ₁ + 2γ₂P̄_L)·β·P_s²]`, the second-order expansion of the thesis with
//! the `β` term of (6.24), plus 1e-9 g/kJ on `P_a` so that the epigraph
//! (6.19) is tight where the fuel does not depend on `P_e` (fuel cut-off).
//!
//! Constraints per period: (6.19); `0 ≤ P_e ≤ P_e,max(ω)` with `β·P_s²`
//! left out as in (6.26); `P_b,min ≤ P_a ≤ P_b,max` (6.11); `P_L,min ≤ P̄_L +
//! ΔP_L ≤ P_L,max` (6.28); with PDM the load energy (6.29) `Σ_{i≤k} ΔP_L·ΔT
//! ≥ 0` (`P̄_L = P_L,min + pdm_extra`, `E_L,min(t) = P̄_L·t`); with PSM
//! `ΔP_L = 0`; and the end point (6.27) `E_s(0) + Σ P_s·ΔT ≥ E_s,ref`.
//!
//! The full horizon solves one QP over the cycle; MPC with horizon `N_p`
//! solves, at each period, the QP over the next `N_p` periods from the
//! plant's present `E_s` (end point at the horizon's end, load energy from
//! what the loads took so far) and applies the first period. The setpoints
//! (`P_g = P_g(P_e | ω)` exactly, not its fit, and `P_L`) go through the
//! plant, which gives the fuel.

use crate::cycle::Cycle;
use crate::drivetrain::StepDemand;
use crate::numeric::Clampf;
use crate::plant::{Plant, Setpoints};
use crate::schedule::Schedule;
use crate::vehicle::VehicleClass;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use std::time::Instant;

/// What to solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QpOptions {
    /// Prediction horizon `N_p` in periods; `None`: the whole cycle at once.
    pub horizon: Option<usize>,
    /// PDM: the average power the flexible load must take above `P_L,min`
    /// \[W\]; 0: PSM (the loads take `P_L`).
    pub pdm_extra: f64,
    /// `E_s,ref` \[J\] of the end point (6.27); `None`: `E_s(0)`.
    pub e_ref: Option<f64>,
}

impl Default for QpOptions {
    fn default() -> Self {
        QpOptions {
            horizon: None,
            pdm_extra: 0.0,
            e_ref: None,
        }
    }
}

/// The result of a QP or MPC run through the plant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct QpResult {
    /// Fuel the plant used \[g\] and the fuel the (first) QP predicted \[g\].
    pub m_fuel: f64,
    pub m_fuel_predicted: f64,
    /// State of energy at the start and the end (fractions).
    pub soe_0: f64,
    pub soe_end: f64,
    /// Mean load power \[W\].
    pub p_l_mean: f64,
    /// Setpoints applied per period.
    pub setpoints: Vec<Setpoints>,
    /// QPs solved, and those that did not reach a solution (their period
    /// got the baseline setpoints).
    pub solves: usize,
    pub failures: usize,
    /// Wall time of the solves \[s\].
    pub t_solve: f64,
}

impl QpResult {
    /// The setpoints applied as a schedule for periods of `h` \[s\] from
    /// `t_start` \[s\] (for a controller's `strategy = schedule`); with
    /// PDM the rows set the loads.
    pub fn to_schedule(&self, t_start: f64, h: f64, pdm: bool) -> Result<Schedule, String> {
        Schedule::from_steps(t_start, h, &self.setpoints, pdm)
    }
}

/// The reduced model of one period (6.16)–(6.17).
#[derive(Clone, Copy, Debug, Default)]
struct Period {
    h: f64,
    omega: f64,
    /// Fuel slope against alternator input \[g/J\] and the fuel rate at no
    /// alternator input \[g/s\] (6.16): `ṁ ≈ α₀ + α₁·P_g`.
    alpha_1: f64,
    alpha_0: f64,
    /// (6.17): \[γ₂, γ₁, γ₀\].
    gamma: [f64; 3],
    p_e_max: f64,
}

/// Sparse matrix in triplets, summed into CSC (upper triangle only for `P`);
/// the QPs of this module and of [`crate::ehorizon`] are built with it.
pub(crate) struct Triplets {
    m: usize,
    n: usize,
    t: Vec<(usize, usize, f64)>,
}

impl Triplets {
    pub(crate) fn new(m: usize, n: usize) -> Triplets {
        Triplets {
            m,
            n,
            t: Vec::new(),
        }
    }

    pub(crate) fn push(&mut self, i: usize, j: usize, v: f64) {
        if v != 0.0 {
            self.t.push((i, j, v));
        }
    }

    pub(crate) fn csc(mut self) -> CscMatrix<f64> {
        self.t.sort_by_key(|&(i, j, _)| (j, i));
        let mut colptr = vec![0usize; self.n + 1];
        let mut rowval = Vec::with_capacity(self.t.len());
        let mut nzval: Vec<f64> = Vec::with_capacity(self.t.len());
        let mut last: Option<(usize, usize)> = None;
        for &(i, j, v) in &self.t {
            if last == Some((i, j)) {
                *nzval.last_mut().expect("an entry") += v;
                continue;
            }
            rowval.push(i);
            nzval.push(v);
            colptr[j + 1] += 1;
            last = Some((i, j));
        }
        for j in 0..self.n {
            colptr[j + 1] += colptr[j];
        }
        CscMatrix::new(self.m, self.n, colptr, rowval, nzval)
    }
}

/// Fuel of 1 kJ of `P_a` where nothing else costs \[g/kJ·s\].
const EPIGRAPH_WEIGHT: f64 = 1e-9;

/// The QP over `periods` from battery energy `e_0` \[J\] to `e_ref` \[J\];
/// `load_credit` \[J\]: what the flexible load took above `P̄_L` so far.
/// Returns `x` (kW) and the predicted fuel \[g\], or `None` when the solver
/// finds no solution.
#[allow(clippy::too_many_arguments)]
fn solve_window(
    periods: &[Period],
    plant: &Plant,
    e_0: f64,
    e_ref: f64,
    p_l_bar: f64,
    pdm: bool,
    load_credit: f64,
) -> Option<(Vec<f64>, f64)> {
    let v = plant.vehicle();
    let b = &v.battery;
    let loads = &v.loads;
    let n = periods.len();
    // With PDM, n more variables: the load energy above P̄_L so far [kJ].
    let nx = if pdm { 4 * n } else { 3 * n };
    let ie = |k: usize| 3 * n + k;
    let (is, il, ia) = (|k: usize| 3 * k, |k: usize| 3 * k + 1, |k: usize| 3 * k + 2);
    let kw = 1e-3;
    let l_bar = p_l_bar * kw;
    let mut p = Triplets::new(nx, nx);
    let mut q = vec![0.0; nx];
    let mut constant = 0.0;
    for (k, pd) in periods.iter().enumerate() {
        let [g2, g1, g0] = pd.gamma;
        // In kW: γ₂ per kW² = γ₂·1e6 W, γ₁ dimensionless, γ₀ in kW.
        let c2 = pd.h * pd.alpha_1 * g2 * 1e6;
        let c1 = pd.h * pd.alpha_1 * g1 * 1e3;
        // c2·(a + l + L̄)² + c1·(a + l + L̄) + β term on s.
        p.push(ia(k), ia(k), 2.0 * c2);
        p.push(il(k), il(k), 2.0 * c2);
        p.push(il(k), ia(k), 2.0 * c2);
        let lin = 2.0 * c2 * l_bar + c1;
        q[ia(k)] += lin + EPIGRAPH_WEIGHT * pd.h;
        q[il(k)] += lin;
        // (6.24): α₁(γ₁ + 2γ₂P̄_L)·β·P_s², β per W → per kW ×1e3.
        let beta = b.beta * 1e3;
        p.push(
            is(k),
            is(k),
            2.0 * pd.h * pd.alpha_1 * (g1 + 2.0 * g2 * p_l_bar) * beta * 1e3,
        );
        constant += c2 * l_bar * l_bar + c1 * l_bar + pd.h * (pd.alpha_1 * g0 + pd.alpha_0);
    }
    // Constraints A x ≤ b.
    let mut rows: Vec<(Vec<(usize, f64)>, f64)> = Vec::with_capacity(8 * n + 1);
    for (k, pd) in periods.iter().enumerate() {
        rows.push((vec![(is(k), b.eta_minus), (ia(k), -1.0)], 0.0));
        rows.push((vec![(is(k), 1.0 / b.eta_plus), (ia(k), -1.0)], 0.0));
        rows.push((vec![(ia(k), 1.0), (il(k), 1.0)], pd.p_e_max * kw - l_bar));
        rows.push((vec![(ia(k), -1.0), (il(k), -1.0)], l_bar));
        rows.push((vec![(ia(k), 1.0)], b.p_b_max * kw));
        rows.push((vec![(ia(k), -1.0)], -b.p_b_min * kw));
        let (lo, hi) = if pdm {
            (loads.p_l_min - p_l_bar, loads.p_l_max - p_l_bar)
        } else {
            (0.0, 0.0)
        };
        rows.push((vec![(il(k), 1.0)], hi * kw));
        rows.push((vec![(il(k), -1.0)], -lo * kw));
    }
    // (6.29) with the running sums e_k = e_{k−1} + ΔP_L(k)·ΔT_k (sparse):
    // −e_k ≤ credit.
    let mut eq: Vec<(Vec<(usize, f64)>, f64)> = Vec::new();
    if pdm {
        for (k, pd) in periods.iter().enumerate() {
            let mut row = vec![(ie(k), 1.0), (il(k), -pd.h)];
            if k > 0 {
                row.push((ie(k - 1), -1.0));
            }
            eq.push((row, 0.0));
            rows.push((vec![(ie(k), -1.0)], load_credit * kw));
        }
    }
    // (6.27): −Σ P_s·ΔT ≤ E_s(0) − E_s,ref.
    rows.push((
        (0..n).map(|k| (is(k), -periods[k].h)).collect(),
        (e_0 - e_ref) * kw,
    ));
    let n_eq = eq.len();
    let mut a = Triplets::new(n_eq + rows.len(), nx);
    let mut bvec = Vec::with_capacity(n_eq + rows.len());
    for (r, (row, rhs)) in eq.into_iter().chain(rows).enumerate() {
        for (j, x) in row {
            a.push(r, j, x);
        }
        bvec.push(rhs);
    }
    let m = bvec.len();
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .ok()?;
    let (pm, am) = (p.csc(), a.csc());
    let cones = [ZeroConeT(n_eq), NonnegativeConeT(m - n_eq)];
    let mut solver = DefaultSolver::new(&pm, &q, &am, &bvec, &cones, settings).ok()?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        _ => return None,
    }
    let x = solver.solution.x.clone();
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some((x, solver.solution.obj_val + constant))
}

/// The periods of `cycle` with steps of `h` \[s\] and their reduced models,
/// from the plant model (at its present state of energy).
fn periods(plant: &Plant, cycle: &Cycle, h: f64) -> (Vec<Period>, Vec<StepDemand>) {
    let alt = plant.vehicle().alternator.as_ref().expect("validated");
    let p_l = plant.vehicle().loads.p_l;
    let n = ((cycle.t_end() - cycle.t_start()) / h).round().max(1.0) as usize;
    let mut segments = Vec::new();
    let mut out = Vec::with_capacity(n);
    let mut demands = Vec::with_capacity(n);
    for k in 0..n {
        let t0 = cycle.t_start() + k as f64 * h;
        let t1 = if k + 1 == n { cycle.t_end() } else { t0 + h };
        cycle.segments_into(t0, t1, &mut segments);
        let d = plant.vehicle().drivetrain.step(&segments);
        let at = |p_g: f64| {
            plant.evaluate(
                &d,
                &Setpoints {
                    engine_on: true,
                    p_em1: p_g,
                    p_em2: 0.0,
                    p_l,
                },
            )
        };
        let r0 = at(0.0);
        let omega = r0.omega_m;
        let p_e_max = alt.p_e_max(omega);
        let (g_lo, g_hi) = (alt.p_g(0.0, omega), alt.p_g(p_e_max, omega));
        let (f_lo, f_hi) = (at(g_lo).flows.fuel_rate, at(g_hi).flows.fuel_rate);
        let alpha_1 = if g_hi > g_lo {
            ((f_hi - f_lo) / (g_hi - g_lo)).max(0.0)
        } else {
            0.0
        };
        out.push(Period {
            h: d.h,
            omega,
            alpha_1,
            alpha_0: f_lo - alpha_1 * g_lo,
            gamma: alt.quadratic_fit(omega),
            p_e_max,
        });
        demands.push(d);
    }
    (out, demands)
}

/// The QP (`horizon: None`) or MPC strategy for the conventional `plant` on
/// `cycle` with periods of `h` \[s\], run through the plant (module doc).
pub fn run(mut plant: Plant, cycle: &Cycle, h: f64, opts: &QpOptions) -> Result<QpResult, String> {
    if plant.vehicle().class != VehicleClass::Conventional {
        return Err("the QP of chapter 6 is defined for the conventional vehicle".into());
    }
    if !(h.is_finite() && h > 0.0)
        || opts.horizon == Some(0)
        || opts.pdm_extra.is_nan()
        || opts.pdm_extra < 0.0
    {
        return Err("the period and the horizon must be positive, pdm_extra not negative".into());
    }
    plant.auto_gear = !cycle.has_gear_schedule();
    let pdm = opts.pdm_extra > 0.0;
    plant.flexible_loads = pdm;
    let loads = plant.vehicle().loads.clone();
    let p_l_bar = if pdm {
        (loads.p_l_min + opts.pdm_extra).min(loads.p_l_max)
    } else {
        loads.p_l
    };
    let (per, _) = periods(&plant, cycle, h);
    let n = per.len();
    let e_0 = plant.e_s;
    let e_ref = opts.e_ref.unwrap_or(e_0);
    let alt = plant.vehicle().alternator.clone().expect("validated");
    let mut r = QpResult {
        soe_0: plant.soe(),
        ..QpResult::default()
    };
    let t0 = Instant::now();
    let mut full: Option<Vec<f64>> = None;
    if opts.horizon.is_none() {
        let (x, fuel) = solve_window(&per, &plant, e_0, e_ref, p_l_bar, pdm, 0.0)
            .ok_or("the QP over the cycle has no solution")?;
        r.m_fuel_predicted = fuel;
        r.solves = 1;
        full = Some(x);
    }
    let mut segments = Vec::new();
    let mut credit = 0.0;
    let mut p_l_sum = 0.0;
    for k in 0..n {
        let x = match (&full, opts.horizon) {
            (Some(x), _) => Some(x[3 * k..3 * k + 3].to_vec()),
            (None, Some(np)) => {
                let end = (k + np).min(n);
                r.solves += 1;
                let got =
                    solve_window(&per[k..end], &plant, plant.e_s, e_ref, p_l_bar, pdm, credit);
                if k == 0 {
                    r.m_fuel_predicted = got.as_ref().map_or(f64::NAN, |g| g.1);
                }
                got.map(|(x, _)| x[..3].to_vec())
            }
            (None, None) => None,
        };
        let pd = per[k];
        let sp = match x {
            Some(x) => {
                let (dl, pa) = (x[1] * 1e3, x[2] * 1e3);
                let p_l = if pdm {
                    (p_l_bar + dl).clampf(loads.p_l_min, loads.p_l_max)
                } else {
                    loads.p_l
                };
                let p_e = (pa + p_l).clampf(0.0, pd.p_e_max);
                Setpoints {
                    engine_on: true,
                    p_em1: alt.p_g(p_e, pd.omega),
                    p_em2: 0.0,
                    p_l,
                }
            }
            None => {
                r.failures += 1;
                // Baseline: the alternator supplies the loads.
                let p_l = p_l_bar;
                Setpoints {
                    engine_on: true,
                    p_em1: alt.p_g(p_l.min(pd.p_e_max), pd.omega),
                    p_em2: 0.0,
                    p_l,
                }
            }
        };
        let t_a = cycle.t_start() + k as f64 * h;
        let t_b = if k + 1 == n { cycle.t_end() } else { t_a + h };
        cycle.segments_into(t_a, t_b, &mut segments);
        let rep = plant.step(&segments, &sp);
        credit += (rep.flows.p_l - p_l_bar) * rep.demand.h;
        p_l_sum += rep.flows.p_l * rep.demand.h;
        r.setpoints.push(sp);
    }
    r.t_solve = t0.elapsed().as_secs_f64();
    r.m_fuel = plant.m_fuel();
    r.soe_end = plant.soe();
    r.p_l_mean = p_l_sum / (cycle.t_end() - cycle.t_start());
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::BuiltinCycle;
    use crate::vehicle::Vehicle;

    use crate::testing::data_dir as data;

    fn conventional() -> Plant {
        let v = Vehicle::builtin(VehicleClass::Conventional, &data()).unwrap();
        Plant::new(v, &data()).unwrap()
    }

    #[test]
    fn the_full_horizon_qp_saves_fuel_and_sustains_charge() {
        let cyc = Cycle::builtin(BuiltinCycle::Nedc, &data().join("cycles")).unwrap();
        let bl = crate::sim::run(
            conventional(),
            crate::strategy::Controller::new(
                conventional().vehicle().clone(),
                &data(),
                crate::strategy::StrategyKind::Baseline,
            )
            .unwrap(),
            &cyc,
            1.0,
            0.75,
        );
        let r = run(conventional(), &cyc, 1.0, &QpOptions::default()).unwrap();
        assert_eq!(r.failures, 0);
        assert!(
            r.m_fuel < bl.m_fuel,
            "QP {} g, baseline {} g",
            r.m_fuel,
            bl.m_fuel
        );
        assert!(r.soe_end >= r.soe_0 - 0.002, "{} → {}", r.soe_0, r.soe_end);
        assert!(
            (r.m_fuel_predicted / r.m_fuel - 1.0).abs() < 0.05,
            "the reduced model predicts {} g, the plant uses {} g",
            r.m_fuel_predicted,
            r.m_fuel
        );
    }

    #[test]
    fn a_one_period_horizon_is_the_baseline() {
        // N_p = 1 with the end point at each horizon: no battery use (6.7).
        let cyc = Cycle::builtin(BuiltinCycle::Nedc, &data().join("cycles")).unwrap();
        let r = run(
            conventional(),
            &cyc,
            1.0,
            &QpOptions {
                horizon: Some(1),
                ..QpOptions::default()
            },
        )
        .unwrap();
        assert_eq!(r.solves, 1180);
        assert!(
            (r.soe_end - r.soe_0).abs() < 0.002,
            "{} → {}",
            r.soe_0,
            r.soe_end
        );
    }

    #[test]
    fn other_classes_and_bad_options_are_refused() {
        let cyc = Cycle::builtin(BuiltinCycle::Nedc, &data().join("cycles")).unwrap();
        let v = Vehicle::builtin(VehicleClass::SeriesHev, &data()).unwrap();
        assert!(run(
            Plant::new(v, &data()).unwrap(),
            &cyc,
            1.0,
            &QpOptions::default()
        )
        .is_err());
        let o = QpOptions {
            horizon: Some(0),
            ..QpOptions::default()
        };
        assert!(run(conventional(), &cyc, 1.0, &o).is_err());
        assert!(run(conventional(), &cyc, -1.0, &QpOptions::default()).is_err());
    }
}
