//! The belt-driven alternator of the conventional vehicle (6.2), (6.17).
//!
//! The thesis prints no alternator data: it shows the efficiency map of a
//! belt-driven 1.6 kW generator (Fig. 2.4) and states (6.4.1) that a
//! conventional alternator is 40–80 % efficient, that the large variations
//! come from friction losses that dominate at zero output, that the
//! mechanical input rises almost proportionally with the output and more
//! than proportionally at high output. [`Alternator`] is a *representative*
//! 14 V claw-pole alternator of the 120 A class with those properties —
//! representative, **not measured**: its numbers are chosen to reproduce the
//! shape and level of typical published efficiency and output curves of
//! such machines (manufacturers' data sheets and the alternator literature
//! show peak efficiencies of 65–75 %, 50–60 % at rated output, and well
//! under 50 % at light load and high speed), not fitted to a particular unit.
//!
//! Choices (the built-in conventional vehicle's, and the tests' preset
//! `AlternatorParams::mondeo_like`) and why:
//!
//! * Output voltage `V` = 13.7 V: the regulated voltage of the thesis'
//!   Mondeo tests (6.6.3). Powers are converted to the DC output current
//!   `I = P_e / V`.
//! * Pulley ratio `k` = 2.7 (alternator/engine speed): usual range 2.5–3;
//!   engine idle (≈ 800 rpm) gives ≈ 2160 alternator rpm, 6667 engine rpm
//!   the alternator's 18 000 rpm limit.
//! * Output current limit (the "current–speed curve" of data sheets):
//!   `I_max(ω_a) = I_∞·(ω_a − ω_0)/(ω_a − ω_0 + ω_k)` above the cut-in speed
//!   `ω_0` = 1000 rpm (0 below), with knee `ω_k` = 1000 rpm and `I_∞` such
//!   that `I_max` = 120 A at the rated 6000 rpm. That gives 1644 W rated
//!   (≈ the 1.6 kW of Fig. 2.4), ≈ 1.05 kW at engine idle, 1.86 kW at
//!   18 000 rpm.
//! * Losses `P_g − P_e` (mechanical input minus electric output), each a
//!   standard term of alternator loss analyses:
//!   * bearings and brushes: constant friction torque 0.05 N·m → `T_f·ω_a`;
//!   * fan and windage: `k_w·ω_a³`, 450 W at 18 000 rpm;
//!   * iron (at nominal flux, a simplification): hysteresis `k_h·ω_a`
//!     (0.05 W·s/rad) and eddy currents `k_e·ω_a²` (6·10⁻⁵ W·s²/rad²);
//!   * stator copper: `R·I²` with 25 mΩ equivalent DC-side resistance (hot);
//!   * rectifier: `V_d·I`, two diodes in the current path, 1.8 V;
//!   * field: `V·i_f`, field current rising from 0.5 A at no load to 5 A at
//!     the current limit as `i_f = i_f0 + (i_f,max − i_f0)·u²`,
//!     `u = I/I_max(ω_a)` (clamped to 1): a low-speed machine needs full
//!     excitation to deliver its limit.
//!
//!   The speed-only terms (friction, windage, iron; ≈ 58 W at 1500 engine
//!   rpm, ≈ 287 W at 4000 rpm) are the "large relative losses at low power";
//!   rectifier and field make the input rise almost proportionally, copper
//!   and field more than proportionally near the limit.
//! * Resulting efficiency `P_e/P_g` between 20 % and 100 % of the speed's
//!   maximum output: 0.71–0.77 at 800–1500 engine rpm, 0.68–0.73 at 2000
//!   rpm, 0.50–0.64 at 4000 rpm; below 0.4 only at light load and high
//!   speed (0.36 at 10 % and 4000 rpm, 0.21 at 10 % and 6000 rpm).
//!
//! The map `P_g = g(P_e | ω)` (6.2) is tabulated from that loss model on a
//! regular grid (engine speed × electric power) and evaluated bilinearly,
//! as a measured map would be; [`Alternator::quadratic_fit`] gives the
//! speed-dependent quadratic (6.17) of the thesis' QP strategy.

