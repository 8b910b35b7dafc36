//! The driver of the forward plants (thesis 2.2.1): a PI controller on the
//! speed error plus a feed-forward from the cycle's coming speed, with the
//! modes stop, launch, shift and drive, each with its own gains. The driver
//! asks for a force at the wheels and works the clutch and the gear lever;
//! the class's local control layer turns the force into component commands.
//!
//! ```text
//! F_ff  = m_eq·(v_ref(t + T_p) − v_ref(t))/T_p + F_res(v_ref(t + T_p), α)   feed-forward
//! F_req = F_ff + K_P·e + K_I·∫e dt,  e = v_ref(t) − v                       PI (mode gains)
//! ```
//!
//! `F_res` is the road load of (2.5) without the inertia term, `m_eq` the
//! vehicle's mass plus the rotating parts' equivalent mass. The thesis
//! drives its CarSim driver by feedback alone and names feed-forward as the
//! more realistic choice (2.2.1); this driver has both.

/// What the driver does in a mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriverMode {
    /// Standing: brake held, clutch open, neutral.
    Stop,
    /// Pulling away: the clutch is let in over `t_launch`.
    Launch,
    /// Changing gear: clutch open, no propulsion, for `t_shift`.
    Shift,
    /// Clutch closed, the PI on the speed error.
    Drive,
}

/// The driver's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriverParams {
    /// Preview time of the feed-forward `T_p` \[s\].
    pub t_preview: f64,
    /// Proportional gain in drive, per kg of `m_eq` \[1/s\]: `K_P = k_p·m_eq`.
    pub k_p: f64,
    /// Integral gain in drive, per kg of `m_eq` \[1/s²\].
    pub k_i: f64,
    /// Gain factor of launch and shift against drive \[-\].
    pub k_launch: f64,
    /// Time to let the clutch in at launch \[s\].
    pub t_launch: f64,
    /// Torque interruption of a gear shift \[s\].
    pub t_shift: f64,
    /// Time to let the clutch in again after a shift while moving \[s\].
    pub t_engage: f64,
    /// Least time in a gear before the shift rule changes it again \[s\].
    pub t_hold: f64,
    /// Torque reserve an upshift by the shift rule keeps \[-\]: the rule
    /// is asked for this multiple of the force wanted.
    pub k_reserve: f64,
    /// Below this speed with a zero reference the driver stops \[m/s\].
    pub v_stop: f64,
}

impl Default for DriverParams {
    /// `T_p = 1 s` (one cycle sample ahead); `k_p = 2/s`, `k_i = 0.5/s²`
    /// (a speed-error time constant of 0.5 s, critically damped with the
    /// integral); launch and shift at half the gains; 1.0 s launch, 0.5 s
    /// shift (a brisk manual shift), stop below 0.3 m/s. Our choices: the
    /// thesis takes its gains from driver studies it does not list (2.2.1).
    fn default() -> Self {
        DriverParams {
            t_preview: 1.0,
            k_p: 2.0,
            k_i: 0.5,
            k_launch: 0.5,
            t_launch: 1.0,
            t_shift: 0.5,
            t_engage: 0.3,
            t_hold: 2.0,
            k_reserve: 1.5,
            v_stop: 0.3,
        }
    }
}

/// What the driver sees at a control instant.
#[derive(Clone, Copy, Default)]
pub struct Observation<'a> {
    /// Time \[s\].
    pub t: f64,
    /// Vehicle speed \[m/s\].
    pub v: f64,
    /// Reference speed now, `v_ref(t)` \[m/s\].
    pub v_ref: f64,
    /// Reference speed at `t + T_p` \[m/s\].
    pub v_ref_ahead: f64,
    /// Road load at the coming reference speed, `F_res` \[N\].
    pub f_res: f64,
    /// Gear the cycle asks for (0: neutral); negative: the cycle has none,
    /// the driver shifts by `rule`.
    pub gear_ref: i32,
    /// The shift rule: the gear at speed `v` \[m/s\] for power `P` \[W\] at
    /// the wheels ([`crate::plant::shift::economy_gear`]).
    pub rule: Option<&'a dyn Fn(f64, f64) -> i32>,
    /// Whether the clutch is locked.
    pub clutch_locked: bool,
    /// Whether the engine would fall to idle through the engaged gear.
    pub engine_low: bool,
    /// Whether the engine turns beyond its top speed in the engaged gear.
    pub engine_high: bool,
    /// Whether the propulsion is at its limit (the engine at full torque).
    pub saturated: bool,
    /// Whether a machine on the crank recovers in braking (the parallel
    /// HEV's ISG with the engine off): the clutch is let in when braking too.
    pub recover: bool,
}

