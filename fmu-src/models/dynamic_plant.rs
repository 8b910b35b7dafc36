//! The dynamic plant FMUs (`<Class>DynamicPlant`, thesis 2.2): the forward
//! plants of [`powernet::dynamic`] behind the same signals as the
//! quasi-static plants (the contract `PlantSignals`), so that every
//! controller FMU runs on them unchanged, plus `DynamicPlantSignals`. The
//! FMU is generic over its plant ([`ForwardPlant`]); each model file picks
//! the plant and builds its vehicle and the dynamics' parameters
//! (`crate::dynamics`), which `fmi2ExitInitializationMode` checks.
//!
//! * At a communication point `t` the measurements are the car's state
//!   (`v`; `a` the mean acceleration of the last step) and the driver's
//!   demand for the coming step `[t, t + h]` (`P_d`, `w_d`, in the gear the
//!   cycle asks for at `t`); `h` is the last step size, as for the
//!   quasi-static plants.
//! * `fmi2DoStep(t, h)` lets the driver follow the cycle over `[t, t + h]`
//!   with the setpoints held (`powernet::dynamic::plant`); a step longer
//!   than [`MAX_STEP`] is discarded.
//! * In `external` mode the reference rises from `v_ext` by `a_ext` over
//!   the step (never below 0), at slope `alpha_ext`, in gear `gear_ext`.
//! * Where the cycle prescribes no gears, the conventional plant's driver
//!   shifts by the quasi-static plants' rule ([`powernet::plant::shift`])
//!   with its own hold time and torque reserve (`powernet::dynamic::driver`);
//!   `gear` is then the gear the driver is in or shifting to. The series
//!   HEV has one ratio: `gear` is the cycle's, else 1 while moving.

use crate::contract::{DynamicPlantSignals, PlantSignals};
use crate::cycle_source::PlayedCycle;
use crate::plant::{inputs, Inputs};
use crate::typed::Typed;
use fmi2_export::{Context, ModelError, StateError, StateReader, StateWriter};
use powernet::cycle::Cycle;
use powernet::dynamic::forward::ForwardPlant;
use powernet::dynamic::params::Dynamics;
use powernet::engine::EngineMap;
use powernet::vehicle::Vehicle;
use powernet::Clampf;

/// Clamp events logged one by one before only counts are.
const LOGGED_EVENTS: u32 = 5;

/// The longest communication step the plant takes \[s\]: it integrates on
/// 10 ms sub-steps, and a longer step is refused with `fmi2Discard` (try a
/// smaller one) instead of running for minutes.
pub const MAX_STEP: f64 = 600.0;

/// What every dynamic plant FMU keeps besides its variables: its plant
/// `P`, the cycle it plays and its counters.
#[derive(Clone)]
pub struct DynamicCore<P> {
    plant: Option<P>,
    cycle: PlayedCycle,
    /// Length of the coming step as the measurements assume it \[s\].
    h_next: f64,
    clamp_events: u32,
}

impl<P> Default for DynamicCore<P> {
    fn default() -> Self {
        DynamicCore {
            plant: None,
            cycle: PlayedCycle::default(),
            h_next: 0.0,
            clamp_events: 0,
        }
    }
}

/// A dynamic plant FMU over its forward plant `P` and its generated `Vars`.
pub type DynamicPlantFmu<P, V> = Typed<DynamicCore<P>, V>;

/// What a dynamic plant FMU's model file provides: its plant, its vehicle
/// and the dynamics' parameters.
pub trait DynamicPlantVehicle: PlantSignals + DynamicPlantSignals {
    /// The forward plant the FMU runs.
    type Plant: ForwardPlant;

    /// The vehicle the parameters describe.
    fn vehicle(&self) -> Result<Vehicle, String>;

    /// The dynamics' parameters the FMU's parameters give (unchecked).
    fn dynamics(&self) -> <Self::Plant as ForwardPlant>::Params;
}

/// The reference `(v_ref, α, gear_ref)` at time `t` \[s\] of a step that
/// starts at `t0`; `gear_ref` is −1 where neither the cycle nor the inputs
/// give the gear (the driver shifts by the rule).
fn reference(cycle: Option<&Cycle>, inputs: &Inputs, t0: f64, t: f64) -> (f64, f64, i32) {
    let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
    let external = |t: f64| (finite(inputs.v_ext) + finite(inputs.a_ext) * (t - t0)).max(0.0);
    let (v, alpha, gear) = match cycle {
        Some(c) => {
            let s = c.sample(t);
            let gear = if c.has_gear_schedule() { s.gear } else { -1 };
            (s.v, s.alpha, gear)
        }
        None => {
            let gear = if inputs.external_gear {
                inputs.gear_ext
            } else {
                -1
            };
            (external(t), finite(inputs.alpha_ext), gear)
        }
    };
    (v, alpha, gear)
}