use super::check_at_least;
use crate::numeric::nan0;
use crate::numeric::Clampf;
use std::fmt;

/// Physical loss model of a belt-driven claw-pole alternator (see the
/// [module documentation](crate::machine) for the model, the numbers and their
/// provenance). The parameters of an [`Alternator`]; serialised in its place.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AlternatorParams {
    /// Regulated output voltage `V` \[V\]; `I = P_e/V`.
    pub voltage: f64,
    /// Pulley ratio `k = ω_a/ω` \[-\] (alternator speed over engine speed).
    pub pulley_ratio: f64,
    /// Rated output current `I_rated` \[A\] at `omega_rated`.
    pub i_rated: f64,
    /// Alternator speed of the rated current `ω_rated` \[rad/s\].
    pub omega_rated: f64,
    /// Cut-in speed `ω_0` \[rad/s\] (alternator shaft): no output below it.
    pub omega_cut_in: f64,
    /// Knee speed `ω_k` \[rad/s\] of the current curve
    /// `I_max = I_∞(ω_a − ω_0)/(ω_a − ω_0 + ω_k)`.
    pub omega_knee: f64,
    /// Highest alternator speed `ω_a,max` \[rad/s\]; the map covers engine
    /// speeds `0 ..= ω_a,max/k`.
    pub omega_max: f64,
    /// Bearing and brush friction torque `T_f` \[N·m\]: loss `T_f ω_a`.
    pub t_friction: f64,
    /// Fan and windage coefficient `k_w` \[W·s³/rad³\]: loss `k_w ω_a³`.
    pub k_windage: f64,
    /// Hysteresis coefficient `k_h` \[W·s/rad\]: iron loss `k_h ω_a`.
    pub k_hysteresis: f64,
    /// Eddy-current coefficient `k_e` \[W·s²/rad²\]: iron loss `k_e ω_a²`.
    pub k_eddy: f64,
    /// Equivalent stator resistance seen from the DC side `R` \[Ω\]: loss
    /// `R I²`.
    pub r_stator: f64,
    /// Rectifier forward voltage `V_d` \[V\] (diodes in the current path):
    /// loss `V_d I`.
    pub v_rectifier: f64,
    /// Field current at no load `i_f0` \[A\].
    pub i_field_min: f64,
    /// Field current at the current limit `i_f,max` \[A\]; field loss `V i_f`.
    pub i_field_max: f64,
}

pub(super) const RPM: f64 = std::f64::consts::PI / 30.0;

impl AlternatorParams {
    /// The representative 14 V / 120 A alternator of the module
    /// documentation, at the thesis' 13.7 V.
    #[cfg(test)]
    pub fn mondeo_like() -> AlternatorParams {
        AlternatorParams {
            voltage: 13.7,
            pulley_ratio: 2.7,
            i_rated: 120.0,
            omega_rated: 6000.0 * RPM,
            omega_cut_in: 1000.0 * RPM,
            omega_knee: 1000.0 * RPM,
            omega_max: 18_000.0 * RPM,
            t_friction: 0.05,
            // 450 W at 18 000 rpm.
            k_windage: 450.0 / (18_000.0 * RPM).powi(3),
            k_hysteresis: 0.05,
            k_eddy: 6e-5,
            r_stator: 0.025,
            v_rectifier: 1.8,
            i_field_min: 0.5,
            i_field_max: 5.0,
        }
    }

