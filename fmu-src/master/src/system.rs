//! A system of FMUs: checked before the first step, stepped in the order
//! that avoids a one-step delay.
//!
//! At each communication point `t` the master applies the connections in a
//! fixed order computed from the FMUs' `ModelStructure`: a connection
//! `A.y → B.u` is applied once every input of `A` that `y` depends on
//! directly has been set at `t` (an output that declares no dependencies is
//! taken to depend on every input of its FMU, and the master says so). Then
//! every FMU steps over `[t, t + h]`. For a plant (outputs depending on time
//! and state only) and a controller (setpoints depending directly on its
//! inputs) this is: read the plant, set the controller's inputs, read its
//! setpoints, set them on the plant, step both. A cycle of direct
//! dependencies is an algebraic loop and is refused.

use crate::fmu::{Family, Fmu, Instance, Numbers, Value};
use crate::ssd::SystemDescription;
use crate::MasterError;
use model_description::schema::{ScalarVariable, VariableKind};
use std::path::Path;
use std::time::Instant;

/// How to run a system.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOptions {
    /// Communication step `h` \[s\].
    pub step: f64,
    /// Stop time \[s\] (`None`: the system's default experiment). The FMUs
    /// are set up (fmi2SetupExperiment) with the system's declared stop time
    /// where it has one: an FMU that enforces it refuses steps beyond.
    pub stop: Option<f64>,
    /// Variables to record, as `component.variable`.
    pub record: Vec<String>,
}

/// What a run gives.
#[derive(Debug, Default)]
pub struct Results {
    /// `time` then the recorded variables.
    pub names: Vec<String>,
    /// One row per communication point and one after the last step.
    pub rows: Vec<Vec<f64>>,
    /// Why the run stopped early (the results up to then are kept).
    pub error: Option<MasterError>,
    /// Remarks found while checking the system.
    pub notes: Vec<String>,
    /// Wall time of the steps \[s\].
    pub wall: f64,
}

impl Results {
    /// The last recorded value of `name` (`component.variable`).
    pub fn last(&self, name: &str) -> Option<f64> {
        let k = self.names.iter().position(|n| n == name)?;
        self.rows.last().map(|r| r[k])
    }

    /// The rows as CSV text.
    pub fn to_csv(&self) -> String {
        let mut s = self.names.join(",");
        s.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
            s += &line.join(",");
            s.push('\n');
        }
        s
    }
}

/// Type family of a variable for connection checks.
fn family(v: &ScalarVariable) -> &'static str {
    match Family::of(v) {
        Some(Family::Real) => "Real",
        Some(Family::Integer) => "Integer",
        Some(Family::Boolean) => "Boolean",
        None => "String",
    }
}

fn unit(v: &ScalarVariable) -> Option<&str> {
    match &v.kind {
        VariableKind::Real(r) => r.unit.as_deref(),
        _ => None,
    }
}

/// A checked connection: component and variable indices.
#[derive(Clone, Copy, Debug)]
struct Link {
    from: usize,
    from_var: usize,
    to: usize,
    to_var: usize,
}

/// The connections from one FMU to another that follow each other in the
/// schedule: per type family one get and one set of all their values each
/// step (the values of one FMU's outputs do not change while another's
/// inputs are set); String connections one by one.
struct Batch {
    from: usize,
    to: usize,
    moves: Vec<Move>,
    strings: Vec<Link>,
}

/// One type family's values of a [`Batch`].
struct Move {
    family: Family,
    from_vrs: Vec<u32>,
    to_vrs: Vec<u32>,
    values: Numbers,
    /// The variables at both ends, for an error.
    from_names: String,
    to_names: String,
}

/// The schedule's links as [`Batch`]es, in order.
fn batches(order: &[Link], fmus: &[Fmu]) -> Vec<Batch> {
    let var = |k: usize, i: usize| &fmus[k].md.model_variables.variables[i - 1];
    let mut out: Vec<Batch> = Vec::new();
    for l in order {
        if !matches!(out.last(), Some(b) if b.from == l.from && b.to == l.to) {
            out.push(Batch {
                from: l.from,
                to: l.to,
                moves: Vec::new(),
                strings: Vec::new(),
            });
        }
        let Some(b) = out.last_mut() else { continue };
        let (fv, tv) = (var(l.from, l.from_var), var(l.to, l.to_var));
        let Some(family) = Family::of(fv) else {
            b.strings.push(*l);
            continue;
        };
        let k = match b.moves.iter().position(|m| m.family == family) {
            Some(k) => k,
            None => {
                b.moves.push(Move {
                    family,
                    from_vrs: Vec::new(),
                    to_vrs: Vec::new(),
                    values: family.buffer(0),
                    from_names: String::new(),
                    to_names: String::new(),
                });
                b.moves.len() - 1
            }
        };
        let m = &mut b.moves[k];
        for (names, v) in [(&mut m.from_names, fv), (&mut m.to_names, tv)] {
            if !names.is_empty() {
                names.push_str(", ");
            }
            names.push_str(&v.name);
        }
        m.from_vrs.push(fv.value_reference);
        m.to_vrs.push(tv.value_reference);
        m.values = family.buffer(m.from_vrs.len());
    }
    out
}

