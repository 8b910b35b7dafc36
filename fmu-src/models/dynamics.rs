//! The dynamics' parameters of each dynamic plant FMU
//! ([`powernet::dynamic::params`]) from its parameters: the shared ones
//! from the contract groups (`DynamicsParams`, `EngineInertiaParams`,
//! `GearboxDynamicsParams`), the class's own from its `Vars`. What an FMU
//! does not expose keeps its Rust default, so the FMU's defaults are the
//! forward plants' (tests/plant_defaults.rs checks both ways).

use crate::contract::{DynamicsParams, EngineInertiaParams, GearboxDynamicsParams};
use crate::md::{
    parallel_hev_dynamic_plant, power_split_hev_dynamic_plant, series_hev_dynamic_plant,
};
use powernet::dynamic::chassis::ChassisParams;
use powernet::dynamic::driver::DriverParams;
use powernet::dynamic::parallel::IsgParams;
use powernet::dynamic::params::{
    ConventionalDynamics, ParallelDynamics, PowerSplitDynamics, SeriesDynamics,
};
use powernet::dynamic::power_split::PowerSplitParams;
use powernet::dynamic::powertrain::PowertrainParams;
use powernet::dynamic::series::SeriesParams;
use powernet::dynamic::tire::Tire;

/// Chassis, drive shafts and tire.
fn chassis(v: &impl DynamicsParams) -> ChassisParams {
    let d = ChassisParams::default();
    ChassisParams {
        j_w: v.chassis_J_w(),
        j_r: v.chassis_J_r(),
        k_s: v.chassis_k_s(),
        d_s: v.chassis_d_s(),
        x_f: v.chassis_x_f(),
        tire: Tire {
            b: v.tire_B(),
            c: v.tire_C(),
            d: v.tire_D(),
            e: v.tire_E(),
            sigma: v.tire_sigma(),
            ..d.tire
        },
        ..d
    }
}

/// The driver's feed-forward and gains.
fn driver(v: &impl DynamicsParams) -> DriverParams {
    DriverParams {
        t_preview: v.driver_T_p(),
        k_p: v.driver_k_p(),
        k_i: v.driver_k_i(),
        ..DriverParams::default()
    }
}

/// The driver of a gearbox: its gains and its shifts.
fn shifting_driver(v: &(impl DynamicsParams + GearboxDynamicsParams)) -> DriverParams {
    DriverParams {
        t_shift: v.driver_t_shift(),
        t_hold: v.driver_t_hold(),
        k_reserve: v.driver_k_reserve(),
        ..driver(v)
    }
}

/// Engine, clutch, gearbox and final drive on the crank.
fn powertrain(
    v: &(impl DynamicsParams + EngineInertiaParams + GearboxDynamicsParams),
) -> PowertrainParams {
    PowertrainParams {
        j_e: v.engine_J_e(),
        j_g: v.gearbox_J_g(),
        t_e: v.engine_T_e(),
        eta_g: [
            v.gearbox_eta_g1(),
            v.gearbox_eta_g2(),
            v.gearbox_eta_g3(),
            v.gearbox_eta_g4(),
            v.gearbox_eta_g5(),
        ],
        eta_fd: v.gearbox_eta_fd(),
        c_spin: v.gearbox_c_spin(),
        tau_c_max: v.clutch_tau_max(),
        ..PowertrainParams::default()
    }
}

/// The conventional vehicle's dynamics.
pub fn conventional(
    v: &(impl DynamicsParams + EngineInertiaParams + GearboxDynamicsParams),
) -> ConventionalDynamics {
    ConventionalDynamics {
        chassis: chassis(v),
        powertrain: powertrain(v),
        driver: shifting_driver(v),
    }
}

/// The parallel HEV's dynamics: the conventional drive train's and the ISG's.
pub fn parallel(v: &parallel_hev_dynamic_plant::Vars) -> ParallelDynamics {
    ParallelDynamics {
        chassis: chassis(v),
        powertrain: powertrain(v),
        isg: IsgParams {
            j_isg: v.isg_J,
            t_isg: v.isg_T,
            tau_isg_max: v.isg_tau_max,
            k_fire: v.engine_k_fire,
        },
        driver: shifting_driver(v),
    }
}

/// The series HEV's dynamics.
pub fn series(v: &series_hev_dynamic_plant::Vars) -> SeriesDynamics {
    SeriesDynamics {
        chassis: chassis(v),
        series: SeriesParams {
            j_e: v.engine_J_e(),
            j_gen: v.gen_J,
            j_m: v.mg2_J,
            t_e: v.engine_T_e(),
            t_m: v.mg2_T,
            tau_m_max: v.mg2_tau_max,
            tau_gen_max: v.gen_tau_max,
            omega_n: v.genset_omega_n,
            tau_crank: v.genset_tau_crank,
            k_fire: v.engine_k_fire,
            ..SeriesParams::default()
        },
        driver: driver(v),
    }
}

/// The series/parallel HEV's dynamics.
pub fn power_split(v: &power_split_hev_dynamic_plant::Vars) -> PowerSplitDynamics {
    PowerSplitDynamics {
        chassis: chassis(v),
        power_split: PowerSplitParams {
            j_c: v.pg_J_c,
            j_1: v.mg1_J,
            j_2: v.mg2_J,
            t_e: v.engine_T_e(),
            t_1: v.mg1_T,
            t_2: v.mg2_T,
            tau_1_max: v.mg1_tau_max,
            tau_2_max: v.mg2_tau_max,
            omega_n: v.engine_omega_n,
            k_fire: v.engine_k_fire,
            ..PowerSplitParams::default()
        },
        driver: driver(v),
    }
}
