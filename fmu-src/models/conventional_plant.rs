//! The `ConventionalPlant` FMU (thesis ch. 6, a Mondeo-like car).

use crate::md::conventional_plant::Vars;
use crate::plant::plant_fmu;
use crate::plant_params::{alternator_from_vars, vehicle_from_vars};
use powernet::vehicle::VehicleClass;

plant_fmu!(ConventionalPlant, conventional_plant, |v: &Vars| Ok(
    vehicle_from_vars!(v, VehicleClass::Conventional,
    name: "Conventional vehicle (thesis ch. 6, Mondeo-like)", g_r: vec![v.g_r1, v.g_r2, v.g_r3, v.g_r4, v.g_r5],
    machine1: None, machine2: None, generator: None,
    alternator: Some(alternator_from_vars!(v)?), planetary: None, soe_0: v.SOE_0)
));
