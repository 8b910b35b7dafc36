//! The `ConventionalPlant` FMU (thesis ch. 6, a Mondeo-like car).

use crate::md::conventional_plant::Vars;
use crate::plant::plant_fmu;
use crate::plant_params::vehicle_from_vars;
use powernet::machine::{Alternator, AlternatorParams};
use powernet::vehicle::VehicleClass;

fn alternator(v: &Vars) -> Result<Alternator, String> {
    Alternator::new(AlternatorParams {
        voltage: v.alt_voltage,
        pulley_ratio: v.alt_pulley_ratio,
        i_rated: v.alt_i_rated,
        omega_rated: v.alt_omega_rated,
        omega_cut_in: v.alt_omega_cut_in,
        omega_knee: v.alt_omega_knee,
        omega_max: v.alt_omega_max,
        t_friction: v.alt_t_friction,
        k_windage: v.alt_k_windage,
        k_hysteresis: v.alt_k_hysteresis,
        k_eddy: v.alt_k_eddy,
        r_stator: v.alt_r_stator,
        v_rectifier: v.alt_v_rectifier,
        i_field_min: v.alt_i_field_min,
        i_field_max: v.alt_i_field_max,
    })
}

plant_fmu!(ConventionalPlant, Vars, |v: &Vars| Ok(
    vehicle_from_vars!(v, VehicleClass::Conventional,
    name: "Conventional vehicle (thesis ch. 6, Mondeo-like)", g_r: vec![v.g_r1, v.g_r2, v.g_r3, v.g_r4, v.g_r5],
    machine1: None, machine2: None, generator: None,
    alternator: Some(alternator(v)?), planetary: None)
));