    /// Checks every parameter (finite; voltage, pulley ratio, rated current,
    /// knee speed > 0; `0 ≤ ω_0 < ω_rated ≤ ω_a,max`; loss coefficients ≥ 0;
    /// `0 ≤ i_f0 ≤ i_f,max`); the message names the field.
    pub fn validate(&self) -> Result<(), String> {
        const WHAT: &str = "alternator";
        for (field, x) in [
            ("voltage", self.voltage),
            ("pulley_ratio", self.pulley_ratio),
            ("i_rated", self.i_rated),
            ("omega_knee", self.omega_knee),
        ] {
            check_at_least(WHAT, field, x, 0.0, true)?;
        }
        for (field, x) in [
            ("omega_cut_in", self.omega_cut_in),
            ("t_friction", self.t_friction),
            ("k_windage", self.k_windage),
            ("k_hysteresis", self.k_hysteresis),
            ("k_eddy", self.k_eddy),
            ("r_stator", self.r_stator),
            ("v_rectifier", self.v_rectifier),
            ("i_field_min", self.i_field_min),
        ] {
            check_at_least(WHAT, field, x, 0.0, false)?;
        }
        check_at_least(
            WHAT,
            "omega_rated",
            self.omega_rated,
            self.omega_cut_in,
            true,
        )?;
        check_at_least(WHAT, "omega_max", self.omega_max, self.omega_rated, false)?;
        check_at_least(
            WHAT,
            "i_field_max",
            self.i_field_max,
            self.i_field_min,
            false,
        )
    }

    /// Current–speed curve: the most DC current the alternator delivers at
    /// alternator speed `omega_alt` \[rad/s\], `I_max` \[A\]; 0 at and below
    /// cut-in (and for NaN).
    pub fn i_max(&self, omega_alt: f64) -> f64 {
        let shape = |w: f64| (w - self.omega_cut_in) / (w - self.omega_cut_in + self.omega_knee);
        if omega_alt > self.omega_cut_in {
            self.i_rated * shape(omega_alt) / shape(self.omega_rated)
        } else {
            0.0
        }
    }

    /// Losses that depend on speed only (friction, windage, iron) \[W\] at
    /// alternator speed `omega_alt` \[rad/s\] (negative and NaN count as 0).
    pub fn p_loss_no_load(&self, omega_alt: f64) -> f64 {
        let w = omega_alt.max(0.0);
        (self.t_friction + self.k_hysteresis) * w + self.k_eddy * w * w + self.k_windage * w * w * w
    }

    /// The loss model itself, untabulated: mechanical input `P_g` \[W\] for
    /// electric output `p_e` \[W\] at alternator speed `omega_alt` \[rad/s\],
    /// (6.2). Defined also beyond `V·I_max(ω_a)` (not reachable by the
    /// machine). Negative `p_e`, negative speed and NaN count as 0.
    pub fn p_g_model(&self, p_e: f64, omega_alt: f64) -> f64 {
        let p_e = p_e.max(0.0);
        let w = omega_alt.max(0.0);
        let i = p_e / self.voltage;
        let i_max = self.i_max(w);
        let u = if i_max > 0.0 {
            (i / i_max).min(1.0)
        } else if i > 0.0 {
            1.0
        } else {
            0.0
        };
        let i_field = self.i_field_min + (self.i_field_max - self.i_field_min) * u * u;
        p_e + self.p_loss_no_load(w)
            + self.r_stator * i * i
            + self.v_rectifier * i
            + self.voltage * i_field
    }
}

/// Rows (engine speeds) of the alternator map.
const MAP_SPEEDS: usize = 91;
/// Columns (electric powers) of the alternator map.
const MAP_POWERS: usize = 49;
/// Sample points of the least-squares fit (6.17).
const FIT_POINTS: usize = 41;

/// Belt-driven alternator of the conventional vehicle: the static map
/// `P_g = g(P_e | ω)` (6.2), tabulated from an [`AlternatorParams`] loss
/// model on a grid of engine speed `ω` (`0 ..= ω_a,max/k`, 91 rows) × electric
/// output `P_e` (`0 ..= V·I_max(ω_a,max)`, 49 columns), with the maximum
/// output per row.
///
/// Serialises as its [`AlternatorParams`]; deserialising validates them and
/// builds the table.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "AlternatorParams", into = "AlternatorParams")]
pub struct Alternator {
    params: AlternatorParams,
    /// Engine speed step between rows \[rad/s\].
    d_omega: f64,
    /// Electric power step between columns \[W\].
    pub(super) d_p: f64,
    /// Maximum electric output of each row \[W\].
    p_e_max: Vec<f64>,
    /// Mechanical input `P_g` \[W\], row-major `MAP_SPEEDS × MAP_POWERS`.
    p_g: Vec<f64>,
}

