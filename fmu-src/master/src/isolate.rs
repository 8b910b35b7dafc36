//! Runs of many systems, each in a worker process of its own: a pool of at
//! most `workers` child processes of the `fmu-master` executable at a time
//! (`fmu-master cell`, one system each), so that an FMU that aborts,
//! segfaults, frees twice or hangs costs its own run only. A worker that
//! dies reports the signal, one that outlives the timeout is killed and
//! reports it; every other run completes.
//!
//! The job goes to the child on its standard input (the system's root
//! folder, the step and the SSD XML); the child writes the [`Outcome`] as
//! `key=value` lines to a file the parent reads when the child has exited
//! (a file, not a pipe, so that a child cannot block on a full pipe).

use crate::ssd::SystemDescription;
use crate::study::{self, Outcome};
use crate::MasterError;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The default limit of one run's wall time \[s\]: far above a cycle's
/// (tens of milliseconds), low enough that a hung FMU ends the sweep.
pub const DEFAULT_TIMEOUT: f64 = 600.0;

/// One run: the system and the folder its sources are relative to.
#[derive(Clone, Debug)]
pub struct Job {
    pub system: SystemDescription,
    pub root: PathBuf,
}

/// How the pool runs its jobs.
#[derive(Clone, Debug)]
pub struct Pool {
    /// The worker executable (`fmu-master`; it must understand `cell`).
    pub exe: PathBuf,
    /// Workers at once (at least 1).
    pub workers: usize,
    /// Wall time a run may take \[s\] before it is killed.
    pub timeout: f64,
    /// Communication step \[s\].
    pub step: f64,
    /// Shown with the progress (`swap`, `sweep`).
    pub label: String,
}

impl Outcome {
    /// The `key=value` lines the worker writes.
    pub fn to_lines(&self) -> String {
        let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:?}"));
        format!(
            "m_fuel={:?}\nm_fuel_corrected={}\nsoe_0={:?}\nsoe_end={:?}\nclamps={}\ne_unmet={}\nv_error_max={}\nm_fuel_expected={}\nwall={:?}\nerror={}\n",
            self.m_fuel,
            opt(self.m_fuel_corrected),
            self.soe_0,
            self.soe_end,
            opt(self.clamps),
            opt(self.e_unmet),
            opt(self.v_error_max),
            opt(self.m_fuel_expected),
            self.wall,
            self.error.as_deref().unwrap_or("").replace('\n', " ")
        )
    }

    /// Reads [`Outcome::to_lines`]; `None` when a field is missing.
    pub fn from_lines(text: &str) -> Option<Outcome> {
        let get = |k: &str| {
            text.lines()
                .find_map(|l| l.strip_prefix(k).and_then(|r| r.strip_prefix('=')))
        };
        let num = |k: &str| get(k).and_then(|v| v.parse::<f64>().ok());
        let opt = |k: &str| get(k).map(|v| v.parse::<f64>().ok());
        Some(Outcome {
            m_fuel: num("m_fuel")?,
            m_fuel_corrected: opt("m_fuel_corrected")?,
            soe_0: num("soe_0")?,
            soe_end: num("soe_end")?,
            clamps: opt("clamps")?,
            e_unmet: opt("e_unmet")?,
            v_error_max: opt("v_error_max")?,
            m_fuel_expected: opt("m_fuel_expected")?,
            wall: num("wall")?,
            error: get("error").filter(|e| !e.is_empty()).map(str::to_owned),
        })
    }
}

/// The worker's side (`fmu-master cell OUT`): reads the job from standard
/// input, runs it and writes its outcome to `out`.
pub fn cell(out: &Path) -> Result<(), MasterError> {
    let mut input = String::new();
    std::io::stdin()
        .read_to_string(&mut input)
        .map_err(|e| MasterError::new(format!("cell: reading the job: {e}")))?;
    let mut parts = input.splitn(3, '\n');
    let (Some(root), Some(step), Some(xml)) = (parts.next(), parts.next(), parts.next()) else {
        return Err(MasterError::new("cell: expected root, step and SSD lines"));
    };
    let step: f64 = step
        .parse()
        .map_err(|_| MasterError::new(format!("cell: step `{step}` is not a number")))?;
    let sys = SystemDescription::parse(xml)?;
    let o = study::outcome(&sys, Path::new(root), step);
    std::fs::write(out, o.to_lines())
        .map_err(|e| MasterError::new(format!("cell: {}: {e}", out.display())))
}

/// What a worker that ended without an outcome reports.
fn died(status: std::process::ExitStatus, stderr: &str) -> String {
    use std::os::unix::process::ExitStatusExt;
    let last = stderr
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("")
        .trim();
    let how = match status.signal() {
        Some(s) => format!("worker killed by signal {s} ({})", signal_name(s)),
        None => format!("worker exited with status {}", status.code().unwrap_or(-1)),
    };
    if last.is_empty() {
        how
    } else {
        format!("{how}; its last message: {last}")
    }
}