/// The driver's commands.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// Force asked at the wheels `F_req` \[N\]; negative: braking.
    pub f_req: f64,
    /// Clutch engagement, 0 open … 1 closed \[-\].
    pub clutch: f64,
    /// Gear engaged (0: neutral).
    pub gear: i32,
    /// Hold brake at standstill \[-\]: whether the brake holds the car.
    pub hold: bool,
}

/// The driver's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Driver {
    pub params: DriverParams,
    /// Equivalent mass `m_eq` \[kg\].
    pub m_eq: f64,
    pub mode: DriverMode,
    /// Integral of the speed error \[m\].
    pub integral: f64,
    /// Time the mode was entered \[s\].
    pub since: f64,
    /// Gear engaged.
    pub gear: i32,
    /// Gear a shift goes to.
    pub target: i32,
    /// Clutch engagement \[-\].
    pub clutch: f64,
}

impl DriverMode {
    const ALL: [DriverMode; 4] = [
        DriverMode::Stop,
        DriverMode::Launch,
        DriverMode::Shift,
        DriverMode::Drive,
    ];
}

impl Driver {
    /// Visits the driver's state in one order (mode as its index).
    pub fn visit_state(&mut self, f: &mut dyn FnMut(&mut f64)) {
        let mut m = DriverMode::ALL
            .iter()
            .position(|&m| m == self.mode)
            .unwrap_or(0) as i32;
        super::conventional::visit_i32(&mut m, f);
        self.mode = DriverMode::ALL[usize::try_from(m).unwrap_or(0).min(3)];
        f(&mut self.integral);
        f(&mut self.since);
        super::conventional::visit_i32(&mut self.gear, f);
        super::conventional::visit_i32(&mut self.target, f);
        f(&mut self.clutch);
    }

    /// A driver standing still.
    pub fn new(params: DriverParams, m_eq: f64) -> Driver {
        Driver {
            params,
            m_eq,
            mode: DriverMode::Stop,
            integral: 0.0,
            since: 0.0,
            gear: 0,
            target: 0,
            clutch: 0.0,
        }
    }

    fn enter(&mut self, mode: DriverMode, t: f64) {
        if self.mode != mode {
            self.mode = mode;
            self.since = t;
        }
    }

    /// The gear to drive in at force `f` \[N\] at the wheels: the cycle's,
    /// or the shift rule's at the present speed.
    fn wanted_gear(o: &Observation, f: f64) -> i32 {
        if o.gear_ref >= 0 {
            return o.gear_ref;
        }
        let v = o.v.max(0.0);
        o.rule.map_or(1, |rule| rule(v, v * f).max(1))
    }

