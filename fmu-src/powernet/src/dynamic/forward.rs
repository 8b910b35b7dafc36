//! What every forward plant gives the plant FMU that runs it
//! ([`ForwardPlant`]): construction from the vehicle, its engine map and
//! the dynamics' parameters ([`super::params`]), the step with the
//! setpoints held, the driver's demand for the coming step, the
//! measurements and the totals ([`Totals`]) in the terms of the
//! plants' common ledger (`powernet::ledger`, the FMUs' `ledger.*`).

use super::chassis::idx;
use super::nimh_bus::NimhBus;
use super::parallel_plant::ForwardParallel;
use super::params::{
    ConventionalDynamics, Dynamics, ParallelDynamics, PowerSplitDynamics, SeriesDynamics,
};
use super::plant::{ForwardConventional, ForwardStep};
use super::power_split_plant::ForwardPowerSplit;
use super::series_plant::ForwardSeries;
use crate::engine::EngineMap;
use crate::plant::Setpoints;
use crate::vehicle::Vehicle;

/// The state a forward plant is measured by at a communication point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measured {
    /// Speed \[m/s\].
    pub v: f64,
    /// Mean acceleration of the last step \[m/s²\].
    pub a: f64,
    /// The battery's state of energy \[-\].
    pub soe: f64,
    /// The battery's state of charge \[-\].
    pub soc: f64,
    /// Distance driven \[m\].
    pub distance: f64,
    /// Terminal voltage \[V\] at the end of the last battery step.
    pub u_b: f64,
    /// Current of the last battery step \[A\] (charging positive).
    pub i_b: f64,
}

/// A forward plant's totals since the start, booked as the plants'
/// common ledger books them (each term of `powernet::ledger::Ledger`,
/// plus the forward models' own losses).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Totals {
    /// Energy stored in the battery, `SOE·E_cap` \[J\].
    pub e_s: f64,
    /// Fuel burnt \[g\].
    pub m_fuel: f64,
    /// Steps with a setpoint held within a limit.
    pub clamp_count: u64,
    /// Fuel energy \[J\].
    pub e_fuel: f64,
    /// Engine work \[J\] (the series HEV's net of the set's kinetic energy
    /// lost at its stops).
    pub w_m: f64,
    /// Engine loss `E_fuel − W_m` \[J\].
    pub e_engine_loss: f64,
    /// Clutch slip \[J\].
    pub e_clutch_loss: f64,
    /// Electric machines' losses and what the bus dumped \[J\].
    pub e_machine_loss: f64,
    /// The battery's ohmic, polarisation and coulombic losses \[J\].
    pub e_battery_loss: f64,
    /// Chemical energy stored \[J\].
    pub de_s: f64,
    /// Loads supplied \[J\].
    pub e_loads: f64,
    /// Change of kinetic and spring energy \[J\].
    pub e_inertia: f64,
    /// Air drag \[J\].
    pub e_aero: f64,
    /// Rolling resistance \[J\].
    pub e_roll: f64,
    /// Climbing (potential energy) \[J\].
    pub e_slope: f64,
    /// Friction brakes \[J\].
    pub e_brake: f64,
    /// What the bus could not give beyond the loads \[J\].
    pub e_unmet: f64,
    /// Loads short \[J\].
    pub e_unmet_load: f64,
    /// The whole plant's balance relative to the fuel's energy \[-\].
    pub residual: f64,
    /// Gearbox and final-drive loss \[J\].
    pub e_gear_loss: f64,
    /// Drive-shaft damper loss \[J\].
    pub e_shaft_loss: f64,
    /// Tire slip \[J\].
    pub e_tire_loss: f64,
    /// Energy in the battery's polarisation capacitances \[J\].
    pub de_cap: f64,
}

