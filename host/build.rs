//! Compiles the C logger: fmi2CallbackLogger is variadic, which stable Rust cannot define.

fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("fmu_host_logger");
}
