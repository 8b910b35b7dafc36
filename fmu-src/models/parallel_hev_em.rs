//! The `ParallelHevEm` FMU (thesis 3.2.3).

use crate::controller::controller_fmu;
use crate::md::parallel_hev_em::Vars;
use crate::plant_params::{machine_from_vars, vehicle_from_vars};
use powernet::vehicle::VehicleClass;

controller_fmu!(ParallelHevEm, parallel_hev_em, |v: &Vars| Ok(
    vehicle_from_vars!(v, VehicleClass::ParallelHev,
    name: "Parallel HEV (thesis Table 4.1)", g_r: vec![v.g_r1, v.g_r2, v.g_r3, v.g_r4, v.g_r5],
    machine1: machine_from_vars!(v, eta_mm1, eta_gm1, P_em1_min, P_em1_max),
    machine2: None, generator: None, alternator: None, planetary: None,
    soe_0: 0.5 * (v.SOE_min + v.SOE_max))
));