/// The measurements of a plant whose fields and methods are named alike,
/// its battery's terminal values in `$b`.
macro_rules! measured {
    ($p:expr, $b:expr) => {
        Measured {
            v: $p.car.x[idx::V],
            a: $p.a,
            soe: $p.soe(),
            soc: $p.soc(),
            distance: $p.distance,
            u_b: $b.u_b,
            i_b: $b.i_b,
        }
    };
}

/// The gear a plant of one ratio reports: the cycle's `gear_ref` where it
/// gives one (as the quasi-static plant reports it), else 1 while the step
/// moves the car (speed `v` now, `v_ref_end` at its end \[m/s\]) and 0 at
/// rest.
fn one_ratio_gear(gear_ref: i32, v: f64, v_ref_end: f64) -> i32 {
    if gear_ref >= 0 {
        gear_ref
    } else {
        i32::from(v > 0.0 || v_ref_end > 0.0)
    }
}

/// The methods every plant implements alike: built by its dynamics'
/// `build`, stepped by its `step`, visited by its `visit_state`.
macro_rules! alike {
    ($dynamics:ident) => {
        type Params = $dynamics;

        fn build_with(
            vehicle: Vehicle,
            map: EngineMap,
            params: &$dynamics,
        ) -> Result<Self, String> {
            params.build(vehicle, map)
        }

        fn vehicle(&self) -> &Vehicle {
            &self.vehicle
        }

        fn advance(
            &mut self,
            h: f64,
            reference: &dyn Fn(f64) -> (f64, f64, i32),
            sp: &Setpoints,
        ) -> ForwardStep {
            self.step(h, reference, sp)
        }

        fn visit(&mut self, f: &mut dyn FnMut(&mut f64)) {
            self.visit_state(f);
        }
    };
}

/// The totals an HEV's bus books: the battery's losses and stored
/// energies, the loads, what the bus dumped (a machine loss, in
/// `e_machine_loss`) and its deficit (unmet); the rest 0.
fn bus_totals(bus: &NimhBus) -> Totals {
    let b = &bus.battery_ledger;
    Totals {
        e_machine_loss: bus.e_dumped,
        e_battery_loss: b.ohmic + b.polarisation + b.coulombic,
        de_s: b.de_chem,
        e_loads: bus.e_loads,
        e_unmet: bus.e_bus_deficit,
        e_unmet_load: bus.e_unmet_load,
        de_cap: b.de_cap,
        ..Totals::default()
    }
}

/// A forward plant behind the controllers' signals.
pub trait ForwardPlant: Clone + Send + Sized + 'static {
    /// The dynamics' parameters beyond the vehicle.
    type Params: Dynamics;

    /// The plant of `vehicle` at rest, its battery at `vehicle.soe_0`;
    /// `map` is its engine map; the dynamics' defaults.
    fn build(vehicle: Vehicle, map: EngineMap) -> Result<Self, String> {
        Self::build_with(vehicle, map, &Self::Params::default())
    }

    /// [`ForwardPlant::build`] with the dynamics `params`, refused (`Err`
    /// naming the parameter) where they make no physical sense.
    fn build_with(vehicle: Vehicle, map: EngineMap, params: &Self::Params) -> Result<Self, String>;

    /// The vehicle the plant was built for.
    fn vehicle(&self) -> &Vehicle;

    /// Whether `P_L_set` sets the loads.
    fn set_flexible_loads(&mut self, on: bool);

    /// Simulates `[t, t + h]` (`h` \[s\]) with the setpoints held;
    /// `reference(t)` gives `(v_ref, α, gear_ref)` \[m/s, rad, -\].
    fn advance(
        &mut self,
        h: f64,
        reference: &dyn Fn(f64) -> (f64, f64, i32),
        sp: &Setpoints,
    ) -> ForwardStep;

    /// The driver's demand for the coming step of `h` \[s\] with the
    /// reference `v_ref = (v_ref(t), v_ref(t + h))` \[m/s\] on slope
    /// `alpha` \[rad\]: `(P_d, ω_d,
    /// gear)` \[W, rad/s, -\]; `gear_ref` ≥ 0 is the cycle's gear, −1 lets
    /// the driver's rule choose (a plant of one ratio gives 1 while
    /// moving).
    fn driver_demand(
        &self,
        h: f64,
        v_ref: (f64, f64),
        alpha: f64,
        gear_ref: i32,
    ) -> (f64, f64, i32);

    /// Whether the engine runs on fuel.
    fn engine_running(&self) -> bool;

    /// The measurements now.
    fn measured(&self) -> Measured;

    /// The totals since the start.
    fn totals(&self) -> Totals;

    /// Visits every state in one order (what an FMU state saves).
    fn visit(&mut self, f: &mut dyn FnMut(&mut f64));
}

