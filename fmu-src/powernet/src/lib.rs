//! Physics and strategies of power-net energy management: cycles, components,
//! topologies.
//!
//! All quantities are SI inside (s, m, m/s, m/s², rad); conversions from
//! other units happen where data enter.

pub mod cycle;
