//! Step 2 of the S/P-HEV search: the speeds scanned with the exact minimum
//! of step 1 and the vertices of the arrangement of the problem's curves in
//! the `(ω, τ)` plane — where `J` has a kink along every `τ` (the ends of
//! the speed range, the map's speed grid, `ω = K`), the intersections of
//! the lines `τ = const` (MG2's limits, `P_em2 = 0`, the map's torque grid)
//! with MG1's limits, the battery levels, `τ_max(ω)` and `τ_drag(ω)`, and
//! of those curves with each other, and the max-torque curve's kinks.

use super::floors::Open;
use super::frame::{above_tau_drag, below_tau_max, slope, Pt};
use super::search::{Params, Search};
use super::{ENGINE_MARGIN, SMALL};
use crate::numeric::{bisect, quadratic_roots};

/// Speeds to scan (with `J*` and its point at each), and vertices `(ω, τ)`
/// to evaluate near their torque: the buffers of one thread's searches,
/// kept between calls (a call allocates only when it needs more room than
/// any before it on its thread).
#[derive(Default)]
pub(super) struct Speeds {
    /// The scan's speeds \[rad/s\].
    pub(super) w: Vec<f64>,
    /// `J* = min_τ J` \[g/s\] and its point at each of them.
    pub(super) js: Vec<f64>,
    pub(super) ps: Vec<Pt>,
    /// The vertices `(ω [rad/s], τ [N·m])` evaluated near their torque.
    pub(super) pts: Vec<(f64, f64)>,
    /// The max-torque curve's torques as the search bounds them.
    pub(super) tmax_inside: Vec<f64>,
    /// The grid's scan speeds with their floors of `J` (`(floor, ω)`).
    pub(super) later: Vec<(f64, f64)>,
    /// Whether line vertices go to `pts` (else to `w`).
    pub(super) line_points: bool,
    /// Whether the vertices of two curves, and the max-torque curve's
    /// kinks, go to `pts` (else to `w`).
    pub(super) curve_points: bool,
    /// The speed range searched \[rad/s\].
    pub(super) lo: f64,
    pub(super) hi: f64,
}

thread_local! {
    pub(super) static SPEEDS: std::cell::RefCell<Speeds> = std::cell::RefCell::default();
}

impl Speeds {
    /// A scan speed `w` \[rad/s\] (none outside the range).
    pub(super) fn push(&mut self, w: f64) {
        if w.is_finite() && w >= self.lo && w <= self.hi {
            self.w.push(w);
        }
    }

    /// A vertex of the line `τ = tau` at speed `w`.
    pub(super) fn push_vertex(&mut self, w: f64, tau: f64) {
        self.push_to(self.line_points, w, tau);
    }

    /// A vertex `(ω, τ) = (w, tau)` of two curves.
    pub(super) fn push_point(&mut self, w: f64, tau: f64) {
        self.push_to(self.curve_points, w, tau);
    }

    fn push_to(&mut self, points: bool, w: f64, tau: f64) {
        if !points {
            self.push(w);
        } else if w.is_finite() && w >= self.lo && w <= self.hi {
            self.pts.push((w, tau));
        }
    }
}

impl Search<'_, '_> {
    /// The speeds of the scan: the range's ends, a uniform grid, the map's
    /// speeds and `ω = K`.
    pub(super) fn scan_speeds(&self, pa: &Params, s: &mut Speeds) {
        let n_uniform = pa.n_uniform;
        let c = &self.c;
        let (map, k) = (self.m.map, c.k);
        s.push(c.wlo);
        s.push(c.whi);
        for i in 1..n_uniform.saturating_sub(1) {
            s.push(c.wlo + (c.whi - c.wlo) * i as f64 / (n_uniform - 1) as f64);
        }
        for &w in map.speeds() {
            s.push(w);
        }
        s.push(k);
    }

