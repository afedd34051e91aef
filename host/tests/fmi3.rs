//! The FMI 3.0 FMUs through the host's FMI 3.0 import: loading (and the failures a master must
//! report: a library without the fmi3 functions, the wrong version, a wrong instantiationToken),
//! refused calls carrying the FMU's message and leaving the instance as it was, what fmi3DoStep
//! reports, FMU states that continue bit for bit, the paper's loop equal to the FMI 2.0 FMUs'
//! bit for bit, and threads. The FMUs come from `fmu_host::packaged` (of either version);
//! a missing FMU fails the test with the command that builds it.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::path::PathBuf;

use fmu_host::fmi3::{self, binary_path, Instance, Library};
use fmu_host::{array_names, closed_loop, Causality, Error, Fmu, Status, Type, Variability, Version};

fn load(identifier: &str) -> Library {
    Library::load_packaged(identifier).unwrap_or_else(|e| panic!("{e}"))
}

fn load2(identifier: &str) -> fmu_host::fmi2::Library {
    fmu_host::fmi2::Library::load_packaged(identifier).unwrap_or_else(|e| panic!("{e}"))
}

/// A scratch directory laid out as an extracted FMI 3.0 FMU, removed at the end of the test.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("fmu-host3-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("binaries").join(fmi3::PLATFORM)).unwrap();
        Scratch(dir)
    }

    /// The plant's description and library copied in.
    fn plant(name: &str) -> Scratch {
        let s = Scratch::new(name);
        let from = load("DualArmPlant");
        let from = from.root();
        std::fs::copy(
            from.join("modelDescription.xml"),
            s.0.join("modelDescription.xml"),
        )
        .unwrap();
        std::fs::copy(
            binary_path(from, "DualArmPlant"),
            binary_path(&s.0, "DualArmPlant"),
        )
        .unwrap();
        s
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn the_fmus_load_with_time_first_and_the_fmi2_names_one_above() {
    for id in ["DualArmPlant", "DualArmController"] {
        let (lib, lib2) = (load(id), load2(id));
        assert!(lib.version().starts_with("3."), "{}", lib.version());
        assert!(!lib.instantiation_token().is_empty());
        assert_eq!(lib.model_name(), lib2.model_name());
        let time = &lib.variables()[0];
        assert_eq!((time.name.as_str(), time.vr), ("time", 0));
        assert_eq!((time.ty, time.causality), (Type::Real, Causality::Independent));
        assert_eq!(time.variability, Variability::Continuous);
        // The contract: the FMI 2.0 variable with value reference k has k + 1, same name, type
        // (Real as Float64, Integer as Int32), causality and start value.
        assert_eq!(lib.variables().len(), lib2.variables().len() + 1);
        for v2 in lib2.variables() {
            let v3 = lib
                .variable(&v2.name)
                .unwrap_or_else(|| panic!("{id}: no {}", v2.name));
            assert_eq!(v3.vr, v2.vr + 1, "{id}: {}", v2.name);
            assert_eq!((v3.ty, v3.causality), (v2.ty, v2.causality), "{id}: {}", v2.name);
            assert_eq!(v3.start, v2.start, "{id}: {}", v2.name);
        }
    }
}

#[test]
fn the_law_items_are_those_of_the_fmi2_controller() {
    let (lib, lib2) = (load("DualArmController"), load2("DualArmController"));
    let ty = lib.declared_type("law").unwrap().to_string();
    let items = &lib.enumeration_type(&ty).unwrap().items;
    let names: Vec<&str> = items.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["PID", "SMC", "SMC_sign"]);
    for (name, value) in items {
        assert_eq!(i64::from(lib2.variable_item("law", name).unwrap()), *value);
    }
    let e = lib.variable_item("law", "LQR").unwrap_err().to_string();
    assert!(e.contains("PID, SMC, SMC_sign"), "{e}");
    assert!(lib.variable_item("Kp[1]", "PID").is_err());
}