impl TryFrom<AlternatorParams> for Alternator {
    type Error = String;
    fn try_from(params: AlternatorParams) -> Result<Self, String> {
        Alternator::new(params)
    }
}

impl From<Alternator> for AlternatorParams {
    fn from(a: Alternator) -> Self {
        a.params
    }
}

impl fmt::Display for Alternator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.params;
        write!(
            f,
            "alternator {} V, {} A at {:.0} rpm, pulley {}",
            p.voltage,
            p.i_rated,
            p.omega_rated / RPM,
            p.pulley_ratio
        )
    }
}

/// The alternator map's row at one engine speed ([`Alternator::at_speed`]):
/// the speed interval `i` of the table and the fraction `s ∈ [0, 1]` in it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AltAtSpeed {
    i: usize,
    s: f64,
}

/// The alternator map's row at one speed with its columns interpolated
/// ([`Alternator::row_at`]).
#[derive(Clone, Copy, Debug)]
pub struct AltRow {
    /// The row's place in the table.
    pub at: AltAtSpeed,
    /// `P_g(j ΔP_e | ω)` \[W\] of the columns `j` (6.2).
    cols: [f64; MAP_POWERS],
    /// Columns per watt of `P_g` of the line through the row's ends
    /// \[1/W\]: where the search for a `P_g`'s cell starts.
    cells_per_w: f64,
}

/// Cell index and fraction of `x ≥ 0` on a grid of `n` points with unit
/// spacing: `(i, s)` with `i ≤ n − 2`; `s ∈ [0, 1]` inside, `s > 1` past the
/// last point.
#[inline]
fn cell(x: f64, n: usize) -> (usize, f64) {
    let last = (n - 2) as f64;
    // `floor` for x ≥ 0 without a libm call (the cast truncates); below 0
    // and NaN the first cell.
    let i = if x > 0.0 {
        (x as usize as f64).min(last)
    } else {
        0.0
    };
    (i as usize, x - i)
}

impl Alternator {
    /// Validates `params` and tabulates the map.
    pub fn new(params: AlternatorParams) -> Result<Alternator, String> {
        params.validate()?;
        let a = Alternator::tabulate(params);
        if !(a.d_omega.is_finite() && a.d_omega > 0.0 && a.d_p.is_finite() && a.d_p > 0.0) {
            return Err(format!(
                "alternator: no usable map (speed step {} rad/s, power step {} W)",
                a.d_omega, a.d_p
            ));
        }
        Ok(a)
    }

    /// The map of `params` (assumed valid; invalid ones give a meaningless
    /// but harmless table).
    fn tabulate(params: AlternatorParams) -> Alternator {
        let k = params.pulley_ratio;
        let d_omega = params.omega_max / k / (MAP_SPEEDS - 1) as f64;
        let p_top = params.voltage * params.i_max(params.omega_max);
        let d_p = p_top / (MAP_POWERS - 1) as f64;
        let mut p_e_max = Vec::with_capacity(MAP_SPEEDS);
        let mut p_g = Vec::with_capacity(MAP_SPEEDS * MAP_POWERS);
        for i in 0..MAP_SPEEDS {
            let omega_alt = k * d_omega * i as f64;
            p_e_max.push(params.voltage * params.i_max(omega_alt));
            for j in 0..MAP_POWERS {
                p_g.push(params.p_g_model(d_p * j as f64, omega_alt));
            }
        }
        Alternator {
            params,
            d_omega,
            d_p,
            p_e_max,
            p_g,
        }
    }

    /// [`AlternatorParams::mondeo_like`], tabulated (the preset is valid;
    /// tested).
    #[cfg(test)]
    pub fn mondeo_like() -> Alternator {
        Alternator::tabulate(AlternatorParams::mondeo_like())
    }

    /// The loss-model parameters the map was built from.
    pub fn params(&self) -> &AlternatorParams {
        &self.params
    }

    /// Alternator shaft speed `ω_a = k·ω` \[rad/s\] at engine speed
    /// `omega_engine` \[rad/s\] (NaN counts as 0).
    pub fn omega_alt(&self, omega_engine: f64) -> f64 {
        self.params.pulley_ratio * nan0(omega_engine)
    }

