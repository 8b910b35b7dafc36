//! The S/P-HEV's minimisation (3.102)–(3.103) with the engine on: the MG1
//! and MG2 setpoints `(P_em1, P_em2)` in the feasible set `Q` that minimise
//! `J = f(τ_m, ω_m) − λ·P_s` for one step (thesis 3.3.4).
//!
//! # Physics (the plant's, [`crate::plant`])
//!
//! [`PowerSplitModel::evaluate`] is the plant's engine-on S/P-HEV branch
//! (`Plant::power_split`) without its clamping: a setpoint is in `Q` exactly
//! when the plant applies it unchanged.
//!
//! * Table 3.1: `τ_r = (p_pt + P_em2)/ω_r`, `τ_s = τ_r/Z`,
//!   `τ_m = (Z + 1) τ_s`, `ω_m = (P_em1/τ_s + Z ω_r)/(Z + 1)`; `p_pt` is
//!   the powertrain's share of the demand (`P_d`, or `0.6·P_d` in braking,
//!   as the plant uses it). Where `|τ_s| ≤ 10⁻⁹ N·m` the plant idles the
//!   engine (`ω_m = ω_idle`) and MG1 carries nothing, so only `P_em1 ≈ 0`
//!   (within 10⁻⁶ W) is feasible there.
//! * Limits: `P_em1`, `P_em2` within the machines' limits and
//!   `P_b = P_e1 + P_e2 − P_L` within `[p_b_lo, p_b_hi]` (each with the
//!   plant's tolerance of 10⁻⁹ W), `ω_m ∈ [ω_idle, ω_max]` and
//!   `τ_m ∈ [τ_drag(ω_m), τ_max(ω_m)]` — the plant clamps the engine torque to
//!   that range, so a dragged engine (`τ_drag ≤ τ_m < 0`, fuel going linearly
//!   to 0 at `τ_drag`, Fig. 2.3) is part of `Q` (in braking it often is the
//!   optimum: fuel cut-off).
//! * `f = EngineMap::fuel_rate`, `P_e = ElectricMachine::p_e_of_p_em`,
//!   `P_s = Battery::p_s_of_p_b`. Signs: generator-positive machines,
//!   charging-positive battery.
//!
//! # Method of [`PowerSplitModel::minimize`]
//!
//! In engine coordinates `(τ, ω) = (τ_m, ω_m)`, with `K = Z/(Z + 1)·ω_r`:
//! `P_em2 = K τ − p_pt` (independent of `ω`), `P_em1 = τ (ω − K)`,
//! `P_m = τ ω = p_pt + P_em1 + P_em2`.
//!
//! 1. **Exact in `τ` at fixed `ω`.** The fuel map is bilinear, so at fixed
//!    `ω` the fuel is piecewise linear in `τ` with kinks at the map's torque
//!    grid (and linear from `τ_drag` to 0 below zero); `P_em1`, `P_em2` are
//!    linear in `τ`, `P_e` has a kink at `P_em = 0` (`τ = 0`, `τ = p_pt/K`),
//!    `P_s` a kink at `P_b = 0`. The box constraints (machine limits, engine
//!    torque range) give one `τ` interval; on each piece between the `P_em`
//!    kinks `P_b` is linear, so the battery bounds cut it to a sub-interval.
//!    `J` is linear between consecutive breakpoints, hence its exact minimum
//!    over the feasible set at this `ω` is at one of: the sub-interval ends,
//!    the `τ` of `P_b = 0`, the torque-grid values inside. All are
//!    enumerated (≈ 10–25 evaluations, no allocation). For a battery with
//!    quadratic losses (`β > 0`, not the thesis' S/P-HEV) the stationary
//!    point of `f − λ P_s` on each linear stretch is added.
//! 2. **Vertices.** Step 1 at the speeds where `J` has a kink along every
//!    `τ`: the ends of the speed range the machine limits allow (`ω_idle`,
//!    `ω_max` or where MG1's limits close it), the map's speed grid and
//!    `ω = K` (`P_em1 = 0` for every `τ`). Step 1 restricted to
//!    `τ ± 10⁻⁶(1 + |τ|)` at the other vertices `(ω, τ)` of the arrangement
//!    of the problem's curves: the intersections of the lines `τ = const`
//!    (MG2 limits, `P_em2 = 0`, the map's torque grid) with the curves
//!    `P_em1 = P_em1,min/max`, `P_b = p_b_lo/p_b_hi/0`, `τ_max(ω)`,
//!    `τ_drag(ω)`, and of those curves with each other (`P_em1` limit ∩
//!    battery level in closed form, `P_em1` limit or battery level ∩
//!    `τ_max` by the quadratics per segment of the max-torque curve (for a
//!    level, per stretch between the machines' kinks with its slopes), ∩
//!    `τ_drag` by bisection between 24 uniform speeds), and the max-torque
//!    curve's kinks; a vertex on `τ_max` or `τ_drag` is taken on the
//!    limit as the search bounds it (10⁻⁹ inside); a vertex whose `J` (in
//!    `Q` within 10⁻⁵) cannot come near the best point so far is skipped.
//!    Evaluating the vertices also finds every piece of `Q`, however
//!    small. The map's grid speeds are taken by increasing floor of `J`
//!    (their row's lower convex hull over `τ`, [`RowFloor`],
//!    with `P_b` exact at that speed) after the other scan speeds, and
//!    skipped where the floor is above the best point (unless `P_b` is
//!    fixed). The vertices follow
//!    the exact minima at the scan speeds, and none is generated on a curve
//!    whose floor of `J` is above the best of those: the dragged engine ([`PowerSplitModel::cost_floor`] on its
//!    part), a battery level `L` (φ at the least engine power that gives
//!    `P_b = L`, less `λ P_s(L)`), an MG1 limit `m` (the floor with
//!    `P_b = e1(m) + e2(P_m − p_pt − m) − P_L`).
//! 3. **Curved edges** (a battery without quadratic losses, the thesis'
//!    S/P-HEV): at fixed `ω` `J` is linear in `τ` between the breakpoints
//!    of step 1 (also where the engine is dragged: its fuel is linear in
//!    `τ` down to `τ_drag`), so no point inside a cell of the arrangement
//!    is a strict minimum, and on a line `τ = const ≥ 0` `J` is linear in
//!    `ω` between the map's speeds. A minimum that is no vertex therefore
//!    lies inside a curved edge — MG1 at a limit and the battery at a level
//!    (hyperbolas `τ = n/(αω + β)`), the max-torque curve, the drag-torque
//!    curve, a line `τ = const < 0` (where the dragged engine's fuel is not
//!    linear in `ω`) — at a stationary point of `J` along it. On each piece
//!    of such a curve between the map's grid lines and the kinks (`ω = K`,
//!    `P_em2 = 0`, `P_b = 0`) `J` is smooth, and its stationary points are
//!    found in closed form — on a hyperbola in a cell of the bilinear map
//!    `(αω + β)² = n(α b − d β)/c` for `J = a + bτ + cω + dτω`, on a segment
//!    of `τ_max` a quadratic, on `τ_drag` (fuel cut off) the roots of a
//!    quadratic — or, where the engine is dragged, by Brent's method on the
//!    curve (skipped where `J ≥ −λ P_s` already cannot improve). A
//!    stationary point in `Q` (within 10⁻⁹, relative) that improves on the
//!    best vertex is replaced by the exact minimum of step 1 at its speed.
//!    The curves are skipped where a floor of `J` cannot improve on the
//!    best vertex (the least fuel at the corners of the map cells over the
//!    torque band, a bilinear cell being least at a corner, minus the most
//!    `λ P_s` the battery bounds allow; the floors of step 2 for the
//!    dragged engine, the battery levels and MG1's limits); with `P_b` fixed (`p_b_lo = p_b_hi`) `Q` lies on one
//!    battery level and only that level's curve is searched.
//!    The result is the least `J` over `Q`, up to rounding. For a battery
//!    with quadratic losses (`β > 0`) the speeds of step 2 are scanned with
//!    two uniform ones and the three best local minima of `J*(ω) = min_τ J`
//!    refined by Brent's method (parabolic steps where `J*` is smooth,
//!    golden sections elsewhere) down to 2·10⁻⁴ rad/s.
//!
//! Against the same search made far denser (400 uniform speeds, 12 refined
//! minima of `J*` by Brent's method to 10⁻⁵ rad/s, a local scan of 41
//! speeds over ±10 rad/s around the best speed with 4 more refined minima,
//! every vertex a full scan speed): on the 12 691 feasible points of 16 000
//! random ones the default is worse by more than 10⁻⁷ (relative) on 1.4 %
//! of them and by at most 6.6·10⁻⁷ — the tolerances of the two searches
//! (`cargo test --release -p powernet power_split_min_against --
//! --ignored`). Against the 10 W grid of `PowerSplitModel::minimize_grid`
//! it is never worse by more than 10⁻¹⁰ on the 2000 points of the
//! acceptance test (tests).
//!
//! Ties (costs within 10⁻¹² relative, or 10⁻⁹ g/s where `J` is near 0) go
//! to the lowest `|P_b|`, then the lowest `|P_em1| + |P_em2|`, as the
//! thesis' grid selects "the solution with the lowest battery activity"
//! (3.3.4). The result is re-evaluated
//! with [`PowerSplitModel::evaluate`] at its `(P_em1, P_em2)`; points on the
//! engine's speed and torque limits are kept 10⁻⁹ (relative) inside them, so
//! the plant applies the setpoint unclamped.
//!
//! Cost: some tens of evaluations of step 1 (most of them restricted to a
//! vertex) and a few hundred closed-form stationary points; no allocation
//! once a thread's buffers of vertices have grown to what its calls need;
//! `benches/power_split_min.rs` times a call against the 10 W grid
//! (`PowerSplitModel::minimize_grid`), the thesis' own method ("a dense
//! grid … for P_em1 and P_em2").

