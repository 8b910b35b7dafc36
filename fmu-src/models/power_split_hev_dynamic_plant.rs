//! The `PowerSplitHevDynamicPlant` FMU (thesis 2.2 and 3.3.3, Table 4.1:
//! the series/parallel HEV on the forward drive train with its planetary
//! set's inertias and its NiMH pack).

use crate::dynamic_plant::{DynamicPlantFmu, DynamicPlantVehicle};
use crate::md::power_split_hev_dynamic_plant::Vars;
use powernet::dynamic::params::PowerSplitDynamics;
use powernet::dynamic::power_split_plant::ForwardPowerSplit;
use powernet::vehicle::Vehicle;

/// The FMU's model type.
pub type PowerSplitHevDynamicPlant = DynamicPlantFmu<ForwardPowerSplit, Vars>;

impl DynamicPlantVehicle for Vars {
    type Plant = ForwardPowerSplit;

    fn vehicle(&self) -> Result<Vehicle, String> {
        crate::vehicles::power_split(self, self.SOE_0)
    }

    fn dynamics(&self) -> PowerSplitDynamics {
        crate::dynamics::power_split(self)
    }
}