/// Opens the FMUs of `sys` (sources relative to `root`) and checks the
/// system: every error is found here, before any FMU is instantiated.
pub fn open(sys: &SystemDescription, root: &Path) -> Result<(Vec<Fmu>, Vec<String>), MasterError> {
    let mut fmus = Vec::with_capacity(sys.components.len());
    for c in &sys.components {
        fmus.push(
            Fmu::open(&root.join(&c.source))
                .map_err(|e| MasterError::new(format!("component `{}`: {e}", c.name)))?,
        );
    }
    let (_, notes) = schedule(sys, &fmus)?;
    Ok((fmus, notes))
}

/// The connections in the order they are applied at each communication
/// point, and the notes of the check.
fn schedule(
    sys: &SystemDescription,
    fmus: &[Fmu],
) -> Result<(Vec<Link>, Vec<String>), MasterError> {
    let comp = |name: &str| sys.components.iter().position(|c| c.name == name);
    let mut links = Vec::new();
    for c in &sys.connections {
        let what = format!(
            "connection {}.{} → {}.{}",
            c.start_element, c.start_connector, c.end_element, c.end_connector
        );
        let from = comp(&c.start_element).ok_or_else(|| {
            MasterError::new(format!("{what}: no component `{}`", c.start_element))
        })?;
        let to = comp(&c.end_element)
            .ok_or_else(|| MasterError::new(format!("{what}: no component `{}`", c.end_element)))?;
        let var = |k: usize, name: &str| {
            fmus[k].variable(name).ok_or_else(|| {
                MasterError::new(format!(
                    "{what}: component `{}` ({}) has no variable `{name}`",
                    sys.components[k].name, fmus[k].md.model_name
                ))
            })
        };
        let ((fi, fv), (ti, tv)) = (var(from, &c.start_connector)?, var(to, &c.end_connector)?);
        let causality = |v: &ScalarVariable, elem: &str, want: &str, end: &str| {
            if v.causality == want {
                return Ok(());
            }
            let article = if v.causality.starts_with(['a', 'e', 'i', 'o', 'u']) {
                "an"
            } else {
                "a"
            };
            Err(MasterError::new(format!(
                "{what}: {elem}.{} is {article} {}, a connection {end} at an {want}",
                v.name, v.causality
            )))
        };
        causality(fv, &c.start_element, "output", "starts")?;
        causality(tv, &c.end_element, "input", "ends")?;
        if family(fv) != family(tv) {
            return Err(MasterError::new(format!(
                "{what}: type mismatch, {} → {}",
                family(fv),
                family(tv)
            )));
        }
        if let (Some(a), Some(b)) = (unit(fv), unit(tv)) {
            if a != b {
                return Err(MasterError::new(format!(
                    "{what}: unit mismatch, {a} → {b}"
                )));
            }
        }
        if links.iter().any(|l: &Link| l.to == to && l.to_var == ti) {
            return Err(MasterError::new(format!(
                "{what}: the input is already connected"
            )));
        }
        links.push(Link {
            from,
            from_var: fi,
            to,
            to_var: ti,
        });
    }
    // Direct dependencies of each connected output on its FMU's inputs.
    let mut notes = Vec::new();
    let deps = |k: usize, var: usize, notes: &mut Vec<String>| -> Vec<usize> {
        let md = &fmus[k].md;
        let inputs: Vec<usize> = md
            .model_variables
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == "input")
            .map(|(i, _)| i + 1)
            .collect();
        match md
            .model_structure
            .outputs
            .unknowns
            .iter()
            .find(|u| u.index == var)
        {
            Some(u) => match u.dependency_indices() {
                Some(Ok(d)) => d.into_iter().filter(|i| inputs.contains(i)).collect(),
                _ => {
                    notes.push(format!(
                        "component `{}` declares no dependencies for `{}`: taken as depending on every input",
                        sys.components[k].name, md.model_variables.variables[var - 1].name
                    ));
                    inputs
                }
            },
            None => inputs,
        }
    };
    let needs: Vec<Vec<usize>> = links
        .iter()
        .map(|l| {
            let d = deps(l.from, l.from_var, &mut notes);
            // The links that set those inputs.
            links
                .iter()
                .enumerate()
                .filter(|(_, m)| m.to == l.from && d.contains(&m.to_var))
                .map(|(j, _)| j)
                .collect()
        })
        .collect();
    notes.dedup();
    let mut done = vec![false; links.len()];
    let mut order = Vec::with_capacity(links.len());
    while order.len() < links.len() {
        let next = (0..links.len()).find(|&j| !done[j] && needs[j].iter().all(|&m| done[m]));
        match next {
            Some(j) => {
                done[j] = true;
                order.push(links[j]);
            }
            None => {
                let stuck: Vec<String> = (0..links.len())
                    .filter(|&j| !done[j])
                    .map(|j| {
                        let l = links[j];
                        format!(
                            "{}.{}",
                            sys.components[l.from].name,
                            fmus[l.from].md.model_variables.variables[l.from_var - 1].name
                        )
                    })
                    .collect();
                return Err(MasterError::new(format!(
                    "algebraic loop: the outputs {} depend directly on each other",
                    stuck.join(", ")
                )));
            }
        }
    }
    Ok((order, notes))
}

