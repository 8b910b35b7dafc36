//! The series HEV's candidates: every power of the tabulated e-line (the
//! engine runs on it), the power of zero battery power (3.43)–(3.54) and the
//! powers where the battery power reaches a bound or zero; the plant
//! evaluates the few that can hold the minimum ([`Controller::series_powers`]).

use super::hull::RangeHulls;
use super::tie::{self, Choice};
use super::{Ask, Candidates, Controller};
use crate::numeric::Clampf;

impl Controller {
    /// The series HEV's candidates.
    pub(super) fn series_candidates(&self, s: &Ask, out: &mut Candidates) {
        let v = self.model.vehicle();
        let gen = v.generator.as_ref().expect("validated");
        let mg2 = v.machine2.as_ref().expect("validated");
        let eline = self.model.eline().expect("series HEV");
        let regen = mg2.regen_of(s.p_pt);
        // Zero battery power: P_g = P_L − P_e2, regeneration at most
        // what the loads take.
        let regen_bl = 0.0;
        let p_e2 = mg2.p_e_of_p_em(if s.p_pt >= 0.0 { -s.p_pt } else { regen_bl });
        let p_bl = ((s.p_l - p_e2) / gen.eta_g).clampf(0.0, gen.p_max.min(eline.p_max()));
        out.push(s.on(p_bl, regen_bl));
        if !s.restricted {
            let p_max = gen.p_max.min(eline.p_max());
            let n = (p_max / eline.dp()).floor() as usize;
            let power_of = |k: usize| if k <= n { k as f64 * eline.dp() } else { p_max };
            let powers = (0..=n + 1).map(|k| (k, power_of(k)));
            let (lo, hi) = self.model.battery_bounds(s.d.h);
            // P_b = P_g(P) + c, and with MG2's regeneration cut,
            // P_g(P) + c_0.
            let mut flags = 0;
            let p_lm = self.model.load_power(s.p_l, &mut flags);
            let p_em2 = self.model.series_p_em2(s.p_pt, regen, &mut flags);
            let c = self.model.series_balance(0.0, p_em2, p_lm);
            let c_0 = self.model.series_balance(0.0, 0.0, p_lm);
            if self.screen {
                let mut push = |p| out.push(s.on(p, regen));
                let hull = self.series_hulls.as_deref();
                match hull.filter(|_| v.battery.beta <= 0.0) {
                    Some(h) => {
                        self.series_powers(h, n, &power_of, (c, c_0), (lo, hi), s.lambda, &mut push)
                    }
                    None => self.series_powers_dense(
                        powers,
                        &power_of,
                        (c, c_0),
                        (lo, hi),
                        s.lambda,
                        &mut push,
                    ),
                }
            } else {
                out.extend(powers.map(|(_, p)| s.on(p, regen)));
            }
            // The engine powers where P_b reaches a bound or 0 (with
            // and without MG2's regeneration), where the plant's
            // clamps begin: kinks of J between table powers.
            for p_g in [lo - c, -c, hi - c, hi - c_0] {
                if p_g > 0.0 && p_g < gen.p_g(p_max) {
                    out.push(s.on(gen.p_mg_of_p_g(p_g), regen));
                }
            }
        }
        if s.engine_off_allowed {
            out.push(s.off(0.0, regen));
        }
    }

