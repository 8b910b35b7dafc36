//! Reads every `modelDescription/*.xml`, checks it (`model_description::validate`)
//! and generates the Rust variable tables and GUIDs of the FMU binary, plus
//! the export of every fmi2 symbol for the models it lists.
//!
//! An XML `X.xml` must describe the model identifier `X`, and the crate must
//! define the model type `crate::<x_snake>::X` whose `Vars` are the generated
//! `crate::md::<x_snake>::Vars`; otherwise the build fails and names what is
//! missing (a variable the code uses but the XML lacks is a compile error
//! that names the field).

use std::fmt::Write;
use std::path::Path;

fn main() {
    let dir = Path::new("modelDescription");
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("modelDescription/ folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    files.sort();

    let mut tables = String::new();
    let mut models = Vec::new();
    let mut failures = Vec::new();
    for path in &files {
        println!("cargo:rerun-if-changed={}", path.display());
        let text =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let md = match model_description::parse(&text) {
            Ok(md) => md,
            Err(e) => {
                failures.push(format!("{}: {e}", path.display()));
                continue;
            }
        };
        if let Err(e) = model_description::validate(&md, &text) {
            for line in e.lines() {
                failures.push(format!("{}: {line}", path.display()));
            }
            continue;
        }
        let id = md
            .co_simulation
            .as_ref()
            .map(|c| c.model_identifier.clone())
            .unwrap_or_default();
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default();
        if stem != id {
            failures.push(format!(
                "{}: the file must be named after its modelIdentifier `{id}`",
                path.display()
            ));
            continue;
        }
        tables.push_str(&model_description::codegen::generate(
            &md,
            &model_description::guid_of(&text),
        ));
        models.push(id);
    }
    if !failures.is_empty() {
        for f in &failures {
            println!("cargo:warning={f}");
        }
        panic!("model descriptions are not valid:\n{}", failures.join("\n"));
    }

    let mut out = String::new();
    writeln!(
        out,
        "/// Generated from modelDescription/*.xml by build.rs."
    )
    .unwrap();
    writeln!(out, "pub mod md {{\n{tables}\n}}").unwrap();
    writeln!(
        out,
        "/// Model identifiers of every FMU this binary serves."
    )
    .unwrap();
    writeln!(
        out,
        "pub const MODEL_IDENTIFIERS: &[&str] = &[{}];",
        models
            .iter()
            .map(|m| format!("{m:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    )
    .unwrap();
    let paths: Vec<String> = models
        .iter()
        .map(|m| format!("crate::{}::{m}", model_description::codegen::module_name(m)))
        .collect();
    for (m, p) in models.iter().zip(&paths) {
        let module = model_description::codegen::module_name(m);
        writeln!(
            out,
            "const _: fn() = || {{ fn uses_generated_vars<M: ::fmi2_export::Model<Vars = crate::md::{module}::Vars>>() {{}} uses_generated_vars::<{p}>(); }};"
        )
        .unwrap();
    }
    writeln!(out, "::fmi2_export::export_fmi2!({});", paths.join(", ")).unwrap();
    let out_dir = std::env::var("OUT_DIR").expect("OUT_DIR");
    std::fs::write(Path::new(&out_dir).join("fmus.rs"), out).expect("write generated tables");
}
