//! The `PowerSplitHevEm` FMU (thesis 3.3.4).

use crate::controller::controller_fmu;
use crate::md::power_split_hev_em::Vars;
use crate::plant_params::{machine_from_vars, vehicle_from_vars};
use powernet::vehicle::VehicleClass;

controller_fmu!(PowerSplitHevEm, power_split_hev_em, |v: &Vars| Ok(
    vehicle_from_vars!(v, VehicleClass::PowerSplitHev,
    name: "Series/parallel HEV (thesis Table 4.1)", g_r: vec![1.0],
    machine1: machine_from_vars!(v, eta_mm1, eta_gm1, P_em1_min, P_em1_max),
    machine2: machine_from_vars!(v, eta_mm2, eta_gm2, P_em2_min, P_em2_max),
    generator: None, alternator: None,
    planetary: Some(powernet::planetary::Planetary { z: v.Z }),
    soe_0: 0.5 * (v.SOE_min + v.SOE_max))
));
