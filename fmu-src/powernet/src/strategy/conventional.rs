//! The conventional vehicle's candidates: the alternator outputs at the
//! columns of its table, at its output limit, at zero battery power and at
//! the battery's bounds, and those that put the engine torque on a torque
//! line of the map or on its limits (PSM (6.36)–(6.42)); with PDM the load
//! powers at their bounds (6.44), (6.46)–(6.47).

use super::{Ask, Candidates, Controller};
use crate::numeric::Clampf;
use crate::plant::Setpoints;

impl Controller {
    /// The conventional vehicle's candidates (PSM, with PDM the loads' bounds).
    pub(super) fn conventional_candidates(&self, s: &Ask, out: &mut Candidates) {
        let v = self.model.vehicle();
        let alt = v.alternator.as_ref().expect("validated");
        let (w, p_crank) = self.crank_load(s.d, s.p_pt);
        // The alternator map at the crank speed, looked up once.
        let a = alt.at_speed(w);
        let p_e_max = alt.p_e_max_at(&a);
        // P_g(0 | ω) and P_g(P_e,max | ω) \[W\] (6.2).
        let (g_lo, g_hi) = (alt.p_g_at(0.0, &a), alt.p_g_at(p_e_max, &a));
        let (lo, hi) = self.model.battery_bounds(s.d.h);
        let map = self.model.engine();
        // Load powers: P_L, or with PDM the bounds (6.44), (6.46)–(6.47).
        let loads = &v.loads;
        let p_ls = if self.pdm_extra > 0.0 && !s.baseline {
            let behind = self.pdm_energy < self.pdm_extra * self.pdm_time;
            let lo = loads.p_l_min + if behind { self.pdm_extra } else { 0.0 };
            [lo.min(loads.p_l_max), loads.p_l_max]
        } else {
            [s.p_l, s.p_l]
        };
        for (i, &pl) in p_ls.iter().enumerate() {
            if i == 1 && pl == p_ls[0] {
                break;
            }
            let with = |p_e: f64| Setpoints {
                engine_on: true,
                p_em1: alt.p_g_at(p_e.clampf(0.0, p_e_max), &a),
                p_em2: 0.0,
                p_l: pl,
            };
            out.push(with(pl));
            if !s.restricted {
                // J is piecewise linear in P_e with breakpoints at
                // the table's columns, the output limit, the
                // battery's bounds and the engine torques of the
                // fuel map's grid lines and limits (6.36)–(6.42).
                out.extend(alt.columns_below(p_e_max).map(with));
                out.push(with(p_e_max));
                out.push(with(pl + lo));
                out.push(with(pl + hi));
                let torques = map.torques().iter().copied();
                for tau in torques.chain([map.tau_max(w), map.tau_drag(w)]) {
                    // The alternator's input there is the setpoint itself.
                    let p_g = tau * w - p_crank;
                    if p_g > g_lo && p_g < g_hi {
                        out.push(Setpoints {
                            p_em1: p_g,
                            ..with(0.0)
                        });
                    }
                }
            }
        }
    }
}
