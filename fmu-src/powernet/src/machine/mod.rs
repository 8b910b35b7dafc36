//! Electric machines: the HEV motor/generator (2.7)–(2.10) here, the S-HEV
//! generator (3.5) in `generator.rs` ([`Generator`]) and the belt-driven
//! alternator of the conventional vehicle (6.2), (6.17) in `alternator.rs`.
//!
//! Sign convention (thesis 2.1.3): a machine in generator mode has positive
//! mechanical power `P_em` (taken from the shaft) and positive electric power
//! `P_e` (delivered to the power net); in motor mode both are negative. All
//! powers in W, speeds in rad/s. NaN arguments count as 0 (no power / no
//! speed) everywhere in this module; no function panics.

mod alternator;
mod generator;

pub use alternator::{AltAtSpeed, AltRow, Alternator, AlternatorParams};
pub use generator::Generator;

use crate::numeric::nan0;

/// `Err` naming `field` unless `x` is finite and in `(0, 1]`.
fn check_efficiency(what: &str, field: &str, x: f64) -> Result<(), String> {
    if x.is_finite() && x > 0.0 && x <= 1.0 {
        Ok(())
    } else {
        Err(format!("{what}: {field} = {x} must be in (0, 1]"))
    }
}

/// `Err` naming `field` unless `x` is finite and `≥ lo` (or `> lo` when
/// `strict`).
fn check_at_least(what: &str, field: &str, x: f64, lo: f64, strict: bool) -> Result<(), String> {
    let ok = x.is_finite() && if strict { x > lo } else { x >= lo };
    if ok {
        Ok(())
    } else {
        let op = if strict { ">" } else { ">=" };
        Err(format!(
            "{what}: {field} = {x} must be finite and {op} {lo}"
        ))
    }
}

/// Motor/generator of an HEV with constant efficiencies, (2.7)–(2.10): the
/// losses of the machine and its power converter lumped into one average
/// efficiency per direction; power limits on the mechanical side.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElectricMachine {
    /// Motor-mode efficiency `η_mm = P_em/P_e` \[-\], (2.7), in (0, 1].
    pub eta_mm: f64,
    /// Generator-mode efficiency `η_gm = P_e/P_em` \[-\], (2.8), in (0, 1].
    pub eta_gm: f64,
    /// Lower mechanical power limit `P_em,min` \[W\], (2.10), ≤ 0 (motoring).
    pub p_em_min: f64,
    /// Upper mechanical power limit `P_em,max` \[W\], (2.10), ≥ 0 (generating).
    pub p_em_max: f64,
}

impl ElectricMachine {
    /// A machine whose limits are given on the electric side, as the thesis
    /// sizes its machines (4.1.2): `P_em,max = P_e,max/η_gm`,
    /// `P_em,min = η_mm·P_e,min` \[W\]. E.g. the P-HEV's ISG, ±5 kW electric
    /// at η = 0.8: −4000 ≤ P_em ≤ 6250 W.
    #[cfg(test)]
    pub fn from_electric_limits(eta_mm: f64, eta_gm: f64, p_e_min: f64, p_e_max: f64) -> Self {
        ElectricMachine {
            eta_mm,
            eta_gm,
            p_em_min: eta_mm * p_e_min,
            p_em_max: p_e_max / eta_gm,
        }
    }

    /// Mechanical power `P_em = max(η_mm P_e, P_e/η_gm)` \[W\] for electric
    /// power `p_e` \[W\], (2.9). Not limited (see [`ElectricMachine::clamp`]).
    /// NaN counts as 0.
    pub fn p_em_of_p_e(&self, p_e: f64) -> f64 {
        let p_e = nan0(p_e);
        (self.eta_mm * p_e).max(p_e / self.eta_gm)
    }

    /// Electric power `P_e = min(P_em/η_mm, η_gm P_em)` \[W\] for mechanical
    /// power `p_em` \[W\]: the inverse of (2.9). NaN counts as 0.
    pub fn p_e_of_p_em(&self, p_em: f64) -> f64 {
        let p_em = nan0(p_em);
        (p_em / self.eta_mm).min(self.eta_gm * p_em)
    }

    /// What the machine recovers in braking for the powertrain's share
    /// `p_pt` \[W\] of the demand: `−p_pt`, at most `P_em,max`; 0 in traction
    /// (and for NaN).
    pub fn regen_of(&self, p_pt: f64) -> f64 {
        if p_pt < 0.0 {
            (-p_pt).min(self.p_em_max)
        } else {
            0.0
        }
    }

    /// `p_em` \[W\] limited to `[P_em,min, P_em,max]`, (2.10); NaN gives 0.
    pub fn clamp(&self, p_em: f64) -> f64 {
        nan0(p_em).max(self.p_em_min).min(self.p_em_max)
    }

    /// Power lost in the machine `|P_em − P_e|` \[W\] at mechanical power
    /// `p_em` \[W\], ≥ 0 for valid efficiencies. NaN counts as 0.
    pub fn loss(&self, p_em: f64) -> f64 {
        let p_em = nan0(p_em);
        (p_em - self.p_e_of_p_em(p_em)).abs()
    }

    /// Checks `η_mm`, `η_gm` ∈ (0, 1] and finite limits with
    /// `p_em_min ≤ 0 ≤ p_em_max`; the message names the field.
    pub fn validate(&self) -> Result<(), String> {
        const WHAT: &str = "electric machine";
        check_efficiency(WHAT, "eta_mm", self.eta_mm)?;
        check_efficiency(WHAT, "eta_gm", self.eta_gm)?;
        if !(self.p_em_min.is_finite() && self.p_em_min <= 0.0) {
            return Err(format!(
                "{WHAT}: p_em_min = {} must be finite and <= 0",
                self.p_em_min
            ));
        }
        check_at_least(WHAT, "p_em_max", self.p_em_max, 0.0, false)
    }
}

#[cfg(test)]
mod tests;
