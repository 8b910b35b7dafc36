//! Parameters shared by every plant and controller FMU, from its generated
//! `Vars` to a [`powernet::vehicle::Vehicle`]: the same field names in every
//! model description (a controller's control model has the plant's
//! parameters and defaults).

/// Builds a `Vehicle` of `$class` from the shared parameters of `$v` and
/// the class's components.
macro_rules! vehicle_from_vars {
    ($v:expr, $class:expr, name: $name:expr, g_r: $g_r:expr,
     machine1: $m1:expr, machine2: $m2:expr, generator: $gen:expr,
     alternator: $alt:expr, planetary: $pg:expr, soe_0: $soe_0:expr) => {{
        let v = $v;
        ::powernet::vehicle::Vehicle {
            name: $name.into(),
            class: $class,
            drivetrain: ::powernet::drivetrain::DriveTrain {
                m: v.m,
                a_d: v.A_d,
                c_d: v.C_d,
                c_r: v.C_r,
                rho: v.rho,
                g: v.g,
                w_r: v.w_r,
                f_r: v.f_r,
                g_r: $g_r,
            },
            engine: ::powernet::vehicle::EngineSpec {
                map: "saturn_1_9".into(),
                p_max: v.P_m_max,
            },
            machine1: $m1,
            machine2: $m2,
            generator: $gen,
            alternator: $alt,
            planetary: $pg,
            battery: ::powernet::battery::Battery {
                e_cap: v.E_cap,
                eta_plus: v.eta_plus,
                eta_minus: v.eta_minus,
                beta: v.beta,
                p_b_min: v.P_b_min,
                p_b_max: v.P_b_max,
                soe_min: v.SOE_min,
                soe_max: v.SOE_max,
            },
            loads: ::powernet::vehicle::Loads {
                p_l: v.P_L_base,
                p_l_min: v.P_L_min,
                p_l_max: v.P_L_max,
            },
            regen_fraction: v.regen_fraction,
            soe_0: $soe_0,
        }
    }};
}
pub(crate) use vehicle_from_vars;

/// An electric machine from the parameters with suffix `$k` (1 or 2).
macro_rules! machine_from_vars {
    ($v:expr, $eta_mm:ident, $eta_gm:ident, $min:ident, $max:ident) => {
        Some(::powernet::machine::ElectricMachine {
            eta_mm: $v.$eta_mm,
            eta_gm: $v.$eta_gm,
            p_em_min: $v.$min,
            p_em_max: $v.$max,
        })
    };
}
pub(crate) use machine_from_vars;

/// The alternator the `alt_*` parameters describe.
macro_rules! alternator_from_vars {
    ($v:expr) => {{
        let v = $v;
        ::powernet::machine::Alternator::new(::powernet::machine::AlternatorParams {
            voltage: v.alt_voltage,
            pulley_ratio: v.alt_pulley_ratio,
            i_rated: v.alt_i_rated,
            omega_rated: v.alt_omega_rated,
            omega_cut_in: v.alt_omega_cut_in,
            omega_knee: v.alt_omega_knee,
            omega_max: v.alt_omega_max,
            t_friction: v.alt_t_friction,
            k_windage: v.alt_k_windage,
            k_hysteresis: v.alt_k_hysteresis,
            k_eddy: v.alt_k_eddy,
            r_stator: v.alt_r_stator,
            v_rectifier: v.alt_v_rectifier,
            i_field_min: v.alt_i_field_min,
            i_field_max: v.alt_i_field_max,
        })
    }};
}
pub(crate) use alternator_from_vars;