use crate::battery::Battery;
use crate::engine::EngineMap;
use crate::machine::ElectricMachine;
use crate::vehicle::Vehicle;
use crate::Clampf;
use search::Params;

pub use floors::{FuelFloor, MapFloors, RowFloor};

mod curves;
mod exact;
mod floors;
mod frame;
#[cfg(any(test, feature = "reference"))]
mod reference;
mod search;
mod vertices;

/// The plant's tolerance on powers \[W\] (`plant::SMALL`).
const SMALL: f64 = 1e-9;
/// `|P_em1|` MG1 may be asked for where the sun carries no torque \[W\].
const P_EM1_UNLOADED: f64 = 1e-6;
/// Relative inward margin on the engine's speed and torque limits.
const ENGINE_MARGIN: f64 = 1e-9;
/// Cost difference below which two points tie: relative, plus an absolute
/// floor \[g/s\] for costs near 0 (a dragged engine at fuel cut-off with
/// the battery idle), where the relative one alone is meaningless.
const TIE: f64 = 1e-12;
const TIE_ABS: f64 = 1e-9;

/// The S/P-HEV's components for (3.102): engine map, MG1 (sun), MG2 (ring),
/// battery and the planetary's basic ratio `Z`.
#[derive(Clone, Copy, Debug)]
pub struct PowerSplitModel<'a> {
    pub map: &'a EngineMap,
    pub mg1: &'a ElectricMachine,
    pub mg2: &'a ElectricMachine,
    pub battery: &'a Battery,
    pub z: f64,
    /// The floors of `map`'s fuel ([`MapFloors::of`] of `map`).
    pub floors: &'a MapFloors,
}