impl<P: ForwardPlant> DynamicCore<P> {
    fn initialize(
        &mut self,
        vehicle: Vehicle,
        dynamics: &P::Params,
        inputs: &Inputs,
        cycle_file: &str,
        h: f64,
        ctx: &Context,
    ) -> Result<(), ModelError> {
        let nonsense =
            |e: String| ModelError::error(format!("parameters make no physical sense: {e}"));
        vehicle.validate().map_err(nonsense)?;
        dynamics.validate().map_err(nonsense)?;
        let data = ctx.resources.ok_or_else(|| {
            ModelError::error("the engine map is read from the FMU's resources folder, but the host gave no fmuResourceLocation")
        })?;
        let map = EngineMap::saturn_1_9(data)
            .map_err(|e| ModelError::error(e.to_string()))?
            .try_scaled_to_power(vehicle.engine.p_max)
            .map_err(|e| ModelError::error(e.to_string()))?;
        let mut plant = P::build_with(vehicle, map, dynamics).map_err(ModelError::error)?;
        plant.set_flexible_loads(inputs.flexible_loads);
        self.plant = Some(plant);
        self.cycle
            .select(inputs.cycle, inputs.cycle_choice, cycle_file, ctx)?;
        self.h_next = h;
        self.clamp_events = 0;
        self.cycle.warned_end = false;
        Ok(())
    }

    fn write_measurements(&self, v: &mut impl DynamicPlantVehicle, t: f64) {
        let Some(p) = &self.plant else { return };
        let inputs = inputs(v);
        let cycle = self.cycle.get().map(|c| c.as_ref());
        let (v_ref, alpha, gear_ref) = reference(cycle, &inputs, t, t);
        let (v_end, _, _) = reference(cycle, &inputs, t, t + self.h_next);
        let (p_d, w_d, gear) = p.driver_demand(self.h_next, (v_ref, v_end), alpha, gear_ref);
        let m = p.measured();
        let speed = m.v;
        let loads = &p.vehicle().loads;
        v.set_v(speed);
        v.set_a(m.a);
        v.set_alpha(alpha);
        v.set_P_d(p_d);
        v.set_w_d(w_d);
        v.set_gear(gear);
        v.set_P_L(
            if inputs.flexible_loads && inputs.setpoints.p_l.is_finite() {
                inputs.setpoints.p_l.clampf(loads.p_l_min, loads.p_l_max)
            } else {
                loads.p_l
            },
        );
        v.set_SOE(m.soe);
        v.set_distance(m.distance);
        v.set_v_ref(v_ref);
        v.set_v_error(speed - v_ref);
        v.set_SOC(m.soc);
    }

    fn write_totals(&self, v: &mut impl DynamicPlantVehicle) {
        let Some(p) = &self.plant else { return };
        let l = p.totals();
        let m = p.measured();
        v.set_E_s(l.e_s);
        v.set_m_fuel(l.m_fuel);
        v.set_clamp_count(i32::try_from(l.clamp_count).unwrap_or(i32::MAX));
        v.set_ledger_E_fuel(l.e_fuel);
        v.set_ledger_W_m(l.w_m);
        v.set_ledger_E_engine_loss(l.e_engine_loss);
        v.set_ledger_E_clutch_loss(l.e_clutch_loss);
        v.set_ledger_E_machine_loss(l.e_machine_loss);
        v.set_ledger_E_battery_loss(l.e_battery_loss);
        v.set_ledger_dE_s(l.de_s);
        v.set_ledger_E_loads(l.e_loads);
        v.set_ledger_E_inertia(l.e_inertia);
        v.set_ledger_E_aero(l.e_aero);
        v.set_ledger_E_roll(l.e_roll);
        v.set_ledger_E_slope(l.e_slope);
        v.set_ledger_E_brake(l.e_brake);
        v.set_ledger_E_unmet(l.e_unmet);
        v.set_ledger_E_unmet_load(l.e_unmet_load);
        v.set_ledger_residual(l.residual);
        v.set_ledger_E_gear_loss(l.e_gear_loss);
        v.set_ledger_E_shaft_loss(l.e_shaft_loss);
        v.set_ledger_E_tire_loss(l.e_tire_loss);
        v.set_ledger_dE_cap(l.de_cap);
        v.set_U_b(m.u_b);
        v.set_I_b(m.i_b);
    }

