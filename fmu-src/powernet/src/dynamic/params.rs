//! The dynamics' parameters of each forward plant together (the parameters
//! beyond its [`Vehicle`]: inertias, compliances, time constants, the tire,
//! the driver; `docs/dynamic.md`), their checks, and the plant built from
//! them. A dynamic plant FMU reads them from its parameters
//! (`fmu-src/models/dynamics.rs`) and builds its plant with
//! [`super::forward::ForwardPlant::build_with`].
//!
//! Each check names a parameter as the FMUs name it (`chassis.J_w`,
//! `tire.B`, `driver.k_p`, …: a group and the symbol of `docs/dynamic.md`),
//! so that the error an FMU logs names the variable to fix. The bounds are
//! physical (an inertia, a time constant or a stiffness is positive, an
//! efficiency within (0, 1], a share within its axle's range) with a
//! generous top that keeps out what no vehicle has (±inf, 1e300); the
//! quasi-static limit's stiff drive train (`limit_tests.rs`) is within them.

use super::chassis::ChassisParams;
use super::conventional::PowertrainParams;
use super::driver::DriverParams;
use super::parallel::IsgParams;
use super::parallel_plant::ForwardParallel;
use super::plant::ForwardConventional;
use super::power_split::PowerSplitParams;
use super::power_split_plant::ForwardPowerSplit;
use super::series::SeriesParams;
use super::series_plant::ForwardSeries;
use super::tire::Tire;
use crate::engine::EngineMap;
use crate::vehicle::Vehicle;
use std::fmt::Debug;

/// The dynamics' parameters of a forward plant, checked before it is built.
pub trait Dynamics: Clone + Copy + Debug + Default + PartialEq + Send + 'static {
    /// `Err` names the first parameter that makes no physical sense, its
    /// value and the range it must be in.
    fn validate(&self) -> Result<(), String>;
}

/// Shortest time constant \[s\] of a torque response: a tenth of the
/// drive train's 10 ms sub-step (`super::plant::H_SUB`), below which the
/// response is instantaneous at any step the plant takes.
const T_MIN: f64 = 1e-3;

/// `x` within `[lo, hi]`, finite.
fn within(name: &str, unit: &str, x: f64, lo: f64, hi: f64) -> Result<(), String> {
    if x.is_finite() && (lo..=hi).contains(&x) {
        Ok(())
    } else {
        Err(format!("{name} = {x}{unit} is outside [{lo}, {hi}]"))
    }
}

/// `x` within `(0, hi]`, finite.
fn positive(name: &str, unit: &str, x: f64, hi: f64) -> Result<(), String> {
    if x.is_finite() && x > 0.0 && x <= hi {
        Ok(())
    } else {
        Err(format!("{name} = {x}{unit} is outside (0, {hi}]"))
    }
}

/// An inertia \[kg·m²\] in `(0, 100]`.
fn inertia(name: &str, x: f64) -> Result<(), String> {
    positive(name, " kg·m²", x, 100.0)
}

/// A time constant \[s\] in `[T_MIN, 10]`.
fn time_constant(name: &str, x: f64) -> Result<(), String> {
    within(name, " s", x, T_MIN, 10.0)
}

/// A torque limit \[N·m\] in `(0, 10⁴]`.
fn torque(name: &str, x: f64) -> Result<(), String> {
    positive(name, " N·m", x, 1e4)
}

impl Tire {
    /// The magic formula's factors and the transient slip's parameters:
    /// `E ≤ 1` keeps `μ(κ)` rising up to its peak (Pacejka, *Tire and
    /// Vehicle Dynamics*, 4.3.2), `C ≤ 3` keeps one peak.
    pub fn validate(&self) -> Result<(), String> {
        positive("tire.B", "", self.b, 100.0)?;
        positive("tire.C", "", self.c, 3.0)?;
        positive("tire.D", "", self.d, 3.0)?;
        within("tire.E", "", self.e, 0.0, 1.0)?;
        positive("tire.sigma", " m", self.sigma, 5.0)?;
        within("tire.d_0", " N·s/m", self.d_0, 0.0, 1e5)?;
        positive("tire.v_0", " m/s", self.v_0, 10.0)
    }
}

impl ChassisParams {
    /// Inertias, the drive shafts' spring and damper, the axles' shares.
    pub fn validate(&self) -> Result<(), String> {
        inertia("chassis.J_w", self.j_w)?;
        inertia("chassis.J_r", self.j_r)?;
        inertia("chassis.J_t", self.j_t)?;
        positive("chassis.k_s", " N·m/rad", self.k_s, 1e7)?;
        within("chassis.d_s", " N·m·s/rad", self.d_s, 0.0, 1e4)?;
        within("chassis.x_f", "", self.x_f, 0.1, 0.9)?;
        within("chassis.b_f", "", self.b_f, 0.0, 1.0)?;
        positive("chassis.omega_eps", " rad/s", self.omega_eps, 10.0)?;
        self.tire.validate()
    }
}

