//! Model Exchange through the host, in both FMI versions: the ME functions are loaded exactly
//! when the modelDescription declares `<ModelExchange>` (a declared interface whose functions
//! the library lacks fails to load, naming them, as the library's own symbol table says), an ME
//! call without it is the host's usage error, and an FMU that declares ME runs its life cycle
//! under the host's Euler with a wrong count of states refused and the instance unchanged.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::path::{Path, PathBuf};

use common::assert_refused;
use fmu_host::euler::Euler;
use fmu_host::{Error, Fmu, ModelExchange, Slave};

/// A scratch directory holding an FMU's binary and an edited modelDescription.xml, removed at
/// the end of the test.
struct Scratch(PathBuf);

impl Scratch {
    /// `lib`'s FMU, its binary at `binary` (relative to the root) and `xml` as its description.
    fn new(name: &str, lib_root: &Path, binary: &Path, xml: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("fmu-host-me-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join(binary).parent().unwrap()).unwrap();
        std::fs::copy(lib_root.join(binary), dir.join(binary)).unwrap();
        std::fs::write(dir.join("modelDescription.xml"), xml).unwrap();
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `xml` without its `<ModelExchange>` element.
fn without_me(xml: &str) -> String {
    let Some(start) = xml.find("<ModelExchange") else {
        return xml.to_string();
    };
    let close = start + xml[start..].find('>').unwrap();
    let end = if xml.as_bytes()[close - 1] == b'/' {
        close + 1
    } else {
        let tag = "</ModelExchange>";
        start + xml[start..].find(tag).unwrap() + tag.len()
    };
    format!("{}{}", &xml[..start], &xml[end..])
}

/// `xml` with a `<ModelExchange>` of the CoSimulation's modelIdentifier `id`, if it had none.
fn with_me(xml: &str, id: &str) -> String {
    if xml.contains("<ModelExchange") {
        return xml.to_string();
    }
    let at = xml.find("<CoSimulation").unwrap();
    format!(
        r#"{}<ModelExchange modelIdentifier="{id}"/>{}"#,
        &xml[..at],
        &xml[at..]
    )
}

/// The names of `names` that the shared library at `binary` does not export, by its own
/// symbol table.
fn not_exported(binary: &Path, names: &[&str]) -> Vec<String> {
    // SAFETY: the FMU's library, loaded to look up symbols only.
    let lib = unsafe { libloading::Library::new(binary) }.unwrap();
    names
        .iter()
        .filter(|n| unsafe { lib.get::<*const ()>(n.as_bytes()) }.is_err())
        .map(|n| n.to_string())
        .collect()
}

/// The checks, for the packaged FMU `id` of one version.
fn declared_me_needs_every_me_function<L: Fmu>(id: &str, root: &Path, binary: &Path, names: &[&str]) {
    let xml = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
    let scratch = Scratch::new(&format!("{id}-declared"), root, binary, &with_me(&xml, id));
    let missing = not_exported(&root.join(binary), names);
    match L::load(&scratch.0) {
        Ok(loaded) => {
            assert!(missing.is_empty(), "loaded although {missing:?} are missing");
            assert!(loaded.has_model_exchange());
        }
        Err(Error::Load(e)) => {
            assert!(
                !missing.is_empty(),
                "refused although every ME function is there: {e}"
            );
            assert!(
                e.contains(&format!("{} of the {} ", missing.len(), names.len())),
                "{e}"
            );
            for m in &missing {
                assert!(e.contains(m.as_str()), "{e} does not name {m}");
            }
        }
        Err(e) => panic!("{e}"),
    }
}

fn undeclared_me_is_not_loaded<L: Fmu>(id: &str, root: &Path, binary: &Path) {
    let xml = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
    let scratch = Scratch::new(&format!("{id}-undeclared"), root, binary, &without_me(&xml));
    let lib = L::load(&scratch.0).unwrap();
    assert!(!lib.has_model_exchange());
    let Err(Error::Usage(e)) = lib.instantiate_model_exchange("me") else {
        panic!("an ME instance of an FMU without <ModelExchange>")
    };
    assert!(e.contains("<ModelExchange>"), "{e}");
    // A Co-Simulation instance: ME calls are the host's usage errors, CS runs as before.
    let mut inst = lib.instantiate("cs").unwrap();
    inst.initialize(0.0, None).unwrap();
    let Err(Error::Usage(e)) = inst.set_time(0.5) else {
        panic!("SetTime without <ModelExchange> went to the FMU")
    };
    assert!(e.contains("SetTime") && e.contains("<ModelExchange>"), "{e}");
    inst.do_step(0.0, 1e-3).unwrap();
}

fn me_life_cycle<L: Fmu>(lib: &L) {
    if !lib.has_model_exchange() {
        let Err(Error::Usage(_)) = lib.instantiate_model_exchange("me") else {
            panic!("an ME instance of an FMU without <ModelExchange>")
        };
        return;
    }
    let mut inst = lib.instantiate_model_exchange("me").unwrap();
    let mut euler = Euler::initialize(&mut inst, 0.0, Some(1.0)).unwrap();
    // To 0.02 s in steps of 1e-4 s, cut short at the FMU's time events.
    let mut steps = 0;
    while euler.time < 0.02 && steps < 1000 {
        euler.step(&mut inst, 1e-4).unwrap();
        steps += 1;
    }
    assert!(
        euler.time >= 0.02 && euler.x.iter().all(|x| x.is_finite()),
        "{steps} steps: {euler:?}"
    );
    let outs = lib.outputs(fmu_host::Type::Real);
    let before = (euler.x.clone(), inst.get_real(&outs).unwrap());
    let too_many = vec![0.0; euler.x.len() + 1];
    assert_refused(&inst.set_continuous_states(&too_many).unwrap_err(), &[]);
    let mut x = vec![f64::NAN; euler.x.len()];
    if !x.is_empty() {
        inst.get_continuous_states(&mut x).unwrap();
    }
    // Unchanged, bit for bit.
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&x), bits(&before.0));
    assert_eq!(bits(&inst.get_real(&outs).unwrap()), bits(&before.1));
    assert!(
        inst.do_step(euler.time, 1e-4).is_err(),
        "DoStep on an ME instance"
    );
    inst.terminate().unwrap();
}

macro_rules! version {
    ($module:ident, $version:ident) => {
        mod $module {
            use super::*;
            use fmu_host::$version::{binary_path, Library, MeFunctions};

            fn check(id: &str) {
                let lib = Library::load_packaged(id).unwrap_or_else(|e| panic!("{e}"));
                let root = lib.root().to_path_buf();
                let binary = binary_path(&root, id)
                    .strip_prefix(&root)
                    .unwrap()
                    .to_path_buf();
                declared_me_needs_every_me_function::<Library>(id, &root, &binary, MeFunctions::NAMES);
                undeclared_me_is_not_loaded::<Library>(id, &root, &binary);
                me_life_cycle(&lib);
            }

            #[test]
            fn the_plant() {
                check("DualArmPlant");
            }

            #[test]
            fn the_controller() {
                check("DualArmController");
            }
        }
    };
}

version!(fmi2, fmi2);
version!(fmi3, fmi3);