    /// Highest engine speed of the map \[rad/s\] (`ω_a,max/k`); faster
    /// engine speeds are evaluated at it.
    pub fn omega_engine_max(&self) -> f64 {
        self.d_omega * (MAP_SPEEDS - 1) as f64
    }

    /// Row cell of an engine speed: clamped to `[0, ω_max]`, NaN → 0.
    #[inline]
    fn row(&self, omega_engine: f64) -> (usize, f64) {
        let w = nan0(omega_engine).clampf(0.0, self.omega_engine_max());
        let (i, s) = cell(w / self.d_omega, MAP_SPEEDS);
        (i, s.min(1.0))
    }

    /// The map at one engine speed `omega_engine` \[rad/s\] (speed handling
    /// as in [`Alternator::p_g`]): what the evaluations of several outputs at
    /// that speed share (a step's candidates).
    #[inline]
    pub fn at_speed(&self, omega_engine: f64) -> AltAtSpeed {
        let (i, s) = self.row(omega_engine);
        AltAtSpeed { i, s }
    }

    /// Mechanical input power `P_g = g(P_e | ω)` \[W\], (6.2), for electric
    /// output `p_e` \[W\] at engine speed `omega_engine` \[rad/s\]: bilinear in
    /// the table. `p_e` is meant to lie in `[0, p_e_max(ω)]` (6.10); above it
    /// the map continues the loss model (linear extrapolation beyond the
    /// table), which stays increasing but is not reachable — callers enforce
    /// the limit. Negative `p_e` and NaN count as 0; the engine speed is
    /// clamped to `[0, omega_engine_max]` (NaN → 0). No allocation.
    pub fn p_g(&self, p_e: f64, omega_engine: f64) -> f64 {
        self.p_g_at(p_e, &self.at_speed(omega_engine))
    }

    /// [`Alternator::p_g`] \[W\] at output `p_e` \[W\] and the speed of `a`
    /// (the same numbers, the row looked up once).
    #[inline]
    pub fn p_g_at(&self, p_e: f64, a: &AltAtSpeed) -> f64 {
        let p_e = p_e.max(0.0);
        let (i, s) = (a.i, a.s);
        let (j, t) = cell(p_e / self.d_p, MAP_POWERS);
        let at = |r: usize| {
            let a = self.p_g[r * MAP_POWERS + j];
            let b = self.p_g[r * MAP_POWERS + j + 1];
            a + (b - a) * t
        };
        let lo = at(i);
        let hi = at(i + 1);
        lo + (hi - lo) * s
    }

    /// The inverse of [`Alternator::p_g`] at engine speed `omega_engine`
    /// \[rad/s\]: the largest electric output `P_e ∈ [0, p_e_hi]` \[W\] whose
    /// input `P_g(P_e | ω)` is at most `p_g` \[W\] (6.2); `0` when even
    /// `P_g(0 | ω)` exceeds `p_g`, `p_e_hi` when `P_g(p_e_hi | ω) ≤ p_g`. At a
    /// fixed speed the map is piecewise linear in `P_e` (linear between its
    /// columns), so the crossing is solved in its column; `p_g` and `p_e_hi`
    /// NaN count as 0. The result is within a rounding error of the crossing
    /// (`P_g` of it exceeds `p_g` by at most 10⁻⁹ W, else the crossing is
    /// bisected). No allocation.
    pub fn p_e_of_p_g(&self, p_g: f64, omega_engine: f64, p_e_hi: f64) -> f64 {
        self.p_e_of_p_g_at(p_g, &self.at_speed(omega_engine), p_e_hi)
    }