impl ForwardPlant for ForwardConventional {
    alike!(ConventionalDynamics);

    fn set_flexible_loads(&mut self, on: bool) {
        self.flexible_loads = on;
    }

    fn driver_demand(
        &self,
        h: f64,
        v_ref: (f64, f64),
        alpha: f64,
        gear_ref: i32,
    ) -> (f64, f64, i32) {
        self.demand(h, v_ref, alpha, gear_ref)
    }

    fn engine_running(&self) -> bool {
        true
    }

    fn measured(&self) -> Measured {
        measured!(self, self)
    }

    fn totals(&self) -> Totals {
        let l = self.ledger();
        let b = &self.battery_ledger;
        Totals {
            e_s: self.soe() * self.vehicle.battery.e_cap,
            m_fuel: l.m_fuel,
            clamp_count: self.clamp_count,
            e_fuel: l.e_fuel,
            w_m: l.w_e,
            e_engine_loss: l.e_fuel - l.w_e,
            e_clutch_loss: l.e_clutch,
            e_machine_loss: l.w_alt - l.e_alt_out + self.e_dumped,
            e_battery_loss: b.ohmic + b.polarisation + b.coulombic,
            de_s: b.de_chem,
            e_loads: self.e_loads,
            e_inertia: self.car.stored_energy() - l.e_stored_0,
            e_aero: l.e_aero,
            e_roll: l.e_roll,
            e_slope: l.e_slope,
            e_brake: l.e_brake,
            e_unmet: 0.0,
            e_unmet_load: self.e_unmet_load,
            residual: self.relative_residual(),
            e_gear_loss: l.e_gear,
            e_shaft_loss: l.e_shaft,
            e_tire_loss: l.e_tire,
            de_cap: b.de_cap,
        }
    }
}

impl ForwardPlant for ForwardSeries {
    alike!(SeriesDynamics);

    fn set_flexible_loads(&mut self, on: bool) {
        self.bus.flexible_loads = on;
    }

    fn driver_demand(
        &self,
        h: f64,
        v_ref: (f64, f64),
        alpha: f64,
        gear_ref: i32,
    ) -> (f64, f64, i32) {
        let (p_d, w_d) = self.demand(h, v_ref, alpha);
        (
            p_d,
            w_d,
            one_ratio_gear(gear_ref, self.car.x[idx::V], v_ref.1),
        )
    }

    fn engine_running(&self) -> bool {
        self.car.fired
    }

    fn measured(&self) -> Measured {
        measured!(self, self.bus)
    }

    /// The set's kinetic energy lost at its stops (engine friction) is the
    /// engine's loss; the generator's and MG2's losses and what the bus
    /// dumped are the machines'; what MG2 drew past the bus' bounds is
    /// unmet.
    fn totals(&self) -> Totals {
        let l = self.ledger();
        let bus = bus_totals(&self.bus);
        let w_m = l.w_e - l.e_set_stop;
        Totals {
            e_s: self.soe() * self.vehicle.battery.e_cap,
            m_fuel: l.m_fuel,
            clamp_count: self.clamp_count,
            e_fuel: l.e_fuel,
            w_m,
            e_engine_loss: l.e_fuel - w_m,
            e_clutch_loss: 0.0,
            e_machine_loss: l.e_gen_loss + l.e_mg2_loss + bus.e_machine_loss,
            e_inertia: self.car.stored_energy() - l.e_stored_0,
            e_aero: l.e_aero,
            e_roll: l.e_roll,
            e_slope: l.e_slope,
            e_brake: l.e_brake,
            residual: self.relative_residual(),
            e_gear_loss: 0.0,
            e_shaft_loss: l.e_shaft,
            e_tire_loss: l.e_tire,
            ..bus
        }
    }
}

