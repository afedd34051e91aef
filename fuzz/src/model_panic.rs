//! A model panic on a crafted FMU state, let through to the layer's guard and reported once.
//!
//! Strict by default: a model panic fails the run (libFuzzer's hook aborts on it, and a harness
//! that sees the guard's fmi2Fatal fails too). `FUZZ_STRICT=0` lets such a panic reach the
//! layer's guard instead and notes it once, to look past it while exploring.

thread_local! {
    static CAUGHT_BY_THE_LAYER: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` letting a panic reach the layer's guard. libFuzzer's panic hook aborts on every
/// panic, caught or not, which is what every other call wants.
pub(crate) fn panics_caught_by_the_layer<T>(f: impl FnOnce() -> T) -> T {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !CAUGHT_BY_THE_LAYER.with(std::cell::Cell::get) {
                previous(info);
            }
        }));
    });
    CAUGHT_BY_THE_LAYER.with(|c| c.set(true));
    let result = f();
    CAUGHT_BY_THE_LAYER.with(|c| c.set(false));
    result
}

/// Whether a model panic while stepping a crafted state fails the run (see
/// [`crate::fmi2::deserialize`]): unless `FUZZ_STRICT=0`.
pub(crate) fn strict() -> bool {
    static STRICT: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *STRICT.get_or_init(|| std::env::var_os("FUZZ_STRICT").is_none_or(|v| v != "0"))
}

/// Prints the first caught model panic of the process, so that a run shows it once.
pub(crate) fn report_model_panic(messages: &[fmu_host::logger::Message]) {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let text = messages
            .iter()
            .map(|m| m.text.as_str())
            .collect::<Vec<_>>()
            .join("; ");
        eprintln!("note: a crafted state made the model panic, caught by the layer: {text}");
    });
}