    /// [`Alternator::p_e_of_p_g`] \[W\] for input `p_g` \[W\] and cap
    /// `p_e_hi` \[W\] at the speed of `a` (the same numbers, the row looked
    /// up once).
    pub fn p_e_of_p_g_at(&self, p_g: f64, a: &AltAtSpeed, p_e_hi: f64) -> f64 {
        let hi = nan0(p_e_hi).max(0.0);
        let (i, s) = (a.i, a.s);
        let col = |j: usize| {
            let (lo, up) = (
                self.p_g[i * MAP_POWERS + j],
                self.p_g[(i + 1) * MAP_POWERS + j],
            );
            lo + (up - lo) * s
        };
        // The cell below the first column above p_g (the columns increase;
        // past the last one the table continues linearly in its last cell).
        let below = |p_g: f64| {
            let (mut j, mut top) = (0, MAP_POWERS - 2);
            while j < top {
                let mid = (j + top).div_ceil(2);
                if col(mid) <= p_g {
                    j = mid;
                } else {
                    top = mid - 1;
                }
            }
            j
        };
        self.invert(
            p_g,
            a,
            hi,
            self.p_g_at(hi, a),
            self.p_g_at(0.0, a),
            col,
            below,
        )
        .0
    }

    /// [`Alternator::p_e_of_p_g`] \[W\] for input `p_g` \[W\] and cap
    /// `p_e_hi` \[W\] on the map's row `r` at one speed, given `P_g(p_e_hi |
    /// ω)` \[W\] as `p_g_hi` (NaN `p_e_hi` counts as 0 there too): the
    /// same numbers as [`Alternator::p_e_of_p_g_at`], the row's columns and
    /// `P_g(0 | ω)` found once for several inversions (a step's candidates).
    /// Returns `(P_e, P_g(P_e | ω))` \[W, W\]: the input of the output found
    /// too, as [`Alternator::p_g_at`] gives it.
    #[inline]
    pub fn p_e_of_p_g_row(&self, p_g: f64, r: &AltRow, p_e_hi: f64, p_g_hi: f64) -> (f64, f64) {
        let hi = nan0(p_e_hi).max(0.0);
        // The same cell as the bisection of `p_e_of_p_g_at` (the last
        // column `j ≤ MAP_POWERS − 2` at or below p_g; the columns increase),
        // from the cell of the line through the row's ends, a step or two
        // from it (the map is nearly linear in P_e).
        let below = |p_g: f64| {
            let guess = (p_g - r.cols[0]) * r.cells_per_w;
            let mut j = if guess > 0.0 {
                (guess as usize).min(MAP_POWERS - 2)
            } else {
                0
            };
            while j < MAP_POWERS - 2 && r.cols[j + 1] <= p_g {
                j += 1;
            }
            while j > 0 && r.cols[j] > p_g {
                j -= 1;
            }
            j
        };
        self.invert(p_g, &r.at, hi, p_g_hi, r.cols[0], |j| r.cols[j], below)
    }

    /// The inversion of [`Alternator::p_e_of_p_g`] at the speed of `a` with
    /// cap `hi ≥ 0` \[W\], `P_g(hi | ω)` = `p_g_hi` and `P_g(0 | ω)` = `p_g_0`
    /// \[W\] given, the map's columns `P_g(j ΔP_e | ω)` \[W\] by `col` and
    /// by `below` the last column `j ≤ MAP_POWERS − 2` at or below a `p_g`
    /// \[W\] that is at or above the first. Returns the output and
    /// [`Alternator::p_g_at`] of it \[W, W\].
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn invert(
        &self,
        p_g: f64,
        a: &AltAtSpeed,
        hi: f64,
        p_g_hi: f64,
        p_g_0: f64,
        col: impl Fn(usize) -> f64,
        below: impl Fn(f64) -> usize,
    ) -> (f64, f64) {
        let p_g = nan0(p_g);
        if p_g_hi <= p_g {
            return (hi, p_g_hi);
        }
        if p_g_0 > p_g {
            return (0.0, p_g_0);
        }
        let j = below(p_g);
        // In the cell the map is linear in P_e: the crossing in closed form.
        let (c0, c1) = (col(j), col(j + 1));
        let x = if c1 > c0 {
            (j as f64 + (p_g - c0) / (c1 - c0)) * self.d_p
        } else {
            j as f64 * self.d_p
        };
        let x = x.clampf(0.0, hi);
        let y = self.p_g_at(x, a);
        if y <= p_g + 1e-9 {
            return (x, y);
        }
        let x = crate::numeric::largest_feasible(0.0, hi, |m| self.p_g_at(m, a) - p_g);
        (x, self.p_g_at(x, a))
    }

