//! Many runs at once: the swap matrix (controllers × plants × cycles ×
//! strategies, wired by the signal contract) and parameter sweeps of a
//! system (the Cartesian product of parameter values), with their
//! progress; [`crate::isolate`] runs them in worker processes.

use crate::contract;
use crate::fmu::Value;
use crate::ssd::SystemDescription;
use crate::system::{self, RunOptions};
use crate::MasterError;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// The built-in cycles of the plants' `cycle` parameter: (name, CycleKind,
/// duration \[s\]).
pub const CYCLES: [(&str, i32, f64); 6] = [
    ("NEDC", 1, 1180.0),
    ("WLTC", 2, 1800.0),
    ("FTP-75", 3, 1874.0),
    ("UDDS", 4, 1369.0),
    ("HWFET", 5, 765.0),
    ("mountain", 8, 1098.0),
];

/// The strategies of the controllers' `strategy` parameter.
pub const STRATEGIES: [(&str, i32); 4] = [
    ("baseline", 1),
    ("ecms", 2),
    ("ecms_pi", 3),
    ("schedule", 4),
];

/// What one run gives.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// Fuel \[g\] and fuel corrected to the initial SOE with the mean λ
    /// (`m − λ̄·ΔE_s`; `None` when the controller reports no λ).
    pub m_fuel: f64,
    pub m_fuel_corrected: Option<f64>,
    pub soe_0: f64,
    pub soe_end: f64,
    /// Setpoints the plant clamped, and traction and load energy it could not
    /// deliver \[J\] (`None` where the plant does not report them).
    pub clamps: Option<f64>,
    pub e_unmet: Option<f64>,
    /// The largest speed error of a forward plant at a communication point
    /// `max |v − v_ref|` \[m/s\] (`None` where the plant has no `v_error`).
    pub v_error_max: Option<f64>,
    /// The fuel the controller expected, `Σ fuel_rate_exp·h` over the steps
    /// \[g\] (`None` where it reports none).
    pub m_fuel_expected: Option<f64>,
    /// Wall time \[s\].
    pub wall: f64,
    /// Why the run failed or stopped early.
    pub error: Option<String>,
}

/// Runs `sys` (sources relative to `root`), setting only the parameters
/// the FMUs have, and reads the outcome from the contract's signals.
pub fn outcome(sys: &SystemDescription, root: &Path, step: f64) -> Outcome {
    let t0 = Instant::now();
    let mut o = Outcome::default();
    let run = || -> Result<Outcome, MasterError> {
        let (fmus, _) = system::open(sys, root)?;
        let mut sys = sys.clone();
        for (c, f) in sys.components.iter_mut().zip(&fmus) {
            c.parameters.retain(|(p, _)| f.variable(p).is_some());
        }
        let has = |k: usize, v: &str| fmus[k].variable(v).is_some();
        let wanted = [
            (0, "m_fuel"),
            (0, "SOE"),
            (0, "ledger.dE_s"),
            (0, "clamp_count"),
            (0, "ledger.E_unmet"),
            (0, "v_error"),
            (1, "lambda_used"),
            (1, "fuel_rate_exp"),
        ];
        let record: Vec<String> = wanted
            .iter()
            .filter(|(k, v)| has(*k, v))
            .map(|(k, v)| format!("{}.{v}", sys.components[*k].name))
            .collect();
        let res = system::run(
            &sys,
            &fmus,
            &RunOptions {
                step,
                stop: None,
                record: record.clone(),
            },
        )?;
        let col = |name: &str| {
            res.names
                .iter()
                .position(|n| n.ends_with(&format!(".{name}")))
        };
        let last = |name: &str| col(name).and_then(|k| res.rows.last().map(|r| r[k]));
        let first = |name: &str| col(name).and_then(|k| res.rows.first().map(|r| r[k]));
        let mut o = Outcome {
            m_fuel: last("m_fuel").unwrap_or(f64::NAN),
            soe_0: first("SOE").unwrap_or(f64::NAN),
            soe_end: last("SOE").unwrap_or(f64::NAN),
            clamps: last("clamp_count"),
            e_unmet: last("E_unmet"),
            error: res.error.map(|e| e.to_string()),
            ..Outcome::default()
        };
        let steps = &res.rows[..res.rows.len().saturating_sub(1)];
        o.v_error_max = col("v_error").map(|k| res.rows.iter().fold(0.0, |m, r| r[k].abs().max(m)));
        o.m_fuel_expected =
            col("fuel_rate_exp").map(|k| steps.iter().map(|r| r[k] * step).sum::<f64>());
        if let (Some(k), Some(de)) = (col("lambda_used"), last("dE_s")) {
            if !steps.is_empty() {
                let mean = steps.iter().map(|r| r[k]).sum::<f64>() / steps.len() as f64;
                o.m_fuel_corrected = Some(o.m_fuel - mean * de);
            }
        }
        Ok(o)
    };
    match run() {
        Ok(x) => o = x,
        Err(e) => o.error = Some(e.to_string()),
    }
    o.wall = t0.elapsed().as_secs_f64();
    o
}

