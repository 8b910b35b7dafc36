pub mod power_split;
