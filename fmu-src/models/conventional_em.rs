//! The `ConventionalEm` FMU (thesis ch. 6: baseline and PSM).

use crate::controller::controller_fmu;
use crate::md::conventional_em::Vars;
use crate::plant_params::{alternator_from_vars, vehicle_from_vars};
use powernet::vehicle::VehicleClass;

controller_fmu!(ConventionalEm, conventional_em, |v: &Vars| Ok(
    vehicle_from_vars!(v, VehicleClass::Conventional,
    name: "Conventional vehicle (thesis ch. 6, Mondeo-like)", g_r: vec![v.g_r1, v.g_r2, v.g_r3, v.g_r4, v.g_r5],
    machine1: None, machine2: None, generator: None,
    alternator: Some(alternator_from_vars!(v)?), planetary: None,
    soe_0: 0.5 * (v.SOE_min + v.SOE_max))
));