    /// The S-HEV's engine powers `(k, P)` (the e-line's table powers, `k`
    /// their index, and the last) that can hold the least cost, for the
    /// step's battery power without generation `(c, c_0)` \[W\] (with and
    /// without MG2's regeneration) and battery bounds `(lo, hi)` \[W\]. At a
    /// table power the plant's fuel rate is the table's and its battery
    /// power is `P_b = P_g(P) + c`, so its cost is computed here exactly —
    /// until a bound clamps `P_b` and the plant cuts traction, load,
    /// regeneration or generation. So per stretch between the powers where
    /// `P_b` (with and without MG2's regeneration) crosses `lo`, 0 or `hi`,
    /// the power of least cost (ties to the lowest `|P_b|`) goes to the
    /// plant, with the powers on both sides of every crossing and the first
    /// and last, where the clamps take over; the plant's costs decide among
    /// them. Every table power is scanned (the reference of
    /// [`Controller::series_powers`], and the search with quadratic
    /// battery losses).
    pub(super) fn series_powers_dense(
        &self,
        powers: impl Iterator<Item = (usize, f64)>,
        power_of: &dyn Fn(usize) -> f64,
        (c, c_0): (f64, f64),
        (lo, hi): (f64, f64),
        lambda: f64,
        push: &mut dyn FnMut(f64),
    ) {
        let bat = &self.model.vehicle().battery;
        let gen = self.model.vehicle().generator.as_ref().expect("validated");
        // The least model cost of the stretch so far: (cost, P_b, P, k).
        let none = (f64::INFINITY, 0.0, f64::NAN, 0);
        let mut best = none;
        // With quadratic losses J is convex between table powers: the
        // minimum may lie next to the stretch's best, on either side.
        let quadratic = bat.beta > 0.0;
        let push_best = |best: (f64, f64, f64, usize), push: &mut dyn FnMut(f64)| {
            if best.0.is_finite() {
                push(best.2);
                if quadratic {
                    if best.3 > 0 {
                        push(power_of(best.3 - 1));
                    }
                    push(power_of(best.3 + 1));
                }
            }
        };
        // The side of each crossing the last power was on (none yet: MAX).
        let (mut prev_side, mut prev_p) = (u8::MAX, f64::NAN);
        for (k, p) in powers {
            let p_g = gen.p_g(p);
            let b = p_g + c;
            let side = u8::from(b < lo)
                | u8::from(b < 0.0) << 1
                | u8::from(b < hi) << 2
                | u8::from(p_g + c_0 < hi) << 3;
            if side != prev_side {
                push_best(best, push);
                if prev_side != u8::MAX {
                    push(prev_p);
                }
                push(p);
                (best, prev_side) = (none, side);
            }
            // The start charge and MG2's unmet power are the same for all.
            self.series_scan_step(&mut best, k, p, c, (lo, hi), lambda);
            prev_p = p;
        }
        push_best(best, push);
        if prev_side != u8::MAX {
            push(prev_p);
        }
    }
}

/// The least model cost of a stretch so far: (`J` \[g/s\], `P_b` \[W\],
/// `P` \[W\], `k`); none yet: `J = ∞`.
type Best = (f64, f64, f64, usize);
const NONE: Best = (f64::INFINITY, 0.0, f64::NAN, 0);

/// The certified minimum's margin: the hull's least `J` of a stretch is
/// taken where every other table power's lies above it by more than
/// `MARGIN` of the magnitudes of `J`'s terms — far above their rounding
/// (10⁻¹⁶) and the tie tolerance (10⁻¹², [`tie::tolerance`]), so the
/// dense scan's tie rule cannot pick another.
const MARGIN: f64 = 1e-9;

/// Which side of each crossing the engine power's battery power
/// `P_b = P_g + c` \[W\] is on: bit 0 `P_b < lo`, 1 `P_b < 0`, 2
/// `P_b < hi`, 3 `P_g + c_0 < hi` (without MG2's regeneration).
#[inline]
fn side_of(p_g: f64, (c, c_0): (f64, f64), (lo, hi): (f64, f64)) -> u8 {
    let b = p_g + c;
    u8::from(b < lo)
        | u8::from(b < 0.0) << 1
        | u8::from(b < hi) << 2
        | u8::from(p_g + c_0 < hi) << 3
}

impl Controller {
    /// The lower convex hulls of the S-HEV's e-line `(P_k, ṁ_f,k)` \[W,
    /// g/s\] over the table powers `k·ΔP` the screen takes the table's fuel
    /// rate at (`k ≤ n`, `n = ⌊P_max/ΔP⌋`, `P_max` the lesser of the
    /// generator's and the e-line's), derived once per control model (none
    /// for another class).
    pub(super) fn series_hulls_of(model: &crate::plant::Plant) -> Option<RangeHulls> {
        let v = model.vehicle();
        let (eline, gen) = (model.eline()?, v.generator.as_ref()?);
        let p_max = gen.p_max.min(eline.p_max());
        let n = (p_max / eline.dp()).floor();
        if !n.is_finite() || n < 0.0 {
            return None;
        }
        let fuels = eline.fuel_rates();
        let count = (n as usize + 1).min(fuels.len().saturating_sub(1));
        let x = (0..count).map(|k| k as f64 * eline.dp()).collect();
        Some(RangeHulls::new(x, fuels[..count].to_vec()))
    }