fn signal_name(s: i32) -> &'static str {
    match s {
        4 => "SIGILL",
        6 => "SIGABRT",
        7 => "SIGBUS",
        8 => "SIGFPE",
        9 => "SIGKILL",
        11 => "SIGSEGV",
        15 => "SIGTERM",
        _ => "signal",
    }
}

/// A run in progress.
struct Running {
    index: usize,
    child: Child,
    started: Instant,
    out: PathBuf,
    err: PathBuf,
}

impl Pool {
    /// Runs every job, at most `workers` at a time, each in a worker
    /// process; outcomes in the order of `jobs`. Progress goes to standard
    /// error: one line redrawn on a terminal, else a line per tenth.
    pub fn run(&self, jobs: &[Job]) -> Vec<Outcome> {
        let dir = crate::scratch_dir("pool");
        let _ = std::fs::create_dir_all(&dir);
        let mut results: Vec<Option<Outcome>> = vec![None; jobs.len()];
        let mut running: Vec<Running> = Vec::new();
        let (mut next, mut done) = (0, 0);
        let mut progress = study::Progress::new(&self.label, jobs.len());
        let timeout = Duration::from_secs_f64(self.timeout.clamp(0.001, 1e9));
        while done < jobs.len() {
            while running.len() < self.workers.max(1) && next < jobs.len() {
                let out = dir.join(format!("{next}.out"));
                let err = dir.join(format!("{next}.err"));
                match self.spawn(&jobs[next], &out, &err) {
                    Ok(child) => running.push(Running {
                        index: next,
                        child,
                        started: Instant::now(),
                        out,
                        err,
                    }),
                    Err(e) => {
                        results[next] = Some(Outcome {
                            error: Some(e),
                            ..Outcome::default()
                        });
                        done += 1;
                    }
                }
                next += 1;
            }
            let mut k = 0;
            while k < running.len() {
                let r = &mut running[k];
                let finished = match r.child.try_wait() {
                    Ok(Some(status)) => Some(self.collect(r, status)),
                    Ok(None) if r.started.elapsed() > timeout => {
                        let _ = r.child.kill();
                        let _ = r.child.wait();
                        Some(Outcome {
                            wall: r.started.elapsed().as_secs_f64(),
                            error: Some(format!(
                                "timed out after {} s (--timeout): worker killed",
                                self.timeout
                            )),
                            ..Outcome::default()
                        })
                    }
                    Ok(None) => None,
                    Err(e) => Some(Outcome {
                        error: Some(format!("worker: {e}")),
                        ..Outcome::default()
                    }),
                };
                if let Some(o) = finished {
                    let r = running.swap_remove(k);
                    results[r.index] = Some(o);
                    done += 1;
                    progress.done(done);
                } else {
                    k += 1;
                }
            }
            if !running.is_empty() {
                std::thread::sleep(Duration::from_millis(2));
            }
        }
        progress.finish();
        let _ = std::fs::remove_dir_all(&dir);
        results.into_iter().map(|r| r.unwrap_or_default()).collect()
    }

    fn spawn(&self, job: &Job, out: &Path, err: &Path) -> Result<Child, String> {
        let stderr = std::fs::File::create(err).map_err(|e| format!("{}: {e}", err.display()))?;
        let mut child = Command::new(&self.exe)
            .arg("cell")
            .arg(out)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(stderr)
            .spawn()
            .map_err(|e| format!("cannot start the worker {}: {e}", self.exe.display()))?;
        let input = format!(
            "{}\n{:?}\n{}",
            job.root.display(),
            self.step,
            job.system.to_xml()
        );
        if let Some(mut stdin) = child.stdin.take() {
            // A worker that dies before reading its job is reported by its status.
            let _ = stdin.write_all(input.as_bytes());
        }
        Ok(child)
    }

    fn collect(&self, r: &Running, status: std::process::ExitStatus) -> Outcome {
        let stderr = std::fs::read_to_string(&r.err).unwrap_or_default();
        let parsed = std::fs::read_to_string(&r.out)
            .ok()
            .and_then(|t| Outcome::from_lines(&t));
        match parsed {
            Some(o) if status.success() => o,
            _ => Outcome {
                wall: r.started.elapsed().as_secs_f64(),
                error: Some(died(status, &stderr)),
                ..Outcome::default()
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_outcome_survives_its_lines() {
        let o = Outcome {
            m_fuel: 452.9,
            m_fuel_corrected: Some(454.2),
            soe_0: 0.75,
            soe_end: 0.746,
            clamps: None,
            e_unmet: Some(0.0),
            v_error_max: Some(0.31),
            m_fuel_expected: None,
            wall: 0.03,
            error: Some("step 5:\nfailed".into()),
        };
        let back = Outcome::from_lines(&o.to_lines()).unwrap();
        assert_eq!(back.error.as_deref(), Some("step 5: failed"));
        assert_eq!(
            back,
            Outcome {
                error: back.error.clone(),
                ..o.clone()
            }
        );
        assert!(Outcome::from_lines("m_fuel=1\n").is_none());
        let ok = Outcome::default();
        assert_eq!(Outcome::from_lines(&ok.to_lines()), Some(ok));
    }
}
