//! The conventional powertrain's parameters, its ledger and the helpers
//! that visit flags and counters of an FMU state, shared by the crank's
//! drive trains ([`super::conventional`], [`super::series`],
//! [`super::parallel`]).

/// Fuel cut-off: without fuel the engine's combustion torque is gone
/// within a combustion cycle, so its torque state `tau_e` \[N·m\] drops at
/// once to the command `tau_cmd` (the drag, or a crank's) where it lies
/// above it. The torque response `T_e` is the fuelled engine's; left to
/// decay, the engine would do positive work on no fuel.
pub fn cut_fuel(tau_e: &mut f64, tau_cmd: f64) {
    if *tau_e > tau_cmd {
        *tau_e = tau_cmd;
    }
}

/// The conventional powertrain's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowertrainParams {
    /// Crankshaft and flywheel inertia `J_e` \[kg·m²\].
    pub j_e: f64,
    /// Clutch disc and gearbox input shaft `J_g` \[kg·m²\].
    pub j_g: f64,
    /// Slip speed over which the clutch's friction sign is smoothed `ω_c` \[rad/s\].
    pub omega_c: f64,
    /// Time constant of the engine torque `T_e` \[s\].
    pub t_e: f64,
    /// Efficiency of each gear `η_g` \[-\].
    pub eta_g: [f64; 5],
    /// Efficiency of the final drive `η_fd` \[-\].
    pub eta_fd: f64,
    /// Spin loss of gearbox and final drive at the shaft's input `c_spin` \[N·m·s/rad\].
    pub c_spin: f64,
    /// Clutch torque capacity `τ_c,max` \[N·m\].
    pub tau_c_max: f64,
    /// Idle-speed control, proportional gain \[N·m·s/rad\].
    pub isc_kp: f64,
    /// Idle-speed control, integral gain \[N·m/rad\].
    pub isc_ki: f64,
    /// Launch speed against idle \[-\].
    pub launch_factor: f64,
    /// Slip speed below which the clutch locks \[rad/s\].
    pub omega_lock: f64,
}

impl Default for PowertrainParams {
    /// `J_e = 0.1 kg·m²` (ADVISOR's `fc_inertia` of its SI engines), `J_g =
    /// 0.02 kg·m²`, the clutch's sign smoothed over 2 rad/s, `T_e =
    /// 0.1 s` (manifold filling of an SI engine), gear efficiencies 0.95 …
    /// 0.98 with the direct fourth gear best and a 0.97 final drive, spin
    /// loss 0.02 N·m·s/rad (about 400 W at 130 km/h), a clutch for 1.5 times
    /// the engine's torque, an idle-speed PI for a 0.2 s response and the
    /// launch at 1.3 times idle: our choices where the thesis cites
    /// manufacturer data it does not give (2.2.1).
    fn default() -> Self {
        PowertrainParams {
            j_e: 0.1,
            j_g: 0.02,
            omega_c: 2.0,
            t_e: 0.1,
            eta_g: [0.95, 0.96, 0.97, 0.98, 0.97],
            eta_fd: 0.97,
            c_spin: 0.02,
            tau_c_max: 300.0,
            isc_kp: 2.0,
            isc_ki: 5.0,
            launch_factor: 1.3,
            omega_lock: 2.0,
        }
    }
}

/// Energies since the start \[J\]: every flow of the forward model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DynLedger {
    /// Fuel energy `H_f·m_f`.
    pub e_fuel: f64,
    /// Fuel mass \[g\].
    pub m_fuel: f64,
    /// Engine work `∫τ_e·ω_e`.
    pub w_e: f64,
    /// Mechanical work into the accessories (alternator) `∫τ_alt·ω_e`.
    pub w_alt: f64,
    /// The alternator's electric output `∫P_e`.
    pub e_alt_out: f64,
    /// The ISG's mechanical input `∫τ_isg·ω_e` (generator-positive; 0
    /// without one).
    pub w_isg: f64,
    /// The ISG's electric output `∫P_e,isg` (2.9).
    pub e_isg_out: f64,
    /// The ISG's loss `∫|P_em − P_e|`.
    pub e_isg_loss: f64,
    /// Clutch slip loss `∫τ_c·(ω_e − i·ω_t)`, with the locking steps.
    pub e_clutch: f64,
    /// Gearbox and final-drive loss.
    pub e_gear: f64,
    /// Drive-shaft damper loss.
    pub e_shaft: f64,
    /// Tire slip `∫F_x·(w_r·ω_w − v)`.
    pub e_tire: f64,
    /// Rolling resistance.
    pub e_roll: f64,
    /// Friction brakes, with the hold brake's stops.
    pub e_brake: f64,
    /// Air drag.
    pub e_aero: f64,
    /// Climbing (potential energy).
    pub e_slope: f64,
    /// Kinetic and spring energy at the start.
    pub e_stored_0: f64,
}

impl DynLedger {
    /// Visits every field in one order.
    pub fn visit(&mut self, f: &mut dyn FnMut(&mut f64)) {
        for x in [
            &mut self.e_fuel,
            &mut self.m_fuel,
            &mut self.w_e,
            &mut self.w_alt,
            &mut self.e_alt_out,
            &mut self.w_isg,
            &mut self.e_isg_out,
            &mut self.e_isg_loss,
            &mut self.e_clutch,
            &mut self.e_gear,
            &mut self.e_shaft,
            &mut self.e_tire,
            &mut self.e_roll,
            &mut self.e_brake,
            &mut self.e_aero,
            &mut self.e_slope,
            &mut self.e_stored_0,
        ] {
            f(x);
        }
    }
}

/// Visits a flag as 0 or 1.
pub(crate) fn visit_bool(b: &mut bool, f: &mut dyn FnMut(&mut f64)) {
    let mut x = f64::from(u8::from(*b));
    f(&mut x);
    *b = x != 0.0;
}

/// Visits an integer as a float (exact for |n| < 2⁵³).
pub(crate) fn visit_i32(n: &mut i32, f: &mut dyn FnMut(&mut f64)) {
    let mut x = f64::from(*n);
    f(&mut x);
    *n = if x.is_finite() { x as i32 } else { 0 };
}
