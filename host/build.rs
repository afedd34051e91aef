//! Compiles the C logger: fmi2CallbackLogger is variadic, which stable Rust cannot define.

fn main() {
    println!("cargo:rerun-if-changed=src/fmi2/logger.c");
    cc::Build::new()
        .file("src/fmi2/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("fmu_host_logger");
}