    fn step(
        &mut self,
        v: &mut impl DynamicPlantVehicle,
        t: f64,
        h: f64,
        ctx: &mut Context,
    ) -> Result<(), ModelError> {
        let inputs = inputs(v);
        if h > MAX_STEP {
            return Err(ModelError::Discard(format!(
                "a step of {h} s is longer than the dynamic plant takes ({MAX_STEP} s): take smaller ones"
            )));
        }
        let Some(p) = self.plant.as_mut() else {
            return Err(ModelError::error("the plant is not initialized"));
        };
        self.h_next = h;
        self.cycle.warn_past_end(t + h, ctx);
        let cycle = self.cycle.get().map(|c| c.as_ref());
        let reference = |tt: f64| reference(cycle, &inputs, t, tt);
        let r = p.advance(h, &reference, &inputs.setpoints);
        if r.clamped {
            self.clamp_events += 1;
            if self.clamp_events <= LOGGED_EVENTS || self.clamp_events.is_power_of_two() {
                let sp = &inputs.setpoints;
                ctx.warn(&format!(
                    "step [{t}, {}] s: a setpoint was held within its limits (engine_on = {}; P_em1 = {} W, applied {:.1} W; P_em2 = {} W, applied {:.1} W; P_L_set = {} W); {} step(s) with clamping so far",
                    t + h,
                    sp.engine_on,
                    sp.p_em1,
                    r.p_g,
                    sp.p_em2,
                    r.p_em2,
                    sp.p_l,
                    self.clamp_events
                ));
            }
        }
        v.set_fuel_rate(r.fuel_rate);
        v.set_engine_running(p.engine_running());
        v.set_P_m(r.p_m);
        v.set_tau_m(r.tau_m);
        v.set_w_m(r.omega_m);
        v.set_P_em1_act(r.p_g);
        v.set_P_em2_act(r.p_em2);
        v.set_P_e1(r.p_e);
        v.set_P_e2(r.p_e2);
        v.set_P_b(r.p_b);
        v.set_P_s(r.p_s);
        v.set_P_brake(r.p_brake);
        v.set_P_unmet(r.p_unmet);
        Ok(())
    }
}

impl<P: ForwardPlant, V: DynamicPlantVehicle<Plant = P>> fmi2_export::Model
    for DynamicPlantFmu<P, V>
{
    type Vars = V;

    fn instantiate(_: &fmi2_export::InstantiateArgs, _: &mut V) -> Result<Self, String> {
        Ok(Self::default())
    }

    fn exit_initialization(&mut self, v: &mut V, ctx: &mut Context) -> Result<(), ModelError> {
        let vehicle = v
            .vehicle()
            .map_err(|e| ModelError::error(format!("parameters make no physical sense: {e}")))?;
        let h = V::model_info().default_step_size.unwrap_or(1.0);
        self.core
            .initialize(vehicle, &v.dynamics(), &inputs(v), v.cycle_file(), h, ctx)?;
        self.core.write_measurements(v, ctx.time);
        self.core.write_totals(v);
        Ok(())
    }

    fn update_outputs(&mut self, v: &mut V, ctx: &mut Context) -> Result<(), ModelError> {
        self.core.write_measurements(v, ctx.time);
        Ok(())
    }

    fn do_step(&mut self, v: &mut V, ctx: &mut Context, h: f64) -> Result<(), ModelError> {
        let t = ctx.time;
        self.core.step(v, t, h, ctx)?;
        self.core.write_measurements(v, t + h);
        self.core.write_totals(v);
        Ok(())
    }

    fn write_state(&self, w: &mut StateWriter) {
        let c = &self.core;
        w.bool(c.plant.is_some());
        if let Some(p) = &c.plant {
            let mut values = Vec::new();
            p.clone().visit(&mut |x| values.push(*x));
            w.f64s(&values);
        }
        w.f64(c.h_next);
        w.u32(c.clamp_events);
        w.bool(c.cycle.warned_end);
    }

    fn read_state(
        &mut self,
        r: &mut StateReader,
        v: &V,
        ctx: &mut Context,
    ) -> Result<(), StateError> {
        let c = &mut self.core;
        if r.bool()? {
            let values = r.f64s()?;
            let vehicle = v.vehicle().map_err(StateError)?;
            c.initialize(vehicle, &v.dynamics(), &inputs(v), v.cycle_file(), 1.0, ctx)?;
            let Some(p) = c.plant.as_mut() else {
                return Err(StateError("the plant could not be rebuilt".into()));
            };
            let mut count = 0;
            p.clone().visit(&mut |_| count += 1);
            if values.len() != count {
                return Err(StateError(format!(
                    "a dynamic plant state has {count} values, this one {}",
                    values.len()
                )));
            }
            let mut it = values.into_iter();
            p.visit(&mut |x| *x = it.next().unwrap_or(0.0));
        } else {
            c.plant = None;
        }
        c.h_next = r.f64()?;
        c.clamp_events = r.u32()?;
        c.cycle.warned_end = r.bool()?;
        Ok(())
    }
}