impl ForwardPlant for ForwardPowerSplit {
    alike!(PowerSplitDynamics);

    fn set_flexible_loads(&mut self, on: bool) {
        self.bus.flexible_loads = on;
    }

    fn driver_demand(
        &self,
        h: f64,
        v_ref: (f64, f64),
        alpha: f64,
        gear_ref: i32,
    ) -> (f64, f64, i32) {
        let (p_d, w_d) = self.demand(h, v_ref, alpha);
        (
            p_d,
            w_d,
            one_ratio_gear(gear_ref, self.car.x[idx::V], v_ref.1),
        )
    }

    fn engine_running(&self) -> bool {
        self.car.fired
    }

    fn measured(&self) -> Measured {
        measured!(self, self.bus)
    }

    /// As the series plant's: the carrier's kinetic energy lost when it is
    /// locked at a stop is the engine's loss; MG1's and MG2's losses and
    /// what the bus dumped are the machines'; what MG2 drew past the bus'
    /// bounds is unmet.
    fn totals(&self) -> Totals {
        let l = self.ledger();
        let bus = bus_totals(&self.bus);
        let w_m = l.w_e - l.e_set_stop;
        Totals {
            e_s: self.soe() * self.vehicle.battery.e_cap,
            m_fuel: l.m_fuel,
            clamp_count: self.clamp_count,
            e_fuel: l.e_fuel,
            w_m,
            e_engine_loss: l.e_fuel - w_m,
            e_clutch_loss: 0.0,
            e_machine_loss: l.e_mg1_loss + l.e_mg2_loss + bus.e_machine_loss,
            e_inertia: self.car.stored_energy() - l.e_stored_0,
            e_aero: l.e_aero,
            e_roll: l.e_roll,
            e_slope: l.e_slope,
            e_brake: l.e_brake,
            residual: self.relative_residual(),
            e_gear_loss: 0.0,
            e_shaft_loss: l.e_shaft,
            e_tire_loss: l.e_tire,
            ..bus
        }
    }
}

impl ForwardPlant for ForwardParallel {
    alike!(ParallelDynamics);

    fn set_flexible_loads(&mut self, on: bool) {
        self.bus.flexible_loads = on;
    }

    fn driver_demand(
        &self,
        h: f64,
        v_ref: (f64, f64),
        alpha: f64,
        gear_ref: i32,
    ) -> (f64, f64, i32) {
        self.demand(h, v_ref, alpha, gear_ref)
    }

    fn engine_running(&self) -> bool {
        self.car.fired
    }

    fn measured(&self) -> Measured {
        measured!(self, self.bus)
    }