    /// Step 2's vertices other than the scan speeds (to `s.pts`, or as
    /// speeds to `s.w`; see [`Speeds`]), but none on a curve that `open`
    /// closes.
    pub(super) fn vertices(&self, pa: &Params, s: &mut Speeds, open: Open) {
        let drag = open.drag;
        let c = &self.c;
        let (mg1, mg2, map) = (self.m.mg1, self.m.mg2, self.m.map);
        let k = c.k;
        let (tw, tt) = map.max_torque_curve();
        for (&w, &t) in tw.iter().zip(tt) {
            s.push_point(w, below_tau_max(t));
        }
        let levels = [c.lo, c.hi, 0.0];
        let m1s = [mg1.p_em_min, mg1.p_em_max];
        // MG1 limit ∩ battery level: P_e2, hence P_em2 and τ, are fixed.
        for (&m, &m_open) in m1s.iter().zip(&open.mg1) {
            for (&l, &l_open) in levels.iter().zip(&open.levels) {
                let p2 = mg2.p_em_of_p_e(l + c.p_l - mg1.p_e_of_p_em(m));
                if m_open && l_open && p2 >= mg2.p_em_min && p2 <= mg2.p_em_max {
                    let tau = (p2 + c.p_pt) / k;
                    if tau.abs() > SMALL && (drag || tau > 0.0) {
                        s.push_point(k + m / tau, tau);
                    }
                }
            }
        }
        // Curves ∩ the max-torque curve, per segment τ = p + q ω.
        if c.thi > 0.0 {
            for seg in 0..tw.len().saturating_sub(1) {
                let (s0, s1) = (tw[seg], tw[seg + 1]);
                let (t_min, t_max) = (tt[seg].min(tt[seg + 1]), tt[seg].max(tt[seg + 1]));
                if s1 < c.wlo || s0 > c.whi || t_min > c.thi || t_max < c.tlo {
                    continue;
                }
                // The curve as the search bounds τ (ENGINE_MARGIN inside).
                let (t0, t1) = (below_tau_max(tt[seg]), below_tau_max(tt[seg + 1]));
                let q = (t1 - t0) / (s1 - s0);
                let p = t0 - q * s0;
                let mut push_in = |r: [Option<f64>; 2]| {
                    for w in r.into_iter().flatten() {
                        if w >= s0 && w <= s1 {
                            s.push_point(w, p + q * w);
                        }
                    }
                };
                // MG1 limit: (p + q ω)(ω − K) = m.
                for (&m, _) in m1s.iter().zip(&open.mg1).filter(|x| *x.1) {
                    push_in(quadratic_roots(q, p - q * k, -p * k - m));
                }
                for (&l, _) in levels.iter().zip(&open.levels).filter(|x| *x.1) {
                    self.level_crossings((p, q), (s0, s1), l, |w| {
                        s.push_point(w, p + q * w);
                    });
                }
            }
        }
        // Curves ∩ the drag-torque curve (where the engine may be dragged):
        // sign changes on the uniform speeds, then bisection.
        if c.tlo < 0.0 && pa.n_drag >= 2 && drag {
            let n_drag = pa.n_drag;
            // P_em1 and P_b on the curve (as best_at bounds it) minus the
            // limits and levels.
            let g = |w: f64| -> [f64; 5] {
                let tau = above_tau_drag(map.tau_drag(w));
                let p1 = tau * (w - k);
                let pb = self.p_b(w - k, tau);
                [
                    p1 - mg1.p_em_min,
                    p1 - mg1.p_em_max,
                    pb - c.lo,
                    pb - c.hi,
                    pb,
                ]
            };
            let g1 = |w: f64, f: usize| -> f64 {
                let tau = above_tau_drag(map.tau_drag(w));
                match f {
                    0 => tau * (w - k) - mg1.p_em_min,
                    1 => tau * (w - k) - mg1.p_em_max,
                    2 => self.p_b(w - k, tau) - c.lo,
                    3 => self.p_b(w - k, tau) - c.hi,
                    _ => self.p_b(w - k, tau),
                }
            };
            let step = (c.whi - c.wlo) / (n_drag - 1) as f64;
            let mut prev = g(c.wlo);
            for i in 1..n_drag {
                let w = if i + 1 == n_drag {
                    c.whi
                } else {
                    c.wlo + step * i as f64
                };
                let cur = g(w);
                let f_open = open.limits_then_levels();
                for f in 0..5 {
                    if f_open[f] && (prev[f] < 0.0) != (cur[f] < 0.0) {
                        let neg_a = prev[f] < 0.0;
                        let (a, b) = bisect(|m| g1(m, f), (w - step, w), neg_a, 1e-9);
                        for w in [a, b] {
                            s.push_point(w, above_tau_drag(map.tau_drag(w)));
                        }
                    }
                }
                prev = cur;
            }
        }
        // Lines τ = const: MG2 limits, P_em2 = 0, the torque grid; the
        // max-torque curve as the search bounds τ.
        let mut inside = std::mem::take(&mut s.tmax_inside);
        inside.clear();
        inside.extend(tt.iter().map(|&t| below_tau_max(t)));
        // A line crosses the curve only strictly between its extremes.
        let (in_lo, in_hi) = inside
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
                (a.min(t), b.max(t))
            });
        let mut line = |tau: f64| {
            if !(tau >= c.tlo && tau <= c.thi) || tau.abs() <= SMALL || (tau < 0.0 && !drag) {
                return;
            }
            let e2 = mg2.p_e_of_p_em(k * tau - c.p_pt);
            let p1s = [
                mg1.p_em_min,
                mg1.p_em_max,
                mg1.p_em_of_p_e(c.lo + c.p_l - e2),
                mg1.p_em_of_p_e(c.hi + c.p_l - e2),
                mg1.p_em_of_p_e(c.p_l - e2),
            ];
            for (p1, _) in p1s
                .into_iter()
                .zip(open.limits_then_levels())
                .filter(|x| x.1)
            {
                s.push_vertex(k + p1 / tau, tau);
            }
            if tau > 0.0 {
                if !(tau > in_lo && tau < in_hi) {
                    return;
                }
                for (seg, t) in inside.windows(2).enumerate() {
                    let (t0, t1) = (t[0], t[1]);
                    if (t0 - tau) * (t1 - tau) < 0.0 {
                        let w = tw[seg] + (tau - t0) / (t1 - t0) * (tw[seg + 1] - tw[seg]);
                        s.push_vertex(w, tau);
                    }
                }
            } else {
                // τ_drag(ω) = τ as the search bounds it: above_tau_drag(t_d)
                // = t_d (1 − m) + m for t_d < 0.
                let t_d = (tau - ENGINE_MARGIN) / (1.0 - ENGINE_MARGIN);
                for w in self.drag_speeds(t_d).into_iter().flatten() {
                    s.push_vertex(w, tau);
                }
            }
        };
        line(c.t2lo);
        line(c.t2hi);
        line(c.t2zero);
        for &t in map.torques() {
            line(t);
        }
        s.tmax_inside = inside;
    }

    /// The speeds in `[s0, s1]` where the torque line `τ = p + qω` crosses
    /// the battery level `P_b = level` \[W\], to `push`: per stretch
    /// between the kinks of `P_e1` (`ω = K`, `τ = 0`) and of `P_e2`
    /// (`K τ = p_pt`), on which the machines' slopes `(g1, g2)` are fixed,
    /// the roots in it of `g1 (p + qω)(ω − K) + g2 (K (p + qω) − p_pt) −
    /// P_L = level`.
    pub(super) fn level_crossings(
        &self,
        (p, q): (f64, f64),
        (s0, s1): (f64, f64),
        level: f64,
        mut push: impl FnMut(f64),
    ) {
        let (c, mg1, mg2) = (&self.c, self.m.mg1, self.m.mg2);
        let k = c.k;
        let mut cuts = [s0, s1, s1, s1, s1];
        let mut n = 1;
        let mut kinks = if q != 0.0 {
            [k, -p / q, (c.p_pt / k - p) / q]
        } else {
            [k, f64::NAN, f64::NAN]
        };
        kinks.sort_unstable_by(f64::total_cmp);
        for x in kinks {
            if x > cuts[n - 1] && x < s1 {
                cuts[n] = x;
                n += 1;
            }
        }
        cuts[n] = s1;
        for w in cuts[..=n].windows(2) {
            let (a, b) = (w[0], w[1]);
            let wm = 0.5 * (a + b);
            let tm = p + q * wm;
            let (g1, g2) = (slope(mg1, tm * (wm - k)), slope(mg2, k * tm - c.p_pt));
            let qa = g1 * q;
            let qb = g1 * (p - q * k) + g2 * k * q;
            let qc = -g1 * p * k + g2 * (k * p - c.p_pt) - c.p_l - level;
            for r in quadratic_roots(qa, qb, qc).into_iter().flatten() {
                if r >= a && r <= b {
                    push(r);
                }
            }
        }
    }

    /// The speeds where `τ_drag(ω) = t` \[N·m\] (the roots of the drag
    /// polynomial, [`EngineMap::drag_polynomial`](crate::engine::EngineMap::drag_polynomial)).
    pub(super) fn drag_speeds(&self, t: f64) -> [Option<f64>; 2] {
        let (c1, c2) = self.m.map.drag_polynomial();
        quadratic_roots(c2, c1, -t)
    }
}
