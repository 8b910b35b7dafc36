//! FMI misuse on every packaged FMU through its C functions (the project's
//! master loads the binaries): random sequences of fmi2 calls, in any state
//! and with any arguments (unknown value references, null arrays, zero,
//! negative and NaN steps, NaN/±inf/huge values, fmi2Reset mid-run). The
//! process must survive, and every return must be a defined status; the
//! sequence the standard allows must succeed on each FMU.

mod common;

use fmu_master::fmu::Fmu;
use powernet::testing::Rng;

const FMUS: [&str; 13] = [
    "DriveCycle",
    "ConventionalPlant",
    "ConventionalDynamicPlant",
    "SeriesHevPlant",
    "SeriesHevDynamicPlant",
    "ParallelHevPlant",
    "ParallelHevDynamicPlant",
    "PowerSplitHevPlant",
    "PowerSplitHevDynamicPlant",
    "ConventionalEm",
    "SeriesHevEm",
    "ParallelHevEm",
    "PowerSplitHevEm",
];

fn open(name: &str) -> Fmu {
    Fmu::open(&common::fmu_dir().join(format!("{name}.fmu"))).unwrap()
}

/// Value references of the FMU's Real variables (of `causality`, or all).
fn real_vrs(fmu: &Fmu, causality: Option<&str>) -> Vec<u32> {
    fmu.md
        .model_variables
        .variables
        .iter()
        .filter(|v| causality.map_or(true, |c| v.causality == c))
        .filter(|v| matches!(v.kind, fmu_master::schema::VariableKind::Real(_)))
        .map(|v| v.value_reference)
        .collect()
}

/// fmi2OK … fmi2Fatal (fmi2Pending is only for asynchronous steps).
fn defined(st: i32) -> bool {
    (0..=4).contains(&st)
}

#[test]
fn random_call_sequences_never_crash_and_return_defined_statuses() {
    let mut rng = Rng(0x5eed_cafe_f00d_0001);
    let mut calls = 0usize;
    for name in FMUS {
        let fmu = open(name);
        let vrs = real_vrs(&fmu, None);
        for seq in 0..40 {
            let inst = fmu.instantiate(&format!("{name}-{seq}"), None).unwrap();
            let mut t = 0.0;
            let mut log: Vec<String> = Vec::new();
            for _ in 0..(5 + (rng.next() * 35.0) as usize) {
                let pick = |rng: &mut Rng, xs: &[f64]| {
                    xs[(rng.next() * xs.len() as f64) as usize % xs.len()]
                };
                let what = (rng.next() * 8.0) as u32;
                let st = match what {
                    0 => inst.raw_setup(
                        pick(&mut rng, &[0.0, -1.0, f64::NAN]),
                        [None, Some(10.0), Some(-5.0)][(rng.next() * 3.0) as usize % 3],
                    ),
                    1 => inst.raw_mode(0),
                    2 => inst.raw_mode(1),
                    3 => inst.raw_mode(2),
                    4 => {
                        let h = pick(
                            &mut rng,
                            &[1.0, 0.5, 0.0, -1.0, f64::NAN, 1e6, f64::INFINITY],
                        );
                        let t0 = pick(&mut rng, &[t, t, t - 1.0, f64::NAN, 1e9]);
                        let st = inst.raw_do_step(t0, h);
                        if st == 0 {
                            t = t0 + h;
                        }
                        st
                    }
                    5 => {
                        let mut v: Vec<u32> = (0..(rng.next() * 4.0) as usize)
                            .map(|_| vrs[(rng.next() * vrs.len() as f64) as usize % vrs.len()])
                            .collect();
                        if rng.next() < 0.3 {
                            v.push([9999, u32::MAX][(rng.next() * 2.0) as usize % 2]);
                        }
                        let (st, out) = inst.raw_get_real(&v, rng.next() < 0.2);
                        assert!(st != 0 || out.len() == v.len());
                        st
                    }
                    6 => {
                        let v: Vec<u32> = (0..1 + (rng.next() * 3.0) as usize)
                            .map(|_| {
                                if rng.next() < 0.1 {
                                    4242
                                } else {
                                    vrs[(rng.next() * vrs.len() as f64) as usize % vrs.len()]
                                }
                            })
                            .collect();
                        let x: Vec<f64> = v
                            .iter()
                            .map(|_| {
                                pick(
                                    &mut rng,
                                    &[
                                        f64::NAN,
                                        f64::INFINITY,
                                        f64::NEG_INFINITY,
                                        1e300,
                                        -1e300,
                                        0.0,
                                        1.0,
                                        250.0,
                                    ],
                                )
                            })
                            .collect();
                        log.push(format!("set {v:?} = {x:?}"));
                        inst.raw_set_real(&v, &x)
                    }
                    _ => {
                        t = 0.0;
                        inst.raw_reset()
                    }
                };
                log.push(format!("call {what} -> {st}"));
                assert!(defined(st), "{name}: status {st}");
                // fmi2Fatal comes only from a panic the export layer caught.
                assert!(
                    st != 4,
                    "{name}: fmi2Fatal after\n{}\n{:?}",
                    log.join("\n"),
                    inst.log().last()
                );
                calls += 1;
            }
        }
    }
    assert!(calls > 5000, "{calls} calls");
}