impl DriverParams {
    /// Gains and times of the driver's modes.
    pub fn validate(&self) -> Result<(), String> {
        positive("driver.T_p", " s", self.t_preview, 10.0)?;
        positive("driver.k_p", " 1/s", self.k_p, 100.0)?;
        within("driver.k_i", " 1/s²", self.k_i, 0.0, 100.0)?;
        positive("driver.k_launch", "", self.k_launch, 10.0)?;
        positive("driver.t_launch", " s", self.t_launch, 10.0)?;
        positive("driver.t_shift", " s", self.t_shift, 5.0)?;
        positive("driver.t_engage", " s", self.t_engage, 5.0)?;
        within("driver.t_hold", " s", self.t_hold, 0.0, 60.0)?;
        within("driver.k_reserve", "", self.k_reserve, 1.0, 5.0)?;
        positive("driver.v_stop", " m/s", self.v_stop, 5.0)
    }
}

impl PowertrainParams {
    /// The crank's inertias, the engine's response, the clutch, the
    /// gearbox's and final drive's efficiencies and spin loss.
    pub fn validate(&self) -> Result<(), String> {
        inertia("engine.J_e", self.j_e)?;
        inertia("gearbox.J_g", self.j_g)?;
        positive("clutch.omega_c", " rad/s", self.omega_c, 100.0)?;
        time_constant("engine.T_e", self.t_e)?;
        for (k, &eta) in self.eta_g.iter().enumerate() {
            positive(&format!("gearbox.eta_g{}", k + 1), "", eta, 1.0)?;
        }
        positive("gearbox.eta_fd", "", self.eta_fd, 1.0)?;
        within("gearbox.c_spin", " N·m·s/rad", self.c_spin, 0.0, 10.0)?;
        torque("clutch.tau_max", self.tau_c_max)?;
        within("engine.isc_kp", " N·m·s/rad", self.isc_kp, 0.0, 1e3)?;
        within("engine.isc_ki", " N·m/rad", self.isc_ki, 0.0, 1e3)?;
        within("clutch.launch_factor", "", self.launch_factor, 1.0, 3.0)?;
        positive("clutch.omega_lock", " rad/s", self.omega_lock, 100.0)
    }
}

impl IsgParams {
    /// The ISG's rotor, torque response and limit; the engine's firing speed.
    pub fn validate(&self) -> Result<(), String> {
        inertia("isg.J", self.j_isg)?;
        time_constant("isg.T", self.t_isg)?;
        torque("isg.tau_max", self.tau_isg_max)?;
        positive("engine.k_fire", "", self.k_fire, 1.0)
    }
}

impl SeriesParams {
    /// The set's and MG2's inertias, responses and limits, the set's loop.
    pub fn validate(&self) -> Result<(), String> {
        inertia("engine.J_e", self.j_e)?;
        inertia("gen.J", self.j_gen)?;
        inertia("mg2.J", self.j_m)?;
        time_constant("engine.T_e", self.t_e)?;
        time_constant("mg2.T", self.t_m)?;
        torque("mg2.tau_max", self.tau_m_max)?;
        torque("gen.tau_max", self.tau_gen_max)?;
        positive("genset.omega_n", " rad/s", self.omega_n, 1e3)?;
        positive("genset.alpha_ref", " rad/s²", self.alpha_ref, 1e5)?;
        torque("genset.tau_crank", self.tau_crank)?;
        positive("engine.k_fire", "", self.k_fire, 1.0)?;
        positive("genset.omega_stop", " rad/s", self.omega_stop, 100.0)
    }
}

impl PowerSplitParams {
    /// The planetary set's inertias, the machines' responses and limits,
    /// the engine-speed loop.
    pub fn validate(&self) -> Result<(), String> {
        inertia("pg.J_c", self.j_c)?;
        inertia("mg1.J", self.j_1)?;
        inertia("mg2.J", self.j_2)?;
        time_constant("engine.T_e", self.t_e)?;
        time_constant("mg1.T", self.t_1)?;
        time_constant("mg2.T", self.t_2)?;
        torque("mg1.tau_max", self.tau_1_max)?;
        torque("mg2.tau_max", self.tau_2_max)?;
        positive("engine.omega_n", " rad/s", self.omega_n, 1e3)?;
        positive("engine.alpha_ref", " rad/s²", self.alpha_ref, 1e5)?;
        positive("engine.k_fire", "", self.k_fire, 1.0)?;
        positive("engine.omega_stop", " rad/s", self.omega_stop, 100.0)
    }
}

/// The conventional vehicle's dynamics ([`ForwardConventional`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ConventionalDynamics {
    pub chassis: ChassisParams,
    pub powertrain: PowertrainParams,
    pub driver: DriverParams,
}

/// The series HEV's dynamics ([`ForwardSeries`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SeriesDynamics {
    pub chassis: ChassisParams,
    pub series: SeriesParams,
    pub driver: DriverParams,
}

/// The parallel HEV's dynamics ([`ForwardParallel`]): the conventional
/// drive train's and the ISG's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ParallelDynamics {
    pub chassis: ChassisParams,
    pub powertrain: PowertrainParams,
    pub isg: IsgParams,
    pub driver: DriverParams,
}

