//! Dynamic programming over a known cycle (thesis 3.1.4): the non-causal
//! benchmark of the causal strategies.
//!
//! States: the battery energy `E_s` on a grid of `ΔE` \[J\] anchored at
//! `E_s(0)` and limited to `[SOE_min, SOE_max]·E_cap`, and (with a start
//! penalty) the engine state `S`. Inputs per step: the setpoints of the
//! vehicle class on a power grid of `dp` \[W\] (the S-HEV generator power, the
//! P-HEV ISG power, the S/P-HEV battery power with the engine point of least
//! fuel for it (3.102)–(3.103)), each engine-off mode (MO, R, braking
//! without regeneration) and the limits; every input is evaluated on the
//! plant model ([`Plant::evaluate`]), which gives its net battery power
//! `P_s` and fuel rate, and inputs that leave demand unmet are dropped.
//! Cost: fuel, plus `m_start` per engine start; terminal constraint
//! `E_s(T) ≥ E_s(0)` (3.22)–(3.27).
//!
//! The backward pass interpolates the cost-to-go linearly in `E_s`; the
//! forward pass starts from the exact `E_s(0)`, takes at each step the input
//! of least fuel plus interpolated cost-to-go at the exact `E_s` it reaches,
//! and so ends at `E_s(T) ≥ E_s(0)` exactly. Its schedule replayed through a
//! [`Plant`] gives the same fuel.

use crate::cycle::Cycle;
use crate::drivetrain::StepDemand;
use crate::numeric::interpolate_uniform;
use crate::plant::{Plant, Setpoints};
use crate::schedule::Schedule;
use crate::strategy::power_split::{MapFloors, PowerSplitModel, Step};
use crate::strategy::tie::{self, Choice};
use crate::vehicle::VehicleClass;
use std::time::Instant;

/// Cost of each joule `E_s(T)` ends below `E_s(0)` \[g/J\]: far above any
/// incremental fuel cost (λ ≈ 7e-5 g/J).
pub const TERMINAL_PENALTY: f64 = 1.0e-2;

/// Grids and options of a DP run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DpOptions {
    /// Input grid `dp` \[W\].
    pub dp: f64,
    /// State grid `ΔE` \[J\].
    pub de: f64,
    /// Fuel charged per engine start `m_start` \[g\]; 0 (the thesis) leaves
    /// the engine state out of the state.
    pub start_penalty: f64,
    /// Worker threads (at least 1).
    pub threads: usize,
}

impl Default for DpOptions {
    fn default() -> Self {
        DpOptions {
            dp: 200.0,
            de: 1.0e3,
            start_penalty: 0.0,
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
        }
    }
}

/// One admissible input of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Input {
    /// Net battery power `P_s` \[W\] (2.11).
    pub p_s: f64,
    /// Fuel rate \[g/s\].
    pub fuel_rate: f64,
    pub setpoints: Setpoints,
    /// Whether the engine runs.
    pub engine_on: bool,
}

/// The problem: per step its length and its admissible inputs.
#[derive(Clone, Debug, Default)]
pub struct Problem {
    /// Step lengths `h_k` \[s\].
    pub h: Vec<f64>,
    pub inputs: Vec<Vec<Input>>,
    /// Initial battery energy `E_s(0)` and its limits \[J\].
    pub e_0: f64,
    pub e_min: f64,
    pub e_max: f64,
    /// Whether the engine ran before the first step.
    pub engine_on_0: bool,
}

/// The DP's answer.
#[derive(Clone, Debug, Default)]
pub struct DpResult {
    /// Fuel of the forward pass \[g\].
    pub m_fuel: f64,
    /// Battery energy at the start and the end \[J\].
    pub e_0: f64,
    pub e_end: f64,
    /// The input taken at each step.
    pub schedule: Vec<Input>,
    /// Battery energy after each step \[J\].
    pub e_s: Vec<f64>,
    pub engine_starts: u32,
    /// Grid sizes: states and the mean number of inputs per step.
    pub n_states: usize,
    pub mean_inputs: f64,
    /// Wall time of the two passes \[s\].
    pub t_dp: f64,
    /// Bytes held by the input tables and the cost-to-go.
    pub bytes: usize,
}

