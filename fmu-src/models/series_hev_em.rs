//! The `SeriesHevEm` FMU (thesis 3.1.5–3.1.6).

use crate::controller::controller_fmu;
use crate::md::series_hev_em::Vars;
use crate::plant_params::{machine_from_vars, vehicle_from_vars};
use powernet::vehicle::VehicleClass;

controller_fmu!(SeriesHevEm, series_hev_em, |v: &Vars| Ok(
    vehicle_from_vars!(v, VehicleClass::SeriesHev,
    name: "Series HEV (thesis Table 4.1)", g_r: vec![1.0],
    machine1: None,
    machine2: machine_from_vars!(v, eta_mm2, eta_gm2, P_em2_min, P_em2_max),
    generator: Some(powernet::machine::Generator { eta_g: v.eta_g, p_max: v.P_g_max }),
    alternator: None, planetary: None, soe_0: 0.5 * (v.SOE_min + v.SOE_max))
));