    /// The map's row at engine speed `omega_engine` \[rad/s\] (speed
    /// handling as in [`Alternator::p_g`]) with its columns `P_g(j ΔP_e | ω)`
    /// \[W\] interpolated: what [`Alternator::p_e_of_p_g_row`] inverts.
    pub fn row_at(&self, omega_engine: f64) -> AltRow {
        let at = self.at_speed(omega_engine);
        let (i, s) = (at.i, at.s);
        let mut cols = [0.0; MAP_POWERS];
        for (j, c) in cols.iter_mut().enumerate() {
            let (lo, up) = (
                self.p_g[i * MAP_POWERS + j],
                self.p_g[(i + 1) * MAP_POWERS + j],
            );
            *c = lo + (up - lo) * s;
        }
        let span = cols[MAP_POWERS - 1] - cols[0];
        let cells_per_w = if span > 0.0 {
            (MAP_POWERS - 1) as f64 / span
        } else {
            0.0
        };
        AltRow {
            at,
            cols,
            cells_per_w,
        }
    }

    /// The table's column powers `j·ΔP_e` \[W\] below `p_e_hi` \[W\]
    /// (from 0): where [`Alternator::p_g`] has its kinks at a fixed speed.
    pub fn columns_below(&self, p_e_hi: f64) -> impl Iterator<Item = f64> + '_ {
        (0..MAP_POWERS)
            .map(|j| j as f64 * self.d_p)
            .take_while(move |&p| p < p_e_hi)
    }

    /// Maximum electric output `P_e,max` \[W\] at engine speed `omega_engine`
    /// \[rad/s\]: linear in the table; 0 below cut-in. Speed handling as in
    /// [`Alternator::p_g`].
    pub fn p_e_max(&self, omega_engine: f64) -> f64 {
        self.p_e_max_at(&self.at_speed(omega_engine))
    }

    /// [`Alternator::p_e_max`] \[W\] at the speed of `a`.
    #[inline]
    pub fn p_e_max_at(&self, a: &AltAtSpeed) -> f64 {
        let (i, s) = (a.i, a.s);
        let (a, b) = (self.p_e_max[i], self.p_e_max[i + 1]);
        a + (b - a) * s
    }

    /// Efficiency `P_e/P_g` \[-\] at output `p_e` \[W\] and engine speed
    /// `omega_engine` \[rad/s\]; 0 for `p_e ≤ 0` (and NaN).
    pub fn efficiency(&self, p_e: f64, omega_engine: f64) -> f64 {
        if p_e > 0.0 {
            p_e / self.p_g(p_e, omega_engine)
        } else {
            0.0
        }
    }

    /// Quadratic approximation (6.17) `P_g ≈ γ2 P_e² + γ1 P_e + γ0` of the map
    /// at engine speed `omega_engine` \[rad/s\]: least squares over 41 evenly
    /// spaced points of `[0, p_e_max(ω)]`. Returns `[γ2, γ1, γ0]` in
    /// \[1/W, -, W\]. Where the alternator delivers nothing (below cut-in)
    /// the range is the single point 0 and the result is `[0, 0, P_g(0|ω)]`.
    /// No allocation.
    pub fn quadratic_fit(&self, omega_engine: f64) -> [f64; 3] {
        let p_max = self.p_e_max(omega_engine);
        let y0 = self.p_g(0.0, omega_engine);
        if p_max <= 0.0 {
            return [0.0, 0.0, y0];
        }
        // Fit in x = P_e/P_e,max ∈ [0, 1] (well conditioned), then rescale.
        let points = (0..FIT_POINTS).map(|n| {
            let x = n as f64 / (FIT_POINTS - 1) as f64;
            (x, self.p_g(x * p_max, omega_engine))
        });
        match crate::numeric::fit::quadratic(points) {
            Some([a, b, c]) => [a / (p_max * p_max), b / p_max, c],
            None => [0.0, 0.0, y0],
        }
    }

    /// Validates the parameters (the table is always built from valid ones).
    pub fn validate(&self) -> Result<(), String> {
        self.params.validate()
    }
}