#[test]
fn an_fmu_and_its_directory_load_alike_and_the_directory_goes_with_the_last_user() {
    let lib = load("DualArmPlant");
    let scratch = Scratch::plant("dir");
    let from_dir = Library::load(&scratch.0).unwrap();
    assert_eq!(from_dir.instantiation_token(), lib.instantiation_token());
    // Alike: the same description, and the same values of every variable after
    // initialization and after each step, bit for bit.
    assert_eq!(from_dir.description(), lib.description());
    assert_eq!(from_dir.variables(), lib.variables());
    assert_eq!(trajectory(&from_dir), trajectory(&lib));

    let root = lib.root().to_path_buf();
    let inst = lib.instantiate("p").unwrap();
    drop(lib);
    assert!(root.exists(), "removed while an instance uses it");
    drop(inst);
    assert!(!root.exists());
}

/// Every Float64, Int32, Int64 (the Enumerations) and Boolean value of an instance, by name,
/// Float64s as their bits (the plant has no other type to read).
fn values(lib: &Library, inst: &mut Instance) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for v in lib.variables() {
        let value = match v.ty {
            Type::Real => format!("{:016x}", inst.get_float64(&[v.vr]).unwrap()[0].to_bits()),
            Type::Integer => inst.get_int32(&[v.vr]).unwrap()[0].to_string(),
            Type::Enumeration => inst.get_int64(&[v.vr]).unwrap()[0].to_string(),
            Type::Boolean => inst.get_boolean(&[v.vr]).unwrap()[0].to_string(),
            Type::String | Type::Other => continue,
        };
        out.push((v.name.clone(), value));
    }
    out
}

/// Every value after initialization and after each of 20 steps of 1 ms, the torques on.
fn trajectory(lib: &Library) -> Vec<Vec<(String, String)>> {
    let u = lib.vrs(&["u[1]", "u[2]", "u[3]", "u[4]"]).unwrap();
    let mut inst = lib.instantiate("p").unwrap();
    inst.initialize(0.0, None).unwrap();
    let mut out = vec![values(lib, &mut inst)];
    for k in 0..20 {
        inst.set_float64(&u, &[2.0, -1.0, 0.5, -0.25]).unwrap();
        inst.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
        out.push(values(lib, &mut inst));
    }
    assert!(out.len() == 21 && out[0].len() > 40, "{} values", out[0].len());
    assert_ne!(out[0], out[20], "the steps moved nothing");
    out
}

#[test]
fn each_version_refuses_the_other_naming_the_right_loader() {
    let e = fmu_host::fmi2::Library::load(fmu_host::packaged(Version::Fmi3, "DualArmPlant").unwrap())
        .err()
        .unwrap();
    assert!(e.to_string().contains("fmu_host::fmi3::Library"), "{e}");
    let e = Library::load(fmu_host::packaged(Version::Fmi2, "DualArmPlant").unwrap())
        .err()
        .unwrap();
    assert!(e.to_string().contains("fmu_host::fmi2::Library"), "{e}");
    let v = |p: PathBuf| fmu_host::fmi_version(p).unwrap();
    assert_eq!(
        v(fmu_host::packaged(Version::Fmi3, "DualArmPlant").unwrap()),
        fmu_host::Version::Fmi3
    );
    assert_eq!(
        v(fmu_host::packaged(Version::Fmi2, "DualArmPlant").unwrap()),
        fmu_host::Version::Fmi2
    );
}

// Linux only: it borrows the C library the test runs with from /proc/self/maps.
#[cfg(target_os = "linux")]
#[test]
fn a_library_without_the_fmi3_functions_is_refused_with_their_names() {
    let maps = std::fs::read_to_string("/proc/self/maps").unwrap();
    let libc = maps
        .lines()
        .filter_map(|l| l.split_whitespace().nth(5))
        .find(|p| {
            std::path::Path::new(p)
                .file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("libc.so"))
        })
        .expect("libc in /proc/self/maps");
    let scratch = Scratch::plant("nosymbols");
    let so = binary_path(&scratch.0, "DualArmPlant");
    std::fs::remove_file(&so).unwrap();
    std::os::unix::fs::symlink(libc, &so).unwrap();
    let Err(Error::Load(e)) = Library::load(&scratch.0) else {
        panic!("loaded a library without FMI 3.0 functions")
    };
    let n = fmi3::ffi::Functions::NAMES.len();
    assert!(
        e.contains(&format!("{n} of the {n} FMI 3.0 functions missing")),
        "{e}"
    );
    assert!(e.contains("fmi3GetVersion") && e.contains("fmi3DoStep"), "{e}");
}

