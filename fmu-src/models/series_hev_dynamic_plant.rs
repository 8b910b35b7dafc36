//! The `SeriesHevDynamicPlant` FMU (thesis 2.2 and 3.1.1, Table 4.1: the
//! series HEV on the forward drive train with its NiMH pack).

use crate::dynamic_plant::{DynamicPlantFmu, DynamicPlantVehicle};
use crate::md::series_hev_dynamic_plant::Vars;
use powernet::dynamic::params::SeriesDynamics;
use powernet::dynamic::series_plant::ForwardSeries;
use powernet::vehicle::Vehicle;

/// The FMU's model type.
pub type SeriesHevDynamicPlant = DynamicPlantFmu<ForwardSeries, Vars>;

impl DynamicPlantVehicle for Vars {
    type Plant = ForwardSeries;

    fn vehicle(&self) -> Result<Vehicle, String> {
        crate::vehicles::series(self, self.SOE_0)
    }

    fn dynamics(&self) -> SeriesDynamics {
        crate::dynamics::series(self)
    }
}