/// Runs `jobs` on `threads` threads, printing `label k/n` to stderr as
/// they finish; results in the order of `jobs`.
pub fn parallel<T: Sync, R: Send>(
    jobs: &[T],
    threads: usize,
    label: &str,
    f: &(dyn Fn(&T) -> R + Sync),
) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<R>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    let progress = Mutex::new(Progress::new(label, jobs.len()));
    std::thread::scope(|s| {
        for _ in 0..threads.max(1).min(jobs.len().max(1)) {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= jobs.len() {
                    break;
                }
                let r = f(&jobs[k]);
                if let Ok(mut o) = out.lock() {
                    o[k] = Some(r);
                }
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Ok(mut p) = progress.lock() {
                    p.done(d);
                }
            });
        }
    });
    if let Ok(p) = progress.lock() {
        p.finish();
    }
    out.into_inner()
        .unwrap_or_default()
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}

/// The progress of many runs on standard error: a bar (indicatif) on a
/// terminal, else one line `label: k/n runs` per tenth of the runs (lines
/// that do not run together in a log).
pub struct Progress {
    label: String,
    total: usize,
    shown: usize,
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    pub fn new(label: &str, total: usize) -> Progress {
        use std::io::IsTerminal;
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{msg}: {bar:30} {pos}/{len} runs, {elapsed}",
            ) {
                b.set_style(style);
            }
            b.set_message(label.to_owned());
            b
        });
        Progress {
            label: label.to_owned(),
            total,
            shown: 0,
            bar,
        }
    }

    /// `done` of the runs have finished.
    pub fn done(&mut self, done: usize) {
        let n = self.total.max(1);
        match &self.bar {
            Some(b) => b.set_position(done as u64),
            None if done * 10 / n > self.shown || done == n => {
                self.shown = done * 10 / n;
                eprintln!("{}: {done}/{n} runs", self.label);
            }
            None => {}
        }
    }

    /// Ends the bar drawn on a terminal, leaving one line.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
            eprintln!(
                "{}: {}/{} runs, {:.1} s",
                self.label,
                b.position(),
                self.total,
                b.elapsed().as_secs_f64()
            );
        }
    }
}

/// One cell of the swap matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct SwapCase {
    pub controller: PathBuf,
    pub plant: PathBuf,
    /// (name, CycleKind, duration \[s\]).
    pub cycle: (String, i32, f64),
    /// (name, value) of the controller's `strategy`.
    pub strategy: (String, i32),
    /// The setpoint CSV of `strategy = schedule` (e.g. `powernet dp
    /// --schedule-out`).
    pub schedule_file: Option<PathBuf>,
    /// More parameters, `(component.variable, value)` with the component
    /// `plant` or `controller`, e.g. `controller.start_penalty`.
    pub parameters: Vec<(String, Value)>,
}

impl SwapCase {
    /// The case's parameters of `component`, without the prefix.
    fn of<'a>(&'a self, component: &'a str) -> impl Iterator<Item = (String, Value)> + 'a {
        self.parameters.iter().filter_map(move |(n, v)| {
            let (c, name) = n.split_once('.')?;
            (c == component).then(|| (name.to_owned(), v.clone()))
        })
    }
}

/// The system of a swap case: the pair by the contract, absolute sources.
pub fn swap_system(c: &SwapCase) -> SystemDescription {
    let abs = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_owned());
    contract::pair(
        "swap",
        &abs(&c.plant).display().to_string(),
        &abs(&c.controller).display().to_string(),
        std::iter::once(("cycle".into(), Value::Integer(c.cycle.1)))
            .chain(c.of("plant"))
            .collect(),
        std::iter::once(("strategy".into(), Value::Integer(c.strategy.1)))
            .chain(c.schedule_file.iter().map(|f| {
                (
                    "schedule_file".into(),
                    Value::String(abs(f).display().to_string()),
                )
            }))
            .chain(c.of("controller"))
            .collect(),
        c.cycle.2,
    )
}

/// Every combination of `parameters` (`component.variable` → values).
pub fn combinations(parameters: &[(String, Vec<Value>)]) -> Vec<Vec<(String, Value)>> {
    let mut out: Vec<Vec<(String, Value)>> = vec![Vec::new()];
    for (name, values) in parameters {
        out = out
            .into_iter()
            .flat_map(|base| {
                values.iter().map(move |v| {
                    let mut b = base.clone();
                    b.push((name.clone(), v.clone()));
                    b
                })
            })
            .collect();
    }
    out
}

/// `sys` with the start values of `point` (`component.variable` → value).
pub fn with_parameters(
    sys: &SystemDescription,
    point: &[(String, Value)],
) -> Result<SystemDescription, MasterError> {
    let mut s = sys.clone();
    for (name, v) in point {
        let (c, var) = name.split_once('.').ok_or_else(|| {
            MasterError::new(format!("parameter `{name}`: expected component.variable"))
        })?;
        let comp = s
            .components
            .iter_mut()
            .find(|x| x.name == c)
            .ok_or_else(|| MasterError::new(format!("parameter `{name}`: no component `{c}`")))?;
        comp.parameters.retain(|(p, _)| p != var);
        comp.parameters.push((var.to_owned(), v.clone()));
    }
    Ok(s)
}