#[test]
fn a_wrong_instantiation_token_fails_with_the_fmu_s_message() {
    let scratch = Scratch::plant("token");
    let xml_path = scratch.0.join("modelDescription.xml");
    let xml = std::fs::read_to_string(&xml_path).unwrap();
    let token = load("DualArmPlant").instantiation_token().to_string();
    let wrong = "{00000000-0000-0000-0000-000000000000}";
    std::fs::write(&xml_path, xml.replace(&token, wrong)).unwrap();
    let Err(Error::Call {
        function,
        status,
        messages,
    }) = Library::load(&scratch.0).unwrap().instantiate("p")
    else {
        panic!("instantiated with a wrong instantiationToken")
    };
    assert_eq!((function, status), ("fmi3InstantiateCoSimulation", Status::Error));
    assert!(
        messages
            .iter()
            .any(|m| m.contains("wrong instantiationToken") && m.contains(wrong)),
        "{messages:?}"
    );
}

/// The instance's FMU state, serialized: what a refused call must leave alone.
fn snapshot(inst: &mut Instance) -> Vec<u8> {
    let state = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&state).unwrap();
    inst.free_fmu_state(state).unwrap();
    bytes
}

/// Asserts that `call` is refused with fmi3Error and a logged message holding every one of
/// `words`, and that the instance's state is what it was before.
fn refused<T: std::fmt::Debug>(
    inst: &mut Instance,
    words: &[&str],
    call: impl FnOnce(&mut Instance) -> fmu_host::Result<T>,
) {
    let before = snapshot(inst);
    let e = call(inst).expect_err("the call was accepted");
    common::assert_refused(&e, words);
    assert_eq!(
        snapshot(inst),
        before,
        "a refused call changed the instance ({e})"
    );
}

#[test]
fn refused_calls_carry_the_fmu_s_message_and_change_nothing() {
    let lib = load("DualArmController");
    let mut inst = lib.instantiate("controller").unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    let law = lib.vrs(&["law"]).unwrap();
    refused(&mut inst, &["99"], |i| i.set_int64(&law, &[99]));
    refused(&mut inst, &["999999"], |i| i.get_float64(&[999_999]));
    refused(
        &mut inst,
        &["illegal call sequence in state Initialization Mode"],
        |i| i.do_step(0.0, 1e-3),
    );
    inst.exit_initialization_mode().unwrap();
    // `time` is the independent variable: fmi3Set* may not write it (3.0.2, 2.4.7.4).
    refused(&mut inst, &["time"], |i| i.set_float64(&[0], &[1.0]));
    refused(&mut inst, &["illegal call sequence in state Step Mode"], |i| {
        i.exit_initialization_mode()
    });
    let e = inst.set_float64(&[1, 2], &[0.0]).unwrap_err();
    assert!(matches!(e, Error::Usage(_)));
    inst.do_step(0.0, 1e-3).unwrap();
    assert!(
        inst.environment().anomalies().is_empty(),
        "{:?}",
        inst.environment().anomalies()
    );
}

#[test]
fn do_step_reports_the_time_reached_and_no_event() {
    let lib = load("DualArmPlant");
    let mut inst = lib.instantiate("plant").unwrap();
    inst.initialize(0.0, Some(1.0)).unwrap();
    let mut t = 0.0;
    for h in [1e-3, 2.5e-4, 1e-2] {
        let step = inst.do_step(t, h).unwrap();
        t += h;
        assert_eq!(step.last_successful_time, t);
        assert!(!step.event_handling_needed && !step.terminate_simulation && !step.early_return);
        assert_eq!(inst.get_float64(&[0]).unwrap(), [t], "time after the step");
    }
}