#[test]
fn the_sequence_the_standard_allows_succeeds_on_every_fmu() {
    for name in FMUS {
        let fmu = open(name);
        let outputs = real_vrs(&fmu, Some("output"));
        let inst = fmu.instantiate(name, None).unwrap();
        for round in 0..2 {
            assert!(
                inst.raw_setup(0.0, Some(100.0)) <= 1,
                "{name}: setup, round {round}"
            );
            assert!(inst.raw_mode(0) <= 1, "{name}: enter");
            assert!(inst.raw_mode(1) <= 1, "{name}: exit");
            for k in 0..10 {
                assert!(inst.raw_do_step(k as f64, 1.0) <= 1, "{name}: step {k}");
                let (st, out) = inst.raw_get_real(&outputs, false);
                assert!(
                    st <= 1 && out.iter().all(|x| x.is_finite()),
                    "{name}: outputs {out:?}"
                );
            }
            assert!(inst.raw_mode(2) <= 1, "{name}: terminate");
            assert!(inst.raw_reset() <= 1, "{name}: reset");
        }
    }
}

/// Every Real parameter and input of every FMU fed NaN, ±inf, ±1e300 and
/// −1: refused with a message (at fmi2SetReal or at initialization), or run
/// over the whole NEDC (the default cycle, 1180 s) with every Real output
/// finite, the plants' ledger closed and their machine setpoints counted as
/// clamped, and the controllers counting unusable inputs.
#[test]
fn bad_values_in_every_parameter_and_input_are_refused_or_survived() {
    use fmu_master::fmu::Value;
    use fmu_master::schema::VariableKind;
    let bad = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e300,
        -1e300,
        -1.0,
    ];
    let mut refused = 0;
    let mut survived = 0;
    for name in FMUS {
        let fmu = open(name);
        let vars = &fmu.md.model_variables.variables;
        let outputs = real_vrs(&fmu, Some("output"));
        let residual = fmu.variable("ledger.residual").map(|(_, v)| v.clone());
        let bad_count = fmu.variable("bad_input_count").map(|(_, v)| v.clone());
        let clamp_count = fmu.variable("clamp_count").map(|(_, v)| v.clone());
        let unmet = fmu.variable("ledger.E_unmet").map(|(_, v)| v.clone());
        for var in vars.iter().filter(|v| {
            matches!(v.kind, VariableKind::Real(_))
                && (v.causality == "parameter" || v.causality == "input")
        }) {
            for &x in &bad {
                let inst = fmu.instantiate(name, None).unwrap();
                inst.setup_experiment(0.0, None).unwrap();
                let what = format!("{name}.{} = {x:e}", var.name);
                if inst.set(var, &Value::Real(x)).is_err()
                    || inst.enter_initialization_mode().is_err()
                    || inst.exit_initialization_mode().is_err()
                {
                    let log = inst.log();
                    assert!(
                        log.iter().any(|r| r.status >= 3 && !r.message.is_empty()),
                        "{what}: refused without a message"
                    );
                    refused += 1;
                    continue;
                }
                for k in 0..1180 {
                    if var.causality == "input" {
                        let _ = inst.set(var, &Value::Real(x));
                    }
                    assert!(
                        inst.raw_do_step(k as f64, 1.0) <= 1,
                        "{what}: step {k}: {:?}",
                        inst.log().last()
                    );
                }
                let (st, out) = inst.raw_get_real(&outputs, false);
                assert!(st <= 1, "{what}");
                for (vr, y) in outputs.iter().zip(&out) {
                    let n = &vars
                        .iter()
                        .find(|v| v.value_reference == *vr && v.causality == "output")
                        .unwrap()
                        .name;
                    assert!(y.is_finite(), "{what}: output {n} = {y}");
                }
                if let Some(r) = &residual {
                    let res = inst.get(r).unwrap().as_f64();
                    assert!(res < 1e-6, "{what}: ledger residual {res}");
                }
                if let Some(u) = &unmet {
                    let e = inst.get(u).unwrap().as_f64();
                    assert!(e.is_finite() && e >= 0.0, "{what}: unmet energy {e}");
                }
                let machine_setpoint = matches!(var.name.as_str(), "P_em1" | "P_em2");
                if let (Some(c), true) = (&clamp_count, machine_setpoint) {
                    if !x.is_finite() || x.abs() >= 1e300 {
                        assert!(inst.get(c).unwrap().as_f64() > 0.0, "{what}: not clamped");
                    }
                }
                if let (Some(c), "input") = (&bad_count, var.causality.as_str()) {
                    let usable = x.is_finite()
                        && !(var.name == "SOE" || var.name == "SOE_ref")
                        && (x >= 0.0 || !matches!(var.name.as_str(), "v" | "w_d"));
                    if !usable {
                        assert!(inst.get(c).unwrap().as_f64() > 0.0, "{what}: not counted");
                    }
                }
                survived += 1;
            }
        }
    }
    assert!(
        refused > 100 && survived > 100,
        "refused {refused}, survived {survived}"
    );
}
