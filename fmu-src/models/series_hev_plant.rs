//! The `SeriesHevPlant` FMU (thesis 3.1.1, Table 4.1).

use crate::md::series_hev_plant::Vars;
use crate::plant::plant_fmu;
use crate::plant_params::{machine_from_vars, vehicle_from_vars};
use powernet::vehicle::VehicleClass;

plant_fmu!(SeriesHevPlant, series_hev_plant, |v: &Vars| Ok(
    vehicle_from_vars!(v, VehicleClass::SeriesHev,
    name: "Series HEV (thesis Table 4.1)", g_r: vec![1.0],
    machine1: None,
    machine2: machine_from_vars!(v, eta_mm2, eta_gm2, P_em2_min, P_em2_max),
    generator: Some(powernet::machine::Generator { eta_g: v.eta_g, p_max: v.P_g_max }),
    alternator: None, planetary: None, soe_0: v.SOE_0)
));