/// `steps` steps of the plant with fixed torques, its Float64 outputs (as bits) after each.
fn trace(inst: &mut Instance, lib: &Library, from: usize, steps: usize) -> Vec<Vec<u64>> {
    const H: f64 = 1e-3;
    let (u, outs) = (lib.vrs(&array_names("u", 4)).unwrap(), lib.outputs(Type::Real));
    (from..from + steps)
        .map(|k| {
            inst.set_float64(&u, &[20.0, -5.0, 15.0, 3.0]).unwrap();
            inst.do_step(k as f64 * H, H).unwrap();
            inst.get_float64(&outs)
                .unwrap()
                .iter()
                .map(|x| x.to_bits())
                .collect()
        })
        .collect()
}

#[test]
fn a_restored_state_continues_bit_for_bit_also_in_another_instance() {
    let lib = load("DualArmPlant");
    let mut a = lib.instantiate("a").unwrap();
    a.initialize(0.0, None).unwrap();
    trace(&mut a, &lib, 0, 300);
    let state = a.get_fmu_state().unwrap();
    let first = trace(&mut a, &lib, 300, 500);
    a.set_fmu_state(&state).unwrap();
    assert_eq!(trace(&mut a, &lib, 300, 500), first, "set state");

    let bytes = a.serialize_fmu_state(&state).unwrap();
    let mut b = lib.instantiate("b").unwrap();
    b.initialize(0.0, None).unwrap();
    assert!(
        matches!(b.set_fmu_state(&state), Err(Error::Usage(_))),
        "a state of another instance"
    );
    let copy = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&copy).unwrap();
    assert_eq!(
        trace(&mut b, &lib, 300, 500),
        first,
        "deserialized into another instance"
    );
    a.update_fmu_state(&state).unwrap();
    a.free_fmu_state(state).unwrap();
    assert_eq!((a.live_fmu_states(), b.live_fmu_states()), (0, 1));
}

const LOOP_STEPS: usize = 3000;

/// The paper's loop for `law`, every output of both FMUs at every step, as bits.
fn paper_loop<P: Fmu, C: Fmu>(plant: &P, ctrl: &C, law: &str) -> Vec<u64> {
    let mut bits = Vec::new();
    closed_loop::run(plant, ctrl, law, LOOP_STEPS, facts::PAPER_STEP, |p, c| {
        bits.extend(p.iter().chain(c).map(|x| x.to_bits()))
    })
    .unwrap_or_else(|e| panic!("{law}: {e}"));
    bits
}

#[test]
fn the_paper_loop_gives_the_fmi2_outputs_bit_for_bit_with_the_same_names() {
    let (plant, ctrl) = (load("DualArmPlant"), load("DualArmController"));
    let (plant2, ctrl2) = (load2("DualArmPlant"), load2("DualArmController"));
    let names = |vars: &[fmu_host::Variable]| -> Vec<String> {
        vars.iter()
            .filter(|v| v.causality == Causality::Output && v.ty == Type::Real)
            .map(|v| v.name.clone())
            .collect()
    };
    assert_eq!(names(plant.variables()), names(plant2.variables()));
    assert_eq!(names(ctrl.variables()), names(ctrl2.variables()));
    for law in ["PID", "SMC", "SMC_sign"] {
        let three = paper_loop(&plant, &ctrl, law);
        let two = paper_loop(&plant2, &ctrl2, law);
        assert_eq!(three.len(), two.len());
        let differing = three.iter().zip(&two).filter(|(a, b)| a != b).count();
        assert_eq!(differing, 0, "{law}: {differing} of {} values differ", two.len());
        // A mixed pair runs too and gives the same.
        assert!(
            paper_loop(&plant, &ctrl2, law) == two,
            "{law}: FMI 3.0 plant, FMI 2.0 controller"
        );
    }
}

#[test]
fn threads_with_their_own_instances_give_the_serial_results() {
    let (plant, ctrl) = (load("DualArmPlant"), load("DualArmController"));
    let serial = paper_loop(&plant, &ctrl, "SMC");
    let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|_| s.spawn(|| paper_loop(&plant, &ctrl, "SMC")))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, p) in parallel.iter().enumerate() {
        assert!(*p == serial, "thread {i} differs from the serial run");
    }
}