impl DpResult {
    /// The forward pass as a setpoint schedule for steps of `h` \[s\] from
    /// `t_start` \[s\] (for a controller's `strategy = schedule`).
    pub fn to_schedule(&self, t_start: f64, h: f64) -> Result<Schedule, String> {
        let steps: Vec<_> = self.schedule.iter().map(|u| u.setpoints).collect();
        Schedule::from_steps(t_start, h, &steps, false)
    }
}

/// The DP problem of `plant`'s vehicle on `cycle` with steps of `h` \[s\]:
/// the admissible inputs of every step on a grid of `opts.dp` (computed on
/// `opts.threads` threads). Errors for the conventional vehicle (its
/// benchmark is the QP of chapter 6).
pub fn problem(plant: &Plant, cycle: &Cycle, h: f64, opts: &DpOptions) -> Result<Problem, String> {
    if plant.vehicle().class == VehicleClass::Conventional {
        return Err("DP is defined for the hybrid vehicles".into());
    }
    if !(opts.dp.is_finite() && opts.dp > 0.0 && h.is_finite() && h > 0.0) {
        return Err(format!(
            "the input grid ({} W) and the step ({h} s) must be positive",
            opts.dp
        ));
    }
    let mut model = plant.clone();
    model.auto_gear = !cycle.has_gear_schedule();
    let b = &model.vehicle().battery;
    let (e_min, e_max) = (b.soe_min * b.e_cap, b.soe_max * b.e_cap);
    // Far from the SOE limits, so that only power limits bound a step: the
    // state grid holds the SOE limits.
    model.e_s = 0.5 * (e_min + e_max);
    let n = ((cycle.t_end() - cycle.t_start()) / h).round().max(1.0) as usize;
    let mut demands = Vec::with_capacity(n);
    let mut segments = Vec::new();
    for k in 0..n {
        let t0 = cycle.t_start() + k as f64 * h;
        let t1 = if k + 1 == n { cycle.t_end() } else { t0 + h };
        cycle.segments_into(t0, t1, &mut segments);
        demands.push(model.vehicle().drivetrain.step(&segments));
    }
    // The S/P-HEV search's floors of the engine map, derived once.
    let floors = (model.vehicle().class == VehicleClass::PowerSplitHev)
        .then(|| MapFloors::of(model.engine()));
    let threads = opts.threads.max(1).min(n);
    let chunk = n.div_ceil(threads);
    let mut inputs: Vec<Vec<Input>> = Vec::with_capacity(n);
    std::thread::scope(|s| {
        let handles: Vec<_> = demands
            .chunks(chunk)
            .map(|ds| {
                let (model, floors) = (&model, floors.as_ref());
                s.spawn(move || {
                    ds.iter()
                        .map(|d| step_inputs(model, floors, d, opts.dp))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for hd in handles {
            inputs.extend(hd.join().expect("input tables"));
        }
    });
    Ok(Problem {
        h: demands.iter().map(|d| d.h).collect(),
        inputs,
        e_0: plant.e_s,
        e_min,
        e_max,
        engine_on_0: true,
    })
}

/// Whether a step's report meets the traction and load demand.
fn meets_demand(r: &crate::plant::StepReport) -> bool {
    (r.flows.p_unmet + r.flows.p_unmet_load) * r.demand.h <= 1e-6
}

/// The admissible inputs of one step (module doc); `floors` those of the
/// S/P-HEV's engine map ([`MapFloors::of`]).
fn step_inputs(model: &Plant, floors: Option<&MapFloors>, d: &StepDemand, dp: f64) -> Vec<Input> {
    let v = model.vehicle();
    let p_l = v.loads.p_l;
    let p_pt = model.powertrain_share(d.p_d);
    let mut sps: Vec<Setpoints> = Vec::new();
    let sp = |engine_on: bool, p_em1: f64, p_em2: f64| Setpoints {
        engine_on,
        p_em1,
        p_em2,
        p_l,
    };
    // Grid k·dp over [lo, hi], with the ends.
    let grid = |lo: f64, hi: f64| -> Vec<f64> {
        if hi < lo {
            return Vec::new();
        }
        let (a, b) = ((lo / dp).ceil() as i64, (hi / dp).floor() as i64);
        let mut g: Vec<f64> = (a..=b).map(|k| k as f64 * dp).collect();
        if g.first() != Some(&lo) {
            g.insert(0, lo);
        }
        if g.last() != Some(&hi) {
            g.push(hi);
        }
        g
    };
    match v.class {
        VehicleClass::Conventional => {}
        VehicleClass::SeriesHev => {
            let gen = v.generator.as_ref().expect("validated");
            let mg2 = v.machine2.as_ref().expect("validated");
            let p_max = gen
                .p_max
                .min(model.eline().map_or(gen.p_max, |e| e.p_max()));
            let regen = mg2.regen_of(p_pt);
            for p in grid(0.0, p_max) {
                sps.push(sp(true, p, regen));
            }
            sps.push(sp(false, 0.0, regen));
            if regen > 0.0 {
                sps.push(sp(false, 0.0, 0.0));
            }
        }
        VehicleClass::ParallelHev => {
            let isg = v.machine1.as_ref().expect("validated");
            for p in grid(isg.p_em_min, isg.p_em_max) {
                sps.push(sp(true, p, 0.0));
            }
            let regen = isg.regen_of(p_pt);
            sps.push(sp(false, regen, 0.0));
            if regen > 0.0 {
                sps.push(sp(false, 0.0, 0.0));
            }
        }
        VehicleClass::PowerSplitHev => {
            let floors = floors.expect("derived for the S/P-HEV");
            let ps = PowerSplitModel::of(v, model.engine(), floors)
                .expect("validated: MG1, MG2, planetary");
            let mg2 = ps.mg2;
            let w_r = model.gear_speed_of(d).unwrap_or(0.0);
            if w_r > 0.0 {
                let (lo, hi) = model.battery_bounds(d.h);
                for p_b in grid(lo, hi) {
                    let step = Step {
                        p_pt,
                        omega_r: w_r,
                        p_l,
                        p_b_lo: p_b,
                        p_b_hi: p_b,
                        lambda: 0.0,
                    };
                    if let Some(c) = ps.minimize(&step) {
                        sps.push(sp(true, c.p_em1, c.p_em2));
                    }
                }
            } else {
                sps.push(sp(true, 0.0, 0.0));
            }
            let regen = mg2.regen_of(p_pt);
            sps.push(sp(false, 0.0, regen));
            if regen > 0.0 {
                sps.push(sp(false, 0.0, 0.0));
            }
        }
    }
    let reports: Vec<_> = sps.iter().map(|s| (*s, model.evaluate(d, s))).collect();
    let any_meets = reports.iter().any(|(_, r)| meets_demand(r));
    let least_unmet = reports
        .iter()
        .map(|(_, r)| r.flows.p_unmet + r.flows.p_unmet_load)
        .fold(f64::INFINITY, f64::min);
    reports
        .into_iter()
        .filter(|(_, r)| {
            if any_meets {
                meets_demand(r)
            } else {
                r.flows.p_unmet + r.flows.p_unmet_load <= least_unmet + 1e-9
            }
        })
        .map(|(s, r)| Input {
            p_s: r.flows.p_s,
            fuel_rate: r.flows.fuel_rate,
            setpoints: Setpoints {
                engine_on: r.engine_on,
                ..s
            },
            engine_on: r.engine_on,
        })
        .collect()
}

/// Solves `p` on a state grid of `opts.de` \[J\] (module doc).
pub fn solve(p: &Problem, opts: &DpOptions) -> Result<DpResult, String> {
    let t0 = Instant::now();
    let n = p.h.len();
    if n == 0 || p.inputs.len() != n {
        return Err("the problem has no steps".into());
    }
    if !(opts.de.is_finite() && opts.de > 0.0) {
        return Err(format!(
            "the state grid must be positive, not {} J",
            opts.de
        ));
    }
    if !(p.e_min <= p.e_0 && p.e_0 <= p.e_max) {
        return Err("E_s(0) is outside the SOE limits".into());
    }
    let de = opts.de;
    // E_i = E_0 + (i − i0)·ΔE within [E_min, E_max].
    let i0 = ((p.e_0 - p.e_min) / de + 1e-9).floor() as usize;
    let above = ((p.e_max - p.e_0) / de + 1e-9).floor() as usize;
    let n_e = i0 + above + 1;
    let e_lo = p.e_0 - i0 as f64 * de;
    let n_s = if opts.start_penalty > 0.0 { 2 } else { 1 };
    let width = n_e * n_s;
    // Cost-to-go J_k for k = 0..=n, [s·n_e + i] (s: engine state before the step).
    let mut cost_to_go = vec![f64::INFINITY; (n + 1) * width];
    // E_s(T) ≥ E_s(0) as a linear penalty far above any λ: linear
    // interpolation reproduces it exactly, so the constraint does not erode
    // the feasible states by a grid cell per step (as an infinite cost would
    // next to moves smaller than ΔE).
    for s in 0..n_s {
        for i in 0..n_e {
            cost_to_go[n * width + s * n_e + i] =
                TERMINAL_PENALTY * (i0.saturating_sub(i)) as f64 * de;
        }
    }
    let threads = opts.threads.max(1);
    for k in (0..n).rev() {
        let (now, next) = cost_to_go.split_at_mut((k + 1) * width);
        let now = &mut now[k * width..];
        let next = &next[..width];
        let h = p.h[k];
        let inputs = &p.inputs[k];
        let chunk = inputs.len().div_ceil(threads).max(1);
        let partial: Vec<Vec<f64>> = std::thread::scope(|sc| {
            let handles: Vec<_> = inputs
                .chunks(chunk)
                .map(|part| {
                    sc.spawn(move || {
                        let mut best = vec![f64::INFINITY; width];
                        for u in part {
                            relax(u, h, de, n_e, n_s, opts.start_penalty, next, &mut best);
                        }
                        best
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|hd| hd.join().expect("dp"))
                .collect()
        });
        now.fill(f64::INFINITY);
        for b in &partial {
            for (x, y) in now.iter_mut().zip(b) {
                *x = x.min(*y);
            }
        }
    }
    // Forward pass from the exact E_s(0).
    let mut e = p.e_0;
    let mut s_on = p.engine_on_0;
    let mut r = DpResult {
        e_0: p.e_0,
        n_states: width,
        mean_inputs: p.inputs.iter().map(Vec::len).sum::<usize>() as f64 / n as f64,
        bytes: cost_to_go.len() * 8
            + p.inputs.iter().map(|v| v.len()).sum::<usize>() * std::mem::size_of::<Input>(),
        ..DpResult::default()
    };
    for k in 0..n {
        let h = p.h[k];
        let next = &cost_to_go[(k + 1) * width..(k + 2) * width];
        let mut best: Option<(f64, &Input)> = None;
        for u in &p.inputs[k] {
            let e_next = e + u.p_s * h;
            let s_next = usize::from(n_s == 2 && u.engine_on);
            let j = interpolate_uniform(&next[s_next * n_e..(s_next + 1) * n_e], e_lo, de, e_next);
            let start = if u.engine_on && !s_on {
                opts.start_penalty
            } else {
                0.0
            };
            let c = u.fuel_rate * h + start + j;
            let better = match best {
                None => c.is_finite(),
                Some((bc, bu)) => tie::better(Choice::new(c, u.p_s), Choice::new(bc, bu.p_s)),
            };
            if better {
                best = Some((c, u));
            }
        }
        let Some((_, u)) = best else {
            return Err(format!(
                "no input at step {k} keeps E_s within its limits on this grid"
            ));
        };
        if u.engine_on && !s_on {
            r.engine_starts += 1;
        }
        s_on = u.engine_on;
        e += u.p_s * h;
        r.m_fuel += u.fuel_rate * h;
        r.schedule.push(*u);
        r.e_s.push(e);
    }
    r.e_end = e;
    if e < p.e_0 - 1e-6 * (p.e_max - p.e_min) {
        return Err(format!(
            "E_s(T) = {e:.0} J cannot reach E_s(0) = {:.0} J on this grid",
            p.e_0
        ));
    }
    r.t_dp = t0.elapsed().as_secs_f64();
    Ok(r)
}

/// Relaxes every state with input `u`: `best[s·n_e + i] ≤ fuel + start +
/// J_{k+1}(E_i + P_s·h)`. The offset `P_s·h/ΔE` is the same for every state
/// of the grid, so the interpolation weights are computed once.
#[allow(clippy::too_many_arguments)]
fn relax(
    u: &Input,
    h: f64,
    de: f64,
    n_e: usize,
    n_s: usize,
    start_penalty: f64,
    next: &[f64],
    best: &mut [f64],
) {
    let off = u.p_s * h / de;
    let jo = off.floor();
    let mut w = off - jo;
    let mut jo = jo as i64;
    if w >= 1.0 - 1e-12 {
        jo += 1;
        w = 0.0;
    }
    let exact = w <= 1e-12;
    let s_next = usize::from(n_s == 2 && u.engine_on);
    let j = &next[s_next * n_e..(s_next + 1) * n_e];
    let fuel = u.fuel_rate * h;
    // States i with i + jo (and i + jo + 1 unless exact) on the grid.
    let i_lo = (-jo).max(0) as usize;
    if i_lo >= n_e {
        return;
    }
    let top = n_e as i64 - 1 - jo - i64::from(!exact);
    if top < i_lo as i64 {
        return;
    }
    let i_hi = (top as usize).min(n_e - 1);
    for s in 0..n_s {
        let add = fuel
            + if u.engine_on && s == 0 && n_s == 2 {
                start_penalty
            } else {
                0.0
            };
        let row = &mut best[s * n_e..(s + 1) * n_e];
        let t_lo = (i_lo as i64 + jo) as usize;
        let row = &mut row[i_lo..=i_hi];
        if exact {
            for (b, &jt) in row.iter_mut().zip(&j[t_lo..]) {
                *b = b.min(add + jt);
            }
        } else {
            for (b, pair) in row.iter_mut().zip(j[t_lo..].windows(2)) {
                *b = b.min(add + (1.0 - w) * pair[0] + w * pair[1]);
            }
        }
    }
}

/// The DP schedule replayed through `plant` on `cycle`: fuel \[g\] and the
/// final battery energy \[J\] the plant reports.
pub fn replay(mut plant: Plant, cycle: &Cycle, h: f64, schedule: &[Input]) -> (f64, f64) {
    plant.auto_gear = !cycle.has_gear_schedule();
    let n = schedule.len();
    let mut segments = Vec::new();
    for (k, u) in schedule.iter().enumerate() {
        let t0 = cycle.t_start() + k as f64 * h;
        let t1 = if k + 1 == n { cycle.t_end() } else { t0 + h };
        cycle.segments_into(t0, t1, &mut segments);
        plant.step(&segments, &u.setpoints);
    }
    (plant.m_fuel(), plant.e_s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::BuiltinCycle;
    use crate::strategy::{Controller, StrategyKind};
    use crate::vehicle::Vehicle;

    use crate::testing::data_dir as data;

    /// Every input sequence of `p`: the least fuel (with start penalties)
    /// that keeps E_s within its limits and ends at E_s(T) ≥ E_s(0).
    fn brute_force(p: &Problem, start_penalty: f64) -> f64 {
        fn go(p: &Problem, k: usize, e: f64, on: bool, pen: f64) -> f64 {
            if k == p.h.len() {
                return if e >= p.e_0 - 1e-9 {
                    0.0
                } else {
                    f64::INFINITY
                };
            }
            let mut best = f64::INFINITY;
            for u in &p.inputs[k] {
                let e2 = e + u.p_s * p.h[k];
                if e2 < p.e_min - 1e-9 || e2 > p.e_max + 1e-9 {
                    continue;
                }
                let start = if u.engine_on && !on { pen } else { 0.0 };
                best = best.min(u.fuel_rate * p.h[k] + start + go(p, k + 1, e2, u.engine_on, pen));
            }
            best
        }
        go(p, 0, p.e_0, p.engine_on_0, start_penalty)
    }

    #[test]
    fn dp_equals_brute_force_on_small_problems() {
        let mut rng = crate::testing::Rng(0x9e37_79b9_7f4a_7c15);
        let de = 1000.0;
        let mut checked = 0;
        for case in 0..300 {
            let n = 4 + case % 4;
            let h: Vec<f64> = (0..n)
                .map(|_| if rng.next() < 0.5 { 1.0 } else { 2.0 })
                .collect();
            let inputs = h
                .iter()
                .map(|&hk| {
                    (0..2 + (rng.next() * 4.0) as usize)
                        .map(|_| {
                            // P_s·h a whole number of ΔE, so that the grid is exact.
                            let cells = (rng.range(-3.0, 3.0)).round();
                            let on = rng.next() < 0.7;
                            Input {
                                p_s: cells * de / hk,
                                fuel_rate: if on { rng.range(0.1, 3.0) } else { 0.0 },
                                engine_on: on,
                                ..Input::default()
                            }
                        })
                        .collect()
                })
                .collect();
            let p = Problem {
                h,
                inputs,
                e_0: 5.0 * de,
                e_min: 5.0 * de - (rng.range(1.0, 5.0)).round() * de,
                e_max: 5.0 * de + (rng.range(1.0, 5.0)).round() * de,
                engine_on_0: rng.next() < 0.5,
            };
            for pen in [0.0, 0.7] {
                let want = brute_force(&p, pen);
                let opts = DpOptions {
                    de,
                    start_penalty: pen,
                    threads: 1 + case % 2,
                    ..DpOptions::default()
                };
                match solve(&p, &opts) {
                    Ok(r) => {
                        let starts_cost = if pen > 0.0 {
                            pen * r.engine_starts as f64
                        } else {
                            0.0
                        };
                        assert!(
                            (r.m_fuel + starts_cost - want).abs() <= 1e-9 * want.max(1.0),
                            "case {case}, penalty {pen}: DP {} + {starts_cost} against {want}",
                            r.m_fuel
                        );
                        assert!(r.e_end >= p.e_0 - 1e-9);
                        checked += 1;
                    }
                    Err(_) => assert!(
                        want.is_infinite(),
                        "case {case}: DP failed, brute force {want}"
                    ),
                }
            }
        }
        assert!(checked > 300, "{checked} feasible cases");
    }

    #[test]
    fn dp_is_not_above_ecms_and_replays_through_the_plant() {
        let cyc = Cycle::builtin(BuiltinCycle::Nedc, &data().join("cycles")).unwrap();
        for (class, lambdas) in [
            (VehicleClass::SeriesHev, [7.6e-5, 7.8e-5, 8.0e-5]),
            (VehicleClass::ParallelHev, [7.2e-5, 7.4e-5, 7.6e-5]),
        ] {
            let v = Vehicle::builtin(class, &data()).unwrap();
            let plant = Plant::new(v.clone(), &data()).unwrap();
            let opts = DpOptions {
                dp: 200.0,
                de: 2000.0,
                ..DpOptions::default()
            };
            let p = problem(&plant, &cyc, 1.0, &opts).unwrap();
            let r = solve(&p, &opts).unwrap();
            assert!(r.e_end >= r.e_0);
            let (fuel, e_end) = replay(plant.clone(), &cyc, 1.0, &r.schedule);
            assert!(
                (fuel - r.m_fuel).abs() <= 1e-9 * fuel,
                "{class:?}: {fuel} vs {}",
                r.m_fuel
            );
            assert!((e_end - r.e_end).abs() <= 1e-6, "{class:?}");
            let mut compared = 0;
            for lambda in lambdas {
                let mut c = Controller::new(v.clone(), &data(), StrategyKind::Ecms).unwrap();
                c.lambda = lambda;
                let run = crate::sim::run(plant.clone(), c, &cyc, 1.0, 0.75);
                if run.soe_end >= run.soe_0 {
                    compared += 1;
                    assert!(
                        r.m_fuel <= run.m_fuel * 1.001,
                        "{class:?}: DP {} g above ECMS(λ = {lambda:e}) {} g",
                        r.m_fuel,
                        run.m_fuel
                    );
                }
            }
            assert!(
                compared > 0,
                "{class:?}: no ECMS run ended charge-sustaining"
            );
        }
    }

    #[test]
    fn bad_problems_are_refused() {
        let cyc = Cycle::builtin(BuiltinCycle::Nedc, &data().join("cycles")).unwrap();
        let conv = Vehicle::builtin(VehicleClass::Conventional, &data()).unwrap();
        let plant = Plant::new(conv, &data()).unwrap();
        assert!(problem(&plant, &cyc, 1.0, &DpOptions::default()).is_err());
        let v = Vehicle::builtin(VehicleClass::SeriesHev, &data()).unwrap();
        let plant = Plant::new(v, &data()).unwrap();
        for dp in [0.0, -10.0, f64::NAN] {
            let o = DpOptions {
                dp,
                ..DpOptions::default()
            };
            assert!(problem(&plant, &cyc, 1.0, &o).is_err());
        }
        let o = DpOptions {
            de: 0.0,
            ..DpOptions::default()
        };
        assert!(solve(&Problem::default(), &o).is_err());
    }
}
