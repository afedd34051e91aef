//! Loading: from a `.fmu` and from a directory, and the failures a master must report clearly
//! (a library without the FMI functions, a description whose GUID does not match the binary).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

use fmu_host::fmi2::{binary_path, Library};
use fmu_host::{Error, Status};

fn plant() -> Library {
    Library::load_packaged("DualArmPlant").unwrap_or_else(|e| panic!("{e}"))
}

/// A scratch directory, removed at the end of the test.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("fmu-host-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("binaries").join(fmu_host::fmi2::PLATFORM)).unwrap();
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn copy_fmu(from: &Path, to: &Path) {
    std::fs::copy(from.join("modelDescription.xml"), to.join("modelDescription.xml")).unwrap();
    std::fs::copy(binary_path(from, "DualArmPlant"), binary_path(to, "DualArmPlant")).unwrap();
}

#[test]
fn a_fmu_and_its_extracted_directory_load_alike() {
    let lib = plant();
    assert_eq!(lib.version(), "2.0");
    assert_eq!(lib.types_platform(), "default");
    assert!(lib.vr("u[1]").is_some());
    assert_eq!(lib.vr("no such variable"), None);
    let scratch = Scratch::new("dir");
    copy_fmu(lib.root(), &scratch.0);
    let from_dir = Library::load(&scratch.0).unwrap();
    assert_eq!(from_dir.guid(), lib.guid());
    // Alike: the same description, and the same values of every variable after
    // initialization and after each step, bit for bit.
    assert_eq!(from_dir.description(), lib.description());
    assert_eq!(from_dir.variables(), lib.variables());
    assert_eq!(trajectory(&from_dir), trajectory(&lib));
}

/// Every Real, Integer (Enumeration too) and Boolean value of an instance, by name, Reals as
/// their bits (the plant has no String variable to read).
fn values(lib: &Library, inst: &mut fmu_host::fmi2::Instance) -> Vec<(String, String)> {
    use fmu_host::Type;
    let mut out = Vec::new();
    for v in lib.variables() {
        let value = match v.ty {
            Type::Real => format!("{:016x}", inst.get_real(&[v.vr]).unwrap()[0].to_bits()),
            Type::Integer | Type::Enumeration => inst.get_integer(&[v.vr]).unwrap()[0].to_string(),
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
        inst.set_real(&u, &[2.0, -1.0, 0.5, -0.25]).unwrap();
        inst.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
        out.push(values(lib, &mut inst));
    }
    assert!(out.len() == 21 && out[0].len() > 40, "{} values", out[0].len());
    assert_ne!(out[0], out[20], "the steps moved nothing");
    out
}

#[test]
fn the_extraction_directory_goes_with_the_last_user() {
    let lib = plant();
    let root = lib.root().to_path_buf();
    let inst = lib.instantiate("p").unwrap();
    drop(lib);
    assert!(root.exists(), "removed while an instance uses it");
    drop(inst);
    assert!(!root.exists());
}

// Linux only: it borrows the C library the test runs with from /proc/self/maps.
#[cfg(target_os = "linux")]
#[test]
fn a_library_without_the_fmi_functions_is_refused_with_their_names() {
    // Any shared library without fmi2* symbols: the C library this test runs with.
    let maps = std::fs::read_to_string("/proc/self/maps").unwrap();
    let libc = maps
        .lines()
        .filter_map(|l| l.split_whitespace().nth(5))
        .find(|p| {
            Path::new(p)
                .file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("libc.so"))
        })
        .expect("libc in /proc/self/maps");
    let scratch = Scratch::new("nosymbols");
    copy_fmu(plant().root(), &scratch.0);
    let so = binary_path(&scratch.0, "DualArmPlant");
    std::fs::remove_file(&so).unwrap();
    std::os::unix::fs::symlink(libc, &so).unwrap();
    let Err(Error::Load(e)) = Library::load(&scratch.0) else {
        panic!("loaded a library without FMI functions")
    };
    assert!(e.contains("34 of the 34 FMI 2.0 functions missing"), "{e}");
    assert!(
        e.contains("fmi2GetTypesPlatform") && e.contains("fmi2GetStringStatus"),
        "{e}"
    );
}

#[test]
fn a_wrong_guid_fails_with_the_fmu_s_message() {
    let scratch = Scratch::new("guid");
    copy_fmu(plant().root(), &scratch.0);
    let xml_path = scratch.0.join("modelDescription.xml");
    let xml = std::fs::read_to_string(&xml_path).unwrap();
    let guid = plant().guid().to_string();
    std::fs::write(
        &xml_path,
        xml.replace(&guid, "{00000000-0000-0000-0000-000000000000}"),
    )
    .unwrap();
    let lib = Library::load(&scratch.0).unwrap();
    let Err(Error::Call {
        function,
        status,
        messages,
    }) = lib.instantiate("p")
    else {
        panic!("instantiated with a wrong GUID")
    };
    assert_eq!((function, status), ("fmi2Instantiate", Status::Error));
    assert!(messages.iter().any(|m| m.contains("wrong GUID")), "{messages:?}");
}

#[test]
fn refused_calls_carry_the_fmu_s_messages() {
    let lib = plant();
    let mut inst = lib.instantiate("p").unwrap();
    let e = inst.do_step(0.0, 1e-3).unwrap_err();
    assert_eq!(e.status(), Some(Status::Error));
    assert!(e.to_string().contains("illegal call sequence"), "{e}");
    let e = inst.set_real(&[1, 2], &[0.0]).unwrap_err();
    assert!(matches!(e, Error::Usage(_)));
    assert!(inst.environment().anomalies().is_empty());
}

#[test]
fn fmu_states_belong_to_their_instance() {
    let lib = plant();
    let mut a = lib.instantiate("a").unwrap();
    let mut b = lib.instantiate("b").unwrap();
    a.initialize(0.0, None).unwrap();
    b.initialize(0.0, None).unwrap();
    let s = a.get_fmu_state().unwrap();
    assert!(matches!(b.set_fmu_state(&s), Err(Error::Usage(_))));
    let bytes = a.serialize_fmu_state(&s).unwrap();
    let copy = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&copy).unwrap();
    a.free_fmu_state(s).unwrap();
    assert_eq!(a.live_fmu_states(), 0);
    // `copy` is freed with `b`.
    assert_eq!(b.live_fmu_states(), 1);
}
