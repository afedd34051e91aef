//! The closed loop's per-step calls allocate nothing: a counting global allocator around the
//! paper's call sequence (plant fmi2SetReal, fmi2SetBoolean, fmi2DoStep, fmi2GetReal, controller
//! fmi2SetReal, fmi2DoStep, fmi2GetReal, fmi2GetBoolean) through `fmi2::api`, the code behind the
//! C symbols, over a whole 5 s run (grasp and load-mass step included) for each law. Messages of
//! disabled log categories must not be formatted either: with logCalls on, the same loop does
//! allocate, which shows that the counter sees formatting.

// Test code: a failed unwrap or a panic is a failed test.
#![allow(clippy::unwrap_used, clippy::panic)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr::null_mut;

use fmi2::api;
use fmi2::ffi::{Boolean, CallbackFunctions, Component, Status, CO_SIMULATION, FALSE, TRUE};
use fmi2::{Fmu, Model};
use fmu_controller::{Controller, Law};
use fmu_plant::Plant;

/// Counts the allocations of the current thread, so that the test harness's other threads do
/// not disturb the count.
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

// SAFETY: forwards to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: forwarded contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

static PLANT: Fmu<Plant> = Fmu::identified_by(fmi2::description::guid::<Plant>);
static CONTROLLER: Fmu<Controller> = Fmu::identified_by(fmi2::description::guid::<Controller>);

fn vr<M: Model>(name: &str) -> u32 {
    M::variables()
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}")) as u32
}

fn vrs<M: Model>(names: &[String]) -> Vec<u32> {
    names.iter().map(|n| vr::<M>(n)).collect()
}

fn names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|j| format!("{prefix}[{j}]")).collect()
}

fn check(status: Status, what: &str) {
    assert_eq!(status, Status::Ok, "{what}");
}

unsafe fn instantiate<M: Model>(fmu: &'static Fmu<M>, name: &str) -> Component {
    let name = CString::new(name).unwrap();
    let guid = CString::new(fmu.guid().unwrap()).unwrap();
    let callbacks = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    // SAFETY: valid strings and callbacks.
    let c = unsafe {
        api::instantiate::<M>(
            fmu,
            name.as_ptr(),
            CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            FALSE,
            FALSE,
        )
    };
    assert!(!c.is_null());
    c
}

