//! `documentation/index.html` of an FMU, written from its model description.

use model_description::schema::{ModelDescription, VariableKind};
use std::fmt::Write;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn type_and_start(kind: &VariableKind) -> (String, String, String) {
    match kind {
        VariableKind::Real(a) => (
            "Real".into(),
            a.unit.clone().unwrap_or_default(),
            a.start.map(|s| s.to_string()).unwrap_or_default(),
        ),
        VariableKind::Integer(a) => (
            "Integer".into(),
            String::new(),
            a.start.map(|s| s.to_string()).unwrap_or_default(),
        ),
        VariableKind::Boolean(a) => (
            "Boolean".into(),
            String::new(),
            a.start.map(|s| s.to_string()).unwrap_or_default(),
        ),
        VariableKind::String(a) => (
            "String".into(),
            String::new(),
            a.start
                .clone()
                .map(|s| format!("\"{s}\""))
                .unwrap_or_default(),
        ),
        VariableKind::Enumeration(a) => (
            format!("Enumeration {}", a.declared_type),
            String::new(),
            a.start.map(|s| s.to_string()).unwrap_or_default(),
        ),
    }
}

/// The page: description, capabilities, variables by causality, enumeration
/// types, an fmpy example and where the data comes from.
pub fn index_html(md: &ModelDescription, guid: &str) -> String {
    let id = md
        .co_simulation
        .as_ref()
        .map_or("", |c| c.model_identifier.as_str());
    let mut h = String::new();
    let w = &mut h;
    writeln!(
        w,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{id}</title>"
    )
    .unwrap();
    writeln!(w, "<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:.2em .5em;text-align:left;vertical-align:top}}code,pre{{background:#f4f4f4}}</style></head><body>").unwrap();
    writeln!(w, "<h1>{id}</h1>").unwrap();
    writeln!(w, "<p>{}</p>", esc(md.description.as_deref().unwrap_or(""))).unwrap();
    writeln!(w, "<p>FMI 2.0 co-simulation FMU, version {}, GUID <code>{guid}</code>. Binary for <code>linux64</code>. Variable communication step sizes, FMU state get/set and serialization are supported; inputs are held constant over a communication step.</p>",
        esc(md.version.as_deref().unwrap_or("?"))).unwrap();
    if let Some(d) = &md.default_experiment {
        writeln!(
            w,
            "<p>Default experiment: start {} s, stop {} s, step {} s.</p>",
            d.start_time.unwrap_or(0.0),
            d.stop_time.map_or("-".into(), |x| x.to_string()),
            d.step_size.map_or("-".into(), |x| x.to_string())
        )
        .unwrap();
    }
    for (causality, title) in [
        ("parameter", "Parameters"),
        ("calculatedParameter", "Calculated parameters"),
        ("input", "Inputs"),
        ("output", "Outputs"),
        ("local", "Local variables"),
    ] {
        let vars: Vec<_> = md
            .model_variables
            .variables
            .iter()
            .filter(|v| v.causality == causality)
            .collect();
        if vars.is_empty() {
            continue;
        }
        writeln!(w, "<h2>{title}</h2>\n<table><tr><th>name</th><th>type</th><th>unit</th><th>start</th><th>variability</th><th>value reference</th><th>description</th></tr>").unwrap();
        for v in vars {
            let (ty, unit, start) = type_and_start(&v.kind);
            writeln!(w, "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(&v.name), esc(&ty), esc(&unit), esc(&start), esc(&v.variability), v.value_reference,
                esc(v.description.as_deref().unwrap_or(""))).unwrap();
        }
        writeln!(w, "</table>").unwrap();
    }
    for t in &md.type_definitions.simple_types {
        let Some(e) = &t.enumeration else { continue };
        writeln!(w, "<h2>Enumeration {}</h2>\n<table><tr><th>value</th><th>name</th><th>description</th></tr>", esc(&t.name)).unwrap();
        for i in &e.items {
            writeln!(
                w,
                "<tr><td>{}</td><td><code>{}</code></td><td>{}</td></tr>",
                i.value,
                esc(&i.name),
                esc(i.description.as_deref().unwrap_or(""))
            )
            .unwrap();
        }
        writeln!(w, "</table>").unwrap();
    }
    let outputs: Vec<String> = md
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality == "output")
        .take(4)
        .map(|v| format!("'{}'", v.name))
        .collect();
    let stop = md
        .default_experiment
        .as_ref()
        .and_then(|d| d.stop_time)
        .unwrap_or(10.0);
    writeln!(w, "<h2>Running it with fmpy</h2>\n<pre>from fmpy import simulate_fmu\n\nresult = simulate_fmu('{id}.fmu', stop_time={stop}, output_interval=1.0,\n                      output=[{}])\nprint(result[-1])</pre>", outputs.join(", ")).unwrap();
    writeln!(w, "<p>Parameters are set with <code>start_values={{'name': value}}</code>. Every call that fails logs its reason through the FMI logger (category <code>logStatusError</code>); <code>debug_logging=True</code> enables the other categories.</p>").unwrap();
    writeln!(w, "<h2>Data and licences</h2>\n<p>The data in <code>resources/</code> (driving cycles and other tables) come with their sources and licence notes in <code>resources/PROVENANCE.md</code> and the licence files beside them.</p>").unwrap();
    writeln!(w, "</body></html>").unwrap();
    h
}