/// Runs `sys` with the FMUs `fmus` (from [`open`]).
pub fn run(
    sys: &SystemDescription,
    fmus: &[Fmu],
    opts: &RunOptions,
) -> Result<Results, MasterError> {
    if !(opts.step.is_finite() && opts.step > 0.0) {
        return Err(MasterError::new(format!(
            "the step must be positive, not {} s",
            opts.step
        )));
    }
    let stop = opts
        .stop
        .or(sys.stop_time)
        .ok_or_else(|| MasterError::new("no stop time: give one or a DefaultExperiment"))?;
    let (order, notes) = schedule(sys, fmus)?;
    let comp = |name: &str| sys.components.iter().position(|c| c.name == name);
    let mut record = Vec::new();
    for r in &opts.record {
        let (c, v) = r.split_once('.').ok_or_else(|| {
            MasterError::new(format!("record `{r}`: expected component.variable"))
        })?;
        let k =
            comp(c).ok_or_else(|| MasterError::new(format!("record `{r}`: no component `{c}`")))?;
        let (i, _) = fmus[k].variable(v).ok_or_else(|| {
            MasterError::new(format!(
                "record `{r}`: component `{c}` has no variable `{v}`"
            ))
        })?;
        record.push((k, i));
    }
    let var = |k: usize, i: usize| &fmus[k].md.model_variables.variables[i - 1];
    let mut inst: Vec<Instance> = Vec::with_capacity(fmus.len());
    for (c, f) in sys.components.iter().zip(fmus) {
        let x = f.instantiate(&c.name, None)?;
        x.setup_experiment(sys.start_time, Some(sys.stop_time.unwrap_or(stop)))?;
        for (p, value) in &c.parameters {
            let (_, v) = f.variable(p).ok_or_else(|| {
                MasterError::new(format!(
                    "component `{}`: parameter `{p}` is not a variable",
                    c.name
                ))
            })?;
            x.set(v, value)?;
        }
        x.enter_initialization_mode()?;
        x.exit_initialization_mode()?;
        inst.push(x);
    }
    let mut res = Results {
        names: std::iter::once("time".to_owned())
            .chain(opts.record.iter().cloned())
            .collect(),
        notes,
        ..Results::default()
    };
    let n = ((stop - sys.start_time) / opts.step).round().max(1.0) as usize;
    let t_wall = Instant::now();
    let row = |t: f64, inst: &[Instance]| -> Result<Vec<f64>, MasterError> {
        let mut r = Vec::with_capacity(1 + record.len());
        r.push(t);
        for &(k, i) in &record {
            r.push(inst[k].get(var(k, i))?.as_f64());
        }
        Ok(r)
    };
    let mut t = sys.start_time;
    let mut batches = batches(&order, fmus);
    let mut step = |t: f64, h: f64, rows: &mut Vec<Vec<f64>>| -> Result<(), MasterError> {
        for b in &mut batches {
            let (from, to) = (&inst[b.from], &inst[b.to]);
            for m in &mut b.moves {
                from.get_many(m.family, &m.from_vrs, &mut m.values, &m.from_names)?;
                if let (Family::Boolean, Numbers::Int(x)) = (m.family, &mut m.values) {
                    x.iter_mut().for_each(|b| *b = i32::from(*b != 0));
                }
            }
            for m in &b.moves {
                to.set_many(m.family, &m.to_vrs, &m.values, &m.to_names)?;
            }
            for l in &b.strings {
                let value: Value = from.get(var(l.from, l.from_var))?;
                to.set(var(l.to, l.to_var), &value)?;
            }
        }
        rows.push(row(t, &inst)?);
        for x in &inst {
            x.do_step(t, h)?;
        }
        Ok(())
    };
    for k in 0..n {
        let t1 = if k + 1 == n {
            stop
        } else {
            sys.start_time + (k + 1) as f64 * opts.step
        };
        if let Err(e) = step(t, t1 - t, &mut res.rows) {
            res.error = Some(MasterError::new(format!("stopped at t = {t} s: {e}")));
            break;
        }
        t = t1;
    }
    if res.error.is_none() {
        match row(t, &inst) {
            Ok(r) => res.rows.push(r),
            Err(e) => res.error = Some(e),
        }
        for x in &inst {
            let _ = x.terminate();
        }
    }
    res.wall = t_wall.elapsed().as_secs_f64();
    Ok(res)
}
