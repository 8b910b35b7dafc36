//! The forward (dynamic) plants of thesis 2.2 and their components: models
//! with continuous states that a plant integrates inside its FMI step, next
//! to the quasi-static ones of 2.1. A driver follows the cycle by working
//! pedals, clutch and gear lever; the drive train is the differential
//! equations (2.16)–(2.18) with a stick–slip clutch, a compliant shaft and
//! tire slip, solved on fixed sub-steps by the implicit midpoint rule, which
//! keeps every inertia's and spring's energy in the ledger exactly.
//! `docs/dynamic.md` gives the models, their parameters and sources.
//!
//! * [`battery`]: impedance batteries, the HEVs' NiMH pack as an equivalent
//!   circuit and the conventional vehicle's 12 V VRLA battery after Buller
//!   et al. (2.2.2, Fig. 2.8);
//! * [`tire`]: the magic formula on a transient slip (2.17);
//! * [`chassis`]: drive shaft, wheels, chassis (2.16), (2.18), shared by
//!   every class;
//! * [`driver`]: the driver with its modes (2.2.1);
//! * [`conventional`]: engine, clutch, gearbox and final drive;
//! * [`plant`]: the conventional vehicle behind the controllers' signals,
//!   with its alternator, loads and VRLA battery;
//! * [`powertrain`]: the crank's drive train's parameters and ledger;
//! * [`parallel`]: the parallel HEV's ISG on the crank;
//! * [`parallel_plant`]: the parallel HEV behind the controllers' signals,
//!   with its NiMH pack and loads;
//! * [`series`]: the series HEV's engine–generator set and MG2;
//! * [`series_plant`]: the series HEV behind the controllers' signals, with
//!   its NiMH pack and loads;
//! * [`forward`]: what every forward plant gives the plant FMU that runs
//!   it, [`forward::ForwardPlant`];
//! * [`power_split`]: the series/parallel HEV's planetary set with the
//!   engine, MG1 and MG2;
//! * [`power_split_plant`]: the series/parallel HEV behind the controllers'
//!   signals, with its NiMH pack and loads;
//! * [`params`]: each forward plant's dynamics' parameters together, their
//!   checks, and the plant built from them;
//! * [`nimh_bus`]: the HEVs' bus with the NiMH pack, shared by the series,
//!   parallel and series/parallel plants;
//! * [`midpoint`]: the integration scheme.

pub mod battery;
pub mod chassis;
pub mod conventional;
pub mod driver;
pub mod forward;
pub mod midpoint;
pub mod nimh_bus;
pub mod parallel;
pub mod parallel_plant;
pub mod params;
pub mod plant;
pub mod power_split;
pub mod power_split_plant;
pub mod powertrain;
pub mod series;
pub mod series_plant;
pub mod tire;

#[cfg(test)]
mod limit_tests;
#[cfg(test)]
mod parallel_tests;
#[cfg(test)]
mod power_split_tests;
#[cfg(test)]
mod series_tests;
#[cfg(test)]
mod tests;
