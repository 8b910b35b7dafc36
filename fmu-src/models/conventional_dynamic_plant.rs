//! The `ConventionalDynamicPlant` FMU (thesis 2.2, a Mondeo-like car on
//! the forward drive train with the VRLA battery).

use crate::dynamic_plant::{DynamicPlantFmu, DynamicPlantVehicle};
use crate::md::conventional_dynamic_plant::Vars;
use powernet::dynamic::params::ConventionalDynamics;
use powernet::dynamic::plant::ForwardConventional;
use powernet::vehicle::Vehicle;

/// The FMU's model type.
pub type ConventionalDynamicPlant = DynamicPlantFmu<ForwardConventional, Vars>;

impl DynamicPlantVehicle for Vars {
    type Plant = ForwardConventional;

    fn vehicle(&self) -> Result<Vehicle, String> {
        crate::vehicles::conventional(self, self.SOE_0)
    }

    fn dynamics(&self) -> ConventionalDynamics {
        crate::dynamics::conventional(self)
    }
}