/// An engine-on operating point of the S/P-HEV and its cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PsCandidate {
    /// MG1 mechanical power (setpoint) \[W\], generator-positive.
    pub p_em1: f64,
    /// MG2 mechanical power (setpoint) \[W\], generator-positive.
    pub p_em2: f64,
    /// Engine torque \[N·m\] and speed \[rad/s\].
    pub tau_m: f64,
    pub omega_m: f64,
    /// Fuel rate \[g/s\].
    pub fuel_rate: f64,
    /// Battery terminal and internal power \[W\], charging positive.
    pub p_b: f64,
    pub p_s: f64,
    /// `J = fuel_rate − λ·p_s` \[g/s\].
    pub cost: f64,
}

/// One step's arguments of (3.102)–(3.103): the demand the powertrain
/// meets, the load, the battery's bounds and λ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// The powertrain's share of the demand `p_pt` \[W\]: `P_d`, or
    /// `0.6·P_d` in braking, as the plant uses it (Table 3.1).
    pub p_pt: f64,
    /// Ring speed `ω_r` \[rad/s\]: the drive-train side speed `ω_d` (2.3).
    pub omega_r: f64,
    /// Electric load `P_L` \[W\].
    pub p_l: f64,
    /// Bounds of the battery's terminal power `P_b` \[W\], charging
    /// positive (3.103).
    pub p_b_lo: f64,
    pub p_b_hi: f64,
    /// Equivalence factor λ of `J = f − λ·P_s` \[g/J\] (3.102).
    pub lambda: f64,
}