    /// [`Controller::series_powers_dense`]'s powers, in its order, from
    /// the lower convex hulls of the e-line instead of a scan of all
    /// `n + 2` powers (`n + 1` table powers `k·ΔP` and `P_max`). With the
    /// battery's linear losses (β = 0) and `P_g = η_g·P` (3.5), the model
    /// cost of a table power in a stretch of one side is affine in the
    /// table's point,
    ///
    /// ```text
    /// J_k = ṁ_f,k − σ·P_k + C        (3.43), (3.118)
    /// σ = η_g·κ·(λ ∓ ½μ),  C = −κ·(λ ∓ ½μ)·c    (P_b = P_g + c ≷ 0)
    /// σ = 0,  C = −λ·P_s(P_b) + ½μ·|P_s(P_b)|   (P_b clamped to lo or hi)
    /// ```
    ///
    /// (`κ = dP_s/dP_b` of the side, `η_+` or `1/η_-`), so its least `J`
    /// is the least tilted value over the stretch's table powers
    /// ([`RangeHulls::min`], `O(log² n)`). The stretches' ends are found by
    /// bisection (`P_b` grows with `P`, so each side bit changes once). The
    /// minimum is the scan's where every other power of the stretch costs
    /// more by [`MARGIN`] of `J`'s terms (the least tilted value of the
    /// two ranges beside it); otherwise (a near tie, non-finite inputs) the
    /// stretch is scanned as the dense search does, tie rule and all. The
    /// powers beyond the table (`k = n + 1`, or where the table ends first)
    /// are scanned as there.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn series_powers(
        &self,
        hulls: &RangeHulls,
        n: usize,
        power_of: &dyn Fn(usize) -> f64,
        (c, c_0): (f64, f64),
        (lo, hi): (f64, f64),
        lambda: f64,
        push: &mut dyn FnMut(f64),
    ) {
        let gen = self.model.vehicle().generator.as_ref().expect("validated");
        let last = n + 1;
        let side = |k: usize| side_of(gen.p_g(power_of(k)), (c, c_0), (lo, hi));
        // Each side bit holds below a battery power and P_b grows with P:
        // the first power where it no longer holds.
        let mut cuts = [0usize; 4];
        for (i, cut) in cuts.iter_mut().enumerate() {
            let (mut a, mut b) = (0, last + 1);
            while a < b {
                let m = (a + b) / 2;
                if side(m) & (1 << i) != 0 {
                    a = m + 1;
                } else {
                    b = m;
                }
            }
            *cut = a;
        }
        cuts.sort_unstable();
        push(power_of(0));
        let mut from = 0;
        for cut in cuts {
            if cut <= from || cut > last {
                continue;
            }
            let best =
                self.series_stretch(hulls, (from, cut - 1), power_of, (c, c_0), (lo, hi), lambda);
            if best.0.is_finite() {
                push(best.2);
            }
            push(power_of(cut - 1));
            push(power_of(cut));
            from = cut;
        }
        let best = self.series_stretch(hulls, (from, last), power_of, (c, c_0), (lo, hi), lambda);
        if best.0.is_finite() {
            push(best.2);
        }
        push(power_of(last));
    }

    /// The dense scan's least model cost over the powers `k ∈ [from, to]`
    /// of one side ([`Controller::series_powers`]).
    fn series_stretch(
        &self,
        hulls: &RangeHulls,
        (from, to): (usize, usize),
        power_of: &dyn Fn(usize) -> f64,
        (c, c_0): (f64, f64),
        (lo, hi): (f64, f64),
        lambda: f64,
    ) -> Best {
        let mut best = NONE;
        let scan = |best: &mut Best, ks: std::ops::RangeInclusive<usize>| {
            for k in ks {
                self.series_scan_step(best, k, power_of(k), c, (lo, hi), lambda);
            }
        };
        let table = hulls.len();
        if from < table {
            let to_t = to.min(table - 1);
            let gen = self.model.vehicle().generator.as_ref().expect("validated");
            let side = side_of(gen.p_g(power_of(from)), (c, c_0), (lo, hi));
            match self.series_tilt(side, c, (lo, hi), lambda, hulls.x_max()) {
                Some((sigma, scale)) => {
                    let (f, k) = hulls.min(from, to_t, sigma);
                    let left = if k > from {
                        hulls.min(from, k - 1, sigma).0
                    } else {
                        f64::INFINITY
                    };
                    let other = left.min(hulls.min(k + 1, to_t, sigma).0);
                    if other - f > MARGIN * (hulls.scale(sigma) + scale) {
                        self.series_scan_step(&mut best, k, power_of(k), c, (lo, hi), lambda);
                    } else {
                        scan(&mut best, from..=to_t);
                    }
                }
                None => scan(&mut best, from..=to_t),
            }
        }
        scan(&mut best, from.max(table)..=to);
        best
    }

    /// The slope `σ` \[g/J\] of `J_k = ṁ_f,k − σ·P_k + C` on `side`
    /// ([`side_of`]) and a bound \[g/s\] on the magnitudes of `J`'s battery
    /// terms besides the fuel up to the table's last power `p_max` \[W\]
    /// (for the margin); none where the inputs are
    /// not finite, the bounds crossed or the losses quadratic.
    fn series_tilt(
        &self,
        side: u8,
        c: f64,
        (lo, hi): (f64, f64),
        lambda: f64,
        p_max: f64,
    ) -> Option<(f64, f64)> {
        let bat = &self.model.vehicle().battery;
        let eta_g = self.model.vehicle().generator.as_ref()?.eta_g;
        let mu = self.mu;
        let finite = [c, lo, hi, lambda, mu, eta_g, bat.eta_plus, bat.eta_minus];
        if bat.beta > 0.0 || !finite.iter().all(|x| x.is_finite()) || lo > hi {
            return None;
        }
        let (k_plus, k_minus) = (
            bat.eta_plus.min(1.0 / bat.eta_minus),
            bat.eta_plus.max(1.0 / bat.eta_minus),
        );
        let w = lambda.abs() + 0.5 * mu.abs();
        let k_max = k_minus.abs().max(k_plus.abs());
        // |λ·P_s| + ½μ·|P_s| ≤ w·κ_max·(η_g·P_max + |c| + |lo| + |hi|).
        let scale = w * k_max * (eta_g * p_max + c.abs() + lo.abs() + hi.abs());
        let sigma = if side & 1 != 0 || side & 4 == 0 {
            0.0
        } else if side & 2 != 0 {
            eta_g * k_minus * (lambda + 0.5 * mu)
        } else {
            eta_g * k_plus * (lambda - 0.5 * mu)
        };
        Some((sigma, scale))
    }

    /// One power of the dense scan: table power `k` at `p` \[W\] replaces
    /// `best` if it is [`tie::better`] (as in
    /// [`Controller::series_powers_dense`]).
    fn series_scan_step(
        &self,
        best: &mut Best,
        k: usize,
        p: f64,
        c: f64,
        (lo, hi): (f64, f64),
        lambda: f64,
    ) {
        let eline = self.model.eline().expect("series HEV");
        let fuels = eline.fuel_rates();
        let bat = &self.model.vehicle().battery;
        let gen = self.model.vehicle().generator.as_ref().expect("validated");
        let b = gen.p_g(p) + c;
        let fuel = if k + 1 < fuels.len() {
            fuels[k]
        } else {
            eline.fuel_rate(p)
        };
        let p_b = b.clampf(lo, hi);
        let cost = self.cost_of(fuel, bat.p_s_of_p_b(p_b), 0.0, false, 1.0, lambda);
        if tie::better(Choice::new(cost, p_b), Choice::new(best.0, best.1)) {
            *best = (cost, p_b, p, k);
        }
    }
}