/// The closed loop of master.py for `steps` steps of `h` with the controller's `law`; returns
/// the allocations made by the steps after the first `warm_up` ones.
fn closed_loop(law: Law, steps: u64, warm_up: u64, log_calls: bool) -> u64 {
    let h = 1e-4;
    let measurements = [names("theta", 4), names("omega", 4)].concat();
    let p_out = vrs::<Plant>(
        &[
            measurements.clone(),
            [
                "tip1.x", "tip1.y", "tip2.x", "tip2.y", "load.x", "load.y", "load.m", "F1", "F2", "Fs_y",
            ]
            .map(String::from)
            .to_vec(),
            names("w", 4),
        ]
        .concat(),
    );
    let c_in = vrs::<Controller>(&measurements);
    let c_out = vrs::<Controller>(
        &[
            names("u", 4),
            names("theta_ref", 4),
            names("omega_ref", 4),
            names("e", 4),
            names("ise_e", 4),
            names("ise_u", 4),
            vec!["load_ref.x".into(), "load_ref.y".into()],
        ]
        .concat(),
    );
    let p_u = vrs::<Plant>(&names("u", 4));
    let p_grasp = [vr::<Plant>("grasp")];
    let c_grasp = [vr::<Controller>("grasp")];
    let law_vr = [vr::<Controller>("law")];
    let gamma = vrs::<Controller>(&names("Gamma", 4));
    let mut y = vec![0.0; p_out.len()];
    let mut u = vec![0.0; c_out.len()];
    let mut grasp: [Boolean; 1] = [FALSE];
    let log_calls_name = CString::new("logCalls").unwrap();
    let categories = [log_calls_name.as_ptr()];
    let mut counted = 0;
    // SAFETY: live instances, arrays as long as their value references.
    unsafe {
        let p = instantiate(&PLANT, "plant");
        let c = instantiate(&CONTROLLER, "controller");
        if log_calls {
            check(
                api::set_debug_logging::<Plant>(
                    fmi2::state::Function::SetDebugLogging,
                    p,
                    TRUE,
                    1,
                    categories.as_ptr(),
                ),
                "plant logging",
            );
            check(
                api::set_debug_logging::<Controller>(
                    fmi2::state::Function::SetDebugLogging,
                    c,
                    TRUE,
                    1,
                    categories.as_ptr(),
                ),
                "logging",
            );
        }
        check(
            api::setup_experiment::<Plant>(p, FALSE, 0.0, 0.0, TRUE, 5.0),
            "plant setup",
        );
        check(
            api::setup_experiment::<Controller>(c, FALSE, 0.0, 0.0, TRUE, 5.0),
            "setup",
        );
        check(api::enter_initialization_mode::<Plant>(p), "plant init");
        check(api::enter_initialization_mode::<Controller>(c), "init");
        check(
            api::set_integer::<Controller>(c, law_vr.as_ptr(), 1, &(law as i32)),
            "law",
        );
        let g = if law == Law::SmcSign { 70.0 } else { 1000.0 };
        check(
            api::set_real::<Controller>(c, gamma.as_ptr(), 4, [g; 4].as_ptr()),
            "Gamma",
        );
        check(
            api::exit_initialization_mode::<Plant>(fmi2::state::Function::ExitInitializationMode, p),
            "plant exit",
        );
        check(
            api::get_real::<Plant>(p, p_out.as_ptr(), p_out.len(), y.as_mut_ptr()),
            "get",
        );
        check(
            api::set_real::<Controller>(c, c_in.as_ptr(), 8, y.as_ptr()),
            "set",
        );
        check(
            api::exit_initialization_mode::<Controller>(fmi2::state::Function::ExitInitializationMode, c),
            "exit",
        );
        check(
            api::get_real::<Controller>(c, c_out.as_ptr(), c_out.len(), u.as_mut_ptr()),
            "get",
        );
        check(
            api::get_boolean::<Controller>(c, c_grasp.as_ptr(), 1, grasp.as_mut_ptr()),
            "get",
        );
        let mut before = allocations();
        for k in 0..steps {
            if k == warm_up {
                before = allocations();
            }
            let t = k as f64 * h;
            check(
                api::set_real::<Plant>(p, p_u.as_ptr(), 4, u.as_ptr()),
                "plant set u",
            );
            check(
                api::set_boolean::<Plant>(p, p_grasp.as_ptr(), 1, grasp.as_ptr()),
                "set grasp",
            );
            check(api::do_step::<Plant>(p, t, h, TRUE), "plant step");
            check(
                api::get_real::<Plant>(p, p_out.as_ptr(), p_out.len(), y.as_mut_ptr()),
                "get",
            );
            check(
                api::set_real::<Controller>(c, c_in.as_ptr(), 8, y.as_ptr()),
                "set",
            );
            check(api::do_step::<Controller>(c, t, h, TRUE), "controller step");
            check(
                api::get_real::<Controller>(c, c_out.as_ptr(), c_out.len(), u.as_mut_ptr()),
                "get",
            );
            check(
                api::get_boolean::<Controller>(c, c_grasp.as_ptr(), 1, grasp.as_mut_ptr()),
                "get",
            );
        }
        counted += allocations() - before;
        assert_eq!(grasp[0], TRUE, "the run reached the transport");
        api::free_instance::<Plant>(p);
        api::free_instance::<Controller>(c);
    }
    counted
}

#[test]
fn the_closed_loop_allocates_nothing_per_step() {
    for law in [Law::Pid, Law::Smc, Law::SmcSign] {
        let n = closed_loop(law, 50_000, 10, false);
        eprintln!("{law:?}: {n} allocations in 49,990 closed-loop steps");
        assert_eq!(n, 0, "{law:?}: {n} allocations in the steps");
    }
}

#[test]
fn messages_of_enabled_categories_are_formatted() {
    // logCalls on: fmi2DoStep formats "fmi2DoStep(...)" for each FMU, so the counter sees it.
    let n = closed_loop(Law::Smc, 25_000, 10, true);
    assert!(n >= 2 * 24_990, "{n} allocations with logCalls on");
}