impl Step {
    /// Whether the arguments are usable (see
    /// [`PowerSplitModel::evaluate`]).
    fn valid(&self) -> bool {
        let s = self;
        [s.p_pt, s.omega_r, s.p_l, s.p_b_lo, s.p_b_hi, s.lambda]
            .iter()
            .all(|x| x.is_finite())
            && s.omega_r > SMALL
            && s.p_b_lo <= s.p_b_hi
    }
}
impl<'a> PowerSplitModel<'a> {
    /// The model of an S/P-HEV `v` with the engine map `map` (the vehicle's,
    /// scaled) and its `floors` ([`MapFloors::of`] of `map`, derived once
    /// for every step); `None` for a vehicle without MG1, MG2 or planetary
    /// gear.
    pub fn of(
        v: &'a Vehicle,
        map: &'a EngineMap,
        floors: &'a MapFloors,
    ) -> Option<PowerSplitModel<'a>> {
        debug_assert!(floors.is_of(map), "the floors of another map");
        Some(PowerSplitModel {
            map,
            mg1: v.machine1.as_ref()?,
            mg2: v.machine2.as_ref()?,
            battery: &v.battery,
            z: v.planetary.as_ref()?.z,
            floors,
        })
    }
}

impl PowerSplitModel<'_> {
    /// `J` at a given `(P_em1, P_em2)` — `None` when outside `Q`.
    ///
    /// Exactly the plant's engine-on S/P-HEV physics (see the module
    /// documentation): `None` where the plant would clamp the setpoint or
    /// the engine, or where the battery could not take `P_b`; also for
    /// non-finite arguments, `ω_r ≤ 10⁻⁹` (the plant runs the engine-off
    /// branch then) and `p_b_lo > p_b_hi`.
    pub fn evaluate(&self, step: &Step, p_em1: f64, p_em2: f64) -> Option<PsCandidate> {
        let usable = step.valid() && p_em1.is_finite() && p_em2.is_finite();
        if !usable {
            return None;
        }
        let Step {
            p_pt,
            omega_r,
            p_l,
            p_b_lo,
            p_b_hi,
            lambda,
        } = *step;
        let (mg1, mg2, map, z) = (self.mg1, self.mg2, self.map, self.z);
        if p_em1 < mg1.p_em_min - SMALL
            || p_em1 > mg1.p_em_max + SMALL
            || p_em2 < mg2.p_em_min - SMALL
            || p_em2 > mg2.p_em_max + SMALL
        {
            return None;
        }
        let p1 = p_em1.clampf(mg1.p_em_min, mg1.p_em_max);
        let p2 = p_em2.clampf(mg2.p_em_min, mg2.p_em_max);
        let tau_s = (p_pt + p2) / omega_r / z;
        let tau_m = (z + 1.0) * tau_s;
        let omega_m = if tau_s.abs() > SMALL {
            (p1 / tau_s + z * omega_r) / (z + 1.0)
        } else {
            map.omega_idle()
        };
        if !(omega_m >= map.omega_idle() && omega_m <= map.omega_max()) {
            return None;
        }
        if tau_m > map.tau_max(omega_m) || tau_m < map.tau_drag(omega_m) {
            return None;
        }
        // What MG1 then converts (the plant recomputes it from the speeds).
        let p1_eff = tau_m / (z + 1.0) * ((z + 1.0) * omega_m - z * omega_r);
        if (p1_eff - p1).abs() > P_EM1_UNLOADED {
            return None;
        }
        let p_b = mg1.p_e_of_p_em(p1_eff) + mg2.p_e_of_p_em(p2) - p_l;
        if p_b < p_b_lo - SMALL || p_b > p_b_hi + SMALL {
            return None;
        }
        let fuel_rate = map.fuel_rate(tau_m, omega_m);
        let p_s = self.battery.p_s_of_p_b(p_b);
        Some(PsCandidate {
            p_em1,
            p_em2,
            tau_m,
            omega_m,
            fuel_rate,
            p_b,
            p_s,
            cost: fuel_rate - lambda * p_s,
        })
    }
    /// The minimiser (3.102) with the engine on; `None` when `Q` is empty
    /// (or for arguments [`PowerSplitModel::evaluate`] refuses). Method in
    /// the module documentation; no allocation once the thread's buffers
    /// have grown.
    pub fn minimize(&self, step: &Step) -> Option<PsCandidate> {
        self.minimize_below(step, f64::INFINITY)
    }

    /// [`PowerSplitModel::minimize`] where only a minimiser with `J` below
    /// `cutoff` \[g/s\] (or tied with it) is of use, as when another
    /// candidate of the step costs `cutoff`: `None` also where no point of
    /// `Q` does. The search prunes its vertices and curves against
    /// `cutoff` from its start (with Brent's method, for a battery with
    /// quadratic losses, it is not used); below it the result is
    /// [`PowerSplitModel::minimize`]'s.
    pub fn minimize_below(&self, step: &Step, cutoff: f64) -> Option<PsCandidate> {
        let c = self.context(step)?;
        self.minimize_with(&c, &Params::DEFAULT, cutoff)
    }
}

#[cfg(test)]
mod tests;