    /// The commands for the sub-step `[t, t + h]` \[s\].
    pub fn command(&mut self, o: &Observation, h: f64) -> Command {
        let p = self.params;
        let e = o.v_ref - o.v;
        // The force the driver would ask for in drive, for the shift rule.
        let tp = p.t_preview.max(1e-3);
        let f_ff = self.m_eq * (o.v_ref_ahead - o.v_ref) / tp + o.f_res;
        let f_drive = f_ff + self.m_eq * (p.k_p * e + p.k_i * self.integral);
        // Mode transitions.
        let standing = o.v_ref_ahead <= 0.0 && o.v_ref <= 0.0 && o.v < p.v_stop;
        if standing {
            self.enter(DriverMode::Stop, o.t);
        } else {
            match self.mode {
                DriverMode::Stop => {
                    let gear = if o.gear_ref < 0 { 1 } else { o.gear_ref };
                    if o.v_ref_ahead > 0.0 && gear > 0 {
                        self.gear = gear;
                        self.clutch = 0.0;
                        self.enter(DriverMode::Launch, o.t);
                    }
                }
                DriverMode::Launch => {
                    if o.clutch_locked && self.clutch >= 1.0 {
                        self.enter(DriverMode::Drive, o.t);
                    } else if self.clutch <= 0.0 && o.gear_ref < 0 {
                        // With the clutch out the lever moves freely.
                        self.gear = Self::wanted_gear(o, f_drive);
                    }
                }
                DriverMode::Shift => {
                    if o.t - self.since >= p.t_shift {
                        if o.gear_ref >= 0 {
                            self.target = o.gear_ref;
                        }
                        self.gear = self.target;
                        if self.gear == 0 {
                            self.enter(DriverMode::Drive, o.t);
                        } else {
                            self.enter(DriverMode::Launch, o.t);
                        }
                    }
                }
                DriverMode::Drive => {}
            }
            // Braking towards idle: declutch, and let the clutch in again
            // as at a launch when propulsion is wanted.
            if self.mode == DriverMode::Drive && o.engine_low && o.v_ref_ahead < o.v_ref {
                self.clutch = 0.0;
                self.enter(DriverMode::Launch, o.t);
            }
            // Shifts: to the cycle's gear when it changes; by the rule in
            // drive with propulsion, after `t_hold` in the gear (at once
            // down where the engine falls towards idle, up where it
            // over-revs): up for the force the driver asks, down for the
            // force the reference asks, so that a speed error alone does
            // not kick down; up only with `k_reserve` times the force in
            // hand, so that the coming acceleration does not kick down.
            let shift_to = if o.gear_ref >= 0 {
                Some(o.gear_ref)
            } else if self.mode == DriverMode::Drive && f_drive > 0.0 {
                let up = Self::wanted_gear(o, p.k_reserve * f_drive.max(f_ff));
                let down = Self::wanted_gear(o, f_ff);
                let g = if up > self.gear {
                    up
                } else if down < self.gear {
                    down
                } else {
                    self.gear
                };
                let due = o.t - self.since >= p.t_hold
                    || (g < self.gear && o.engine_low)
                    || (g > self.gear && o.engine_high);
                due.then_some(g)
            } else {
                None
            };
            if let Some(g) = shift_to {
                if g != self.gear && self.mode != DriverMode::Shift {
                    self.target = g;
                    self.enter(DriverMode::Shift, o.t);
                }
            }
        }
        // Commands.
        let gain = match self.mode {
            DriverMode::Drive => 1.0,
            _ => p.k_launch,
        };
        let (k_p, k_i) = (gain * p.k_p * self.m_eq, gain * p.k_i * self.m_eq);
        match self.mode {
            DriverMode::Stop => {
                self.integral = 0.0;
                self.clutch = 0.0;
                self.gear = 0;
                Command {
                    f_req: f_ff.min(0.0) + k_p * e.min(0.0),
                    clutch: 0.0,
                    gear: 0,
                    hold: true,
                }
            }
            DriverMode::Shift => {
                self.clutch = 0.0;
                Command {
                    f_req: (f_ff + k_p * e + k_i * self.integral).min(0.0),
                    clutch: 0.0,
                    gear: 0,
                    hold: false,
                }
            }
            DriverMode::Launch | DriverMode::Drive => {
                if self.mode == DriverMode::Launch {
                    // Slowly where the engine would fall towards idle
                    // (pulling away), briskly after a shift.
                    let t_in = if o.engine_low { p.t_launch } else { p.t_engage };
                    if f_ff + k_p * e > 0.0 || o.recover {
                        self.clutch = (self.clutch + h / t_in.max(1e-3)).min(1.0);
                    }
                } else {
                    self.clutch = 1.0;
                }
                let f = f_ff + k_p * e + k_i * self.integral;
                // Anti-windup: no integration against a saturated engine.
                if !(o.saturated && e > 0.0) {
                    self.integral += e * h;
                }
                Command {
                    f_req: f,
                    clutch: self.clutch,
                    gear: self.gear,
                    hold: false,
                }
            }
        }
    }
}
