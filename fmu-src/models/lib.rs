//! The product's FMU models, bound to the FMI 2.0 export layer
//! (`fmi2_export`) through the variable tables that `build.rs` generates
//! from `modelDescription/*.xml` (module [`md`]). One binary serves every
//! model; `fmi2Instantiate` picks the model by GUID, and the packager ships
//! the binary in each FMU under the FMU's model identifier.

pub mod controller;
pub mod conventional_dynamic_plant;
pub mod conventional_em;
pub mod conventional_plant;
pub mod cycle_source;
pub mod drive_cycle;
pub mod dynamic_plant;
mod dynamics;
pub mod parallel_hev_dynamic_plant;
pub mod parallel_hev_em;
pub mod parallel_hev_plant;
pub mod plant;
pub mod power_split_hev_dynamic_plant;
pub mod power_split_hev_em;
pub mod power_split_hev_plant;
pub mod series_hev_dynamic_plant;
pub mod series_hev_em;
pub mod series_hev_plant;
pub mod typed;
mod vehicles;

include!(concat!(env!("OUT_DIR"), "/fmus.rs"));
