//! The `ParallelHevPlant` FMU (thesis 3.2.1, Table 4.1).

use crate::md::parallel_hev_plant::Vars;
use crate::plant::plant_fmu;
use crate::plant_params::{machine_from_vars, vehicle_from_vars};
use powernet::vehicle::VehicleClass;

plant_fmu!(ParallelHevPlant, parallel_hev_plant, |v: &Vars| Ok(
    vehicle_from_vars!(v, VehicleClass::ParallelHev,
    name: "Parallel HEV (thesis Table 4.1)", g_r: vec![v.g_r1, v.g_r2, v.g_r3, v.g_r4, v.g_r5],
    machine1: machine_from_vars!(v, eta_mm1, eta_gm1, P_em1_min, P_em1_max),
    machine2: None, generator: None, alternator: None, planetary: None, soe_0: v.SOE_0)
));
