//! The `ParallelHevDynamicPlant` FMU (thesis 2.2 and 2.1.3, Table 4.1: the
//! parallel HEV on the forward drive train, the ISG on the crank, with its
//! NiMH pack).

use crate::dynamic_plant::{DynamicPlantFmu, DynamicPlantVehicle};
use crate::md::parallel_hev_dynamic_plant::Vars;
use powernet::dynamic::parallel_plant::ForwardParallel;
use powernet::dynamic::params::ParallelDynamics;
use powernet::vehicle::Vehicle;

/// The FMU's model type.
pub type ParallelHevDynamicPlant = DynamicPlantFmu<ForwardParallel, Vars>;

impl DynamicPlantVehicle for Vars {
    type Plant = ForwardParallel;

    fn vehicle(&self) -> Result<Vehicle, String> {
        crate::vehicles::parallel(self, self.SOE_0)
    }

    fn dynamics(&self) -> ParallelDynamics {
        crate::dynamics::parallel(self)
    }
}