    /// The conventional crank's terms with the ISG's loss and what the bus
    /// dumped as the machines' loss; what the ISG drew past the bus'
    /// bounds is unmet.
    fn totals(&self) -> Totals {
        let l = self.ledger();
        let bus = bus_totals(&self.bus);
        Totals {
            e_s: self.soe() * self.vehicle.battery.e_cap,
            m_fuel: l.m_fuel,
            clamp_count: self.clamp_count,
            e_fuel: l.e_fuel,
            w_m: l.w_e,
            e_engine_loss: l.e_fuel - l.w_e,
            e_clutch_loss: l.e_clutch,
            e_machine_loss: l.e_isg_loss + bus.e_machine_loss,
            e_inertia: self.car.stored_energy() - l.e_stored_0,
            e_aero: l.e_aero,
            e_roll: l.e_roll,
            e_slope: l.e_slope,
            e_brake: l.e_brake,
            residual: self.relative_residual(),
            e_gear_loss: l.e_gear,
            e_shaft_loss: l.e_shaft,
            e_tire_loss: l.e_tire,
            ..bus
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cycle::{BuiltinCycle, Cycle};
    use crate::testing::data_dir;
    use crate::vehicle::VehicleClass;

    /// Where the engine's work went, less the engine's work \[J\]: the
    /// common ledger's balance over the totals.
    fn balance(t: &Totals) -> f64 {
        t.e_clutch_loss
            + t.e_gear_loss
            + t.e_shaft_loss
            + t.e_tire_loss
            + t.e_machine_loss
            + t.e_battery_loss
            + t.de_s
            + t.de_cap
            + t.e_loads
            + t.e_inertia
            + t.e_aero
            + t.e_roll
            + t.e_slope
            + t.e_brake
            - t.e_unmet
            - t.w_m
    }

    /// 300 s of the NEDC with the setpoints of `sp(t)`; the totals.
    fn run<P: ForwardPlant>(class: VehicleClass, sp: impl Fn(f64) -> Setpoints) -> Totals {
        let data = data_dir();
        let v = Vehicle::builtin(class, &data).unwrap();
        let map = EngineMap::saturn_1_9(&data)
            .unwrap()
            .scaled_to_power(v.engine.p_max);
        let c = Cycle::builtin(BuiltinCycle::Nedc, &data.join("cycles")).unwrap();
        let mut p = P::build(v, map).unwrap();
        p.set_flexible_loads(true);
        let reference = |t: f64| {
            let s = c.sample(t);
            (s.v, s.alpha, -1)
        };
        for k in 0..300 {
            p.advance(1.0, &reference, &sp(k as f64));
        }
        p.totals()
    }

    #[test]
    fn each_plants_totals_close_as_the_common_ledger() {
        let conventional = run::<ForwardConventional>(VehicleClass::Conventional, |t| Setpoints {
            engine_on: true,
            p_em1: 600.0 + 400.0 * (0.05 * t).sin(),
            p_em2: 0.0,
            p_l: 500.0 + 300.0 * (0.03 * t).sin(),
        });
        let series = run::<ForwardSeries>(VehicleClass::SeriesHev, |t| Setpoints {
            engine_on: (t / 60.0).floor() as i64 % 2 == 1,
            p_em1: 20_000.0,
            p_em2: 30_000.0,
            p_l: 500.0,
        });
        let power_split = run::<ForwardPowerSplit>(VehicleClass::PowerSplitHev, |t| Setpoints {
            engine_on: (t / 60.0).floor() as i64 % 2 == 1,
            p_em1: -5_000.0,
            p_em2: 0.0,
            p_l: 500.0,
        });
        let parallel = run::<ForwardParallel>(VehicleClass::ParallelHev, |t| Setpoints {
            engine_on: (t / 60.0).floor() as i64 % 2 == 1,
            p_em1: 2_000.0,
            p_em2: 0.0,
            p_l: 500.0,
        });
        for (name, t) in [
            ("conventional", conventional),
            ("series", series),
            ("power split", power_split),
            ("parallel", parallel),
        ] {
            let r = balance(&t);
            eprintln!(
                "{name}: balance {r:.3e} J of {:.3e} J of fuel, residual {:.1e}",
                t.e_fuel, t.residual
            );
            assert!(r.abs() < 1e-9 * t.e_fuel, "{name}: {r} J");
            assert!((t.e_engine_loss - (t.e_fuel - t.w_m)).abs() <= 1e-9 * t.e_fuel);
            assert!(t.m_fuel > 0.0 && t.e_loads > 0.0 && t.e_machine_loss > 0.0);
        }
    }
}