/// The series/parallel HEV's dynamics ([`ForwardPowerSplit`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PowerSplitDynamics {
    pub chassis: ChassisParams,
    pub power_split: PowerSplitParams,
    pub driver: DriverParams,
}

impl Dynamics for ConventionalDynamics {
    fn validate(&self) -> Result<(), String> {
        self.chassis.validate()?;
        self.powertrain.validate()?;
        self.driver.validate()
    }
}

impl Dynamics for SeriesDynamics {
    fn validate(&self) -> Result<(), String> {
        self.chassis.validate()?;
        self.series.validate()?;
        self.driver.validate()
    }
}

impl Dynamics for ParallelDynamics {
    fn validate(&self) -> Result<(), String> {
        self.chassis.validate()?;
        self.powertrain.validate()?;
        self.isg.validate()?;
        self.driver.validate()
    }
}

impl Dynamics for PowerSplitDynamics {
    fn validate(&self) -> Result<(), String> {
        self.chassis.validate()?;
        self.power_split.validate()?;
        self.driver.validate()
    }
}

impl ConventionalDynamics {
    /// The plant of `vehicle` with these dynamics, checked first.
    pub fn build(&self, vehicle: Vehicle, map: EngineMap) -> Result<ForwardConventional, String> {
        self.validate()?;
        ForwardConventional::with_dynamics(vehicle, map, self.chassis, self.powertrain, self.driver)
    }
}

impl SeriesDynamics {
    /// The plant of `vehicle` with these dynamics, checked first.
    pub fn build(&self, vehicle: Vehicle, map: EngineMap) -> Result<ForwardSeries, String> {
        self.validate()?;
        ForwardSeries::with_params(vehicle, map, self.chassis, self.series, self.driver)
    }
}

impl ParallelDynamics {
    /// The plant of `vehicle` with these dynamics, checked first.
    pub fn build(&self, vehicle: Vehicle, map: EngineMap) -> Result<ForwardParallel, String> {
        self.validate()?;
        ForwardParallel::with_params(
            vehicle,
            map,
            self.chassis,
            self.powertrain,
            self.isg,
            self.driver,
        )
    }
}

impl PowerSplitDynamics {
    /// The plant of `vehicle` with these dynamics, checked first.
    pub fn build(&self, vehicle: Vehicle, map: EngineMap) -> Result<ForwardPowerSplit, String> {
        self.validate()?;
        ForwardPowerSplit::with_params(vehicle, map, self.chassis, self.power_split, self.driver)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_make_physical_sense() {
        ConventionalDynamics::default().validate().unwrap();
        SeriesDynamics::default().validate().unwrap();
        ParallelDynamics::default().validate().unwrap();
        PowerSplitDynamics::default().validate().unwrap();
    }

    #[test]
    fn a_bad_value_is_named_with_its_range() {
        let mut c = ConventionalDynamics::default();
        c.chassis.j_w = -1.0;
        let e = c.validate().unwrap_err();
        assert!(
            e.contains("chassis.J_w = -1 kg·m²") && e.contains("(0, 100]"),
            "{e}"
        );
        let mut c = ConventionalDynamics::default();
        c.powertrain.eta_g[2] = 1.2;
        assert!(c
            .validate()
            .unwrap_err()
            .starts_with("gearbox.eta_g3 = 1.2"));
        let mut c = ConventionalDynamics::default();
        c.chassis.tire.b = f64::NAN;
        assert!(c.validate().unwrap_err().starts_with("tire.B = NaN"));
        let mut s = SeriesDynamics::default();
        s.series.t_m = 0.0;
        assert!(s.validate().unwrap_err().starts_with("mg2.T = 0 s"));
        let mut p = ParallelDynamics::default();
        p.isg.tau_isg_max = f64::INFINITY;
        assert!(p.validate().unwrap_err().starts_with("isg.tau_max = inf"));
        let mut p = PowerSplitDynamics::default();
        p.driver.k_p = 0.0;
        assert!(p.validate().unwrap_err().starts_with("driver.k_p = 0"));
        let mut p = PowerSplitDynamics::default();
        p.power_split.j_c = 1e300;
        assert!(p.validate().unwrap_err().starts_with("pg.J_c = "));
    }

    #[test]
    fn a_bad_value_keeps_the_plant_from_being_built() {
        use crate::testing::data_dir;
        use crate::vehicle::VehicleClass;
        let data = data_dir();
        let v = Vehicle::builtin(VehicleClass::SeriesHev, &data).unwrap();
        let map = EngineMap::saturn_1_9(&data)
            .unwrap()
            .scaled_to_power(v.engine.p_max);
        let mut s = SeriesDynamics::default();
        assert!(s.build(v.clone(), map.clone()).is_ok());
        s.chassis.k_s = -5.0;
        let e = s.build(v, map).unwrap_err();
        assert!(e.starts_with("chassis.k_s = -5 N·m/rad"), "{e}");
    }
}
