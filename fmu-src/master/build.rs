//! Compiles the C shim that turns the FMUs' variadic logger calls into
//! formatted messages (Rust cannot define a C-variadic function on stable).
fn main() {
    println!("cargo:rerun-if-changed=c/logger.c");
    cc::Build::new()
        .file("c/logger.c")
        .compile("fmu_master_logger");
}
