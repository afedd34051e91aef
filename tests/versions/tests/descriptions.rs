//! The FMI 3.0 modelDescription of both real models, against the FMI 3.0.2 schema and their
//! FMI 2.0 description: here, where both layers are dependencies, as neither depends on the other.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

use fmu_controller::Controller;
use fmu_core::Model;
use fmu_plant::Plant;
use model_description::fmi2 as md2;
use model_description::fmi3::{self as v3, Variable};
use model_description::{Causality, Initial, Variability};

/// Both descriptions of `M`, read back from the XML text that the FMUs carry.
fn both<M: Model>() -> (md2::ModelDescription, v3::ModelDescription, String) {
    let xml2 = fmi2::description::model_description_xml::<M>().unwrap();
    let xml3 = fmi3::description::model_description_xml::<M>().unwrap();
    let md2 = md2::ModelDescription::from_xml(&xml2).unwrap();
    let md3 = v3::ModelDescription::from_xml(&xml3).unwrap();
    (md2, md3, xml3)
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The project's Python environment (`$DUALARM_VENV`, else `.venv` at the root), which
/// `scripts/test.sh` creates with fmpy and lxml.
fn python() -> PathBuf {
    let venv = std::env::var_os("DUALARM_VENV")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join(".venv"));
    let python = venv.join("bin").join("python");
    assert!(
        python.is_file(),
        "no Python environment at {} (scripts/test.sh creates it; or set DUALARM_VENV)",
        venv.display()
    );
    python
}

/// Reads each file with fmpy's FMI 3.0 reader, which validates it against fmpy's copy of the
/// FMI 3.0 schema and then checks the variables.
const VALIDATE: &str = r#"
import sys
from fmpy.model_description import read_model_description
for path in sys.argv[1:]:
    md = read_model_description(path, validate=True)
    assert md.fmiVersion == "3.0", md.fmiVersion
    print(path, "valid,", len(md.modelVariables), "variables")
"#;

#[test]
fn xml_of_both_models_validates_against_the_fmi_3_0_2_schema() {
    let dir = std::env::temp_dir().join(format!("fmi3-description-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let files = [
        (
            "DualArmPlant.xml",
            fmi3::description::model_description_xml::<Plant>(),
        ),
        (
            "DualArmController.xml",
            fmi3::description::model_description_xml::<Controller>(),
        ),
    ];
    let mut paths = Vec::new();
    for (name, xml) in files {
        let path = dir.join(name);
        std::fs::write(&path, xml.unwrap()).unwrap();
        paths.push(path);
    }
    let out = Command::new(python())
        .args(["-c", VALIDATE])
        .args(&paths)
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(stdout.matches(" valid, ").count(), 2, "{stdout}");
}

/// Name, type, start, unit, display unit and min of an FMI 2.0 variable, in FMI 3.0 terms.
fn expected_kind(
    kind: &md2::VariableKind,
) -> (
    &'static str,
    Option<String>,
    Option<&str>,
    Option<&str>,
    Option<f64>,
) {
    match kind {
        md2::VariableKind::Real(a) => (
            "Float64",
            a.start.map(|s| s.to_string()),
            a.unit.as_deref(),
            a.display_unit.as_deref(),
            a.min,
        ),
        md2::VariableKind::Integer(a) => ("Int32", a.start.map(|s| s.to_string()), None, None, None),
        md2::VariableKind::Boolean(a) => ("Boolean", a.start.map(|s| s.to_string()), None, None, None),
        md2::VariableKind::Enumeration(a) => {
            ("Enumeration", a.start.map(|s| s.to_string()), None, None, None)
        }
        md2::VariableKind::String(_) => panic!("no String variables in these models"),
    }
}

/// The same facts of an FMI 3.0 variable.
fn actual_kind(
    v: &Variable,
) -> (
    &'static str,
    Option<String>,
    Option<&str>,
    Option<&str>,
    Option<f64>,
) {
    let start = match v {
        Variable::Float64(a) => a.start.map(|s| s.to_string()),
        Variable::Int32(a) => a.start.map(|s| s.to_string()),
        Variable::Boolean(a) => a.start.map(|s| s.to_string()),
        Variable::Enumeration(a) => a.start.map(|s| s.to_string()),
    };
    match v {
        Variable::Float64(a) => (
            v.type_name(),
            start,
            a.unit.as_deref(),
            a.display_unit.as_deref(),
            a.min,
        ),
        _ => (v.type_name(), start, None, None, None),
    }
}

fn every_fmi2_variable_is_here_with_its_value_reference_plus_one<M: Model>() {
    let (md2, md3, _) = both::<M>();
    let vars2 = &md2.model_variables.variables;
    let vars3 = &md3.model_variables.variables;
    assert_eq!(vars3.len(), vars2.len() + 1, "time and the table's variables");
    for v2 in vars2 {
        let found: Vec<&Variable> = vars3.iter().filter(|v| v.name() == v2.name).collect();
        assert_eq!(found.len(), 1, "{} once in the FMI 3.0 description", v2.name);
        let v3 = found[0];
        assert_eq!(v3.value_reference(), v2.value_reference + 1, "{}", v2.name);
        assert_eq!(v3.description(), v2.description.as_deref(), "{}", v2.name);
        assert_eq!(v3.causality(), v2.causality, "{}", v2.name);
        assert_eq!(v3.variability(), v2.variability, "{}", v2.name);
        assert_eq!(v3.initial(), v2.initial, "{}", v2.name);
        assert_eq!(actual_kind(v3), expected_kind(&v2.kind), "{}", v2.name);
        if let (Variable::Enumeration(e3), md2::VariableKind::Enumeration(e2)) = (v3, &v2.kind) {
            assert_eq!(e3.declared_type, e2.declared_type);
        }
    }
    // Every unit a variable names is defined, in both, alike.
    assert_eq!(md3.unit_definitions, md2.unit_definitions);
}

fn time_is_the_only_independent_variable<M: Model>() {
    let (_, md3, _) = both::<M>();
    let independent: Vec<&Variable> = md3
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality() == Some(Causality::Independent))
        .collect();
    assert_eq!(independent.len(), 1);
    let Variable::Float64(time) = independent[0] else {
        panic!("time is a Float64")
    };
    assert_eq!(time.name, "time");
    assert_eq!(time.value_reference, fmi3::dialect::TIME);
    assert_eq!(time.variability, Some(Variability::Continuous));
    // FMI 3.0.2, 2.4.7.5: no start and no initial for the independent variable.
    assert_eq!((time.start, time.initial), (None, None));
    assert_eq!(
        md3.model_variables.variables[0].name(),
        "time",
        "time comes first"
    );
}

fn value_references_are_unique_and_in_table_order<M: Model>() {
    let (_, md3, _) = both::<M>();
    let vrs: Vec<u32> = md3
        .model_variables
        .variables
        .iter()
        .map(Variable::value_reference)
        .collect();
    let expected: Vec<u32> = (0..vrs.len() as u32).collect();
    assert_eq!(vrs, expected);
}

fn model_structure_is_that_of_fmi_2_0_by_value_reference<M: Model>() {
    let (md2, md3, _) = both::<M>();
    let outputs: Vec<u32> = md3
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality() == Some(Causality::Output))
        .map(Variable::value_reference)
        .collect();
    assert!(!outputs.is_empty());
    let listed: Vec<u32> = md3
        .model_structure
        .outputs
        .iter()
        .map(|u| u.value_reference)
        .collect();
    assert_eq!(listed, outputs, "every output, once, in order");
    // The dependencies between events (Model Exchange) are FMI 2.0's, index for value reference.
    let outputs2 = md2.model_structure.outputs.unwrap().unknowns;
    assert_eq!(md3.model_structure.outputs.len(), outputs2.len());
    for (u3, u2) in md3.model_structure.outputs.iter().zip(&outputs2) {
        assert_eq!(u3.value_reference, u2.index);
        assert_eq!(u3.dependencies, u2.dependencies, "output {}", u3.value_reference);
    }
    let derivatives2 = md2.model_structure.derivatives.map_or(vec![], |d| d.unknowns);
    assert_eq!(
        md3.model_structure.continuous_state_derivatives.len(),
        derivatives2.len()
    );
    for (u3, u2) in md3
        .model_structure
        .continuous_state_derivatives
        .iter()
        .zip(&derivatives2)
    {
        assert_eq!(u3.value_reference, u2.index);
        assert_eq!(
            u3.dependencies, u2.dependencies,
            "derivative {}",
            u3.value_reference
        );
    }
    // The FMI 2.0 indices are 1-based positions, which are the FMI 3.0 value references.
    let unknowns2 = md2.model_structure.initial_unknowns.unwrap().unknowns;
    assert_eq!(md3.model_structure.initial_unknowns.len(), unknowns2.len());
    for (u3, u2) in md3.model_structure.initial_unknowns.iter().zip(&unknowns2) {
        assert_eq!(u3.value_reference, u2.index);
        assert_eq!(
            u3.dependencies, u2.dependencies,
            "initial unknown {}",
            u3.value_reference
        );
    }
    // Every output and every state derivative is calculated, hence an initial unknown (2.4.8).
    let initial: Vec<u32> = md3
        .model_structure
        .initial_unknowns
        .iter()
        .map(|u| u.value_reference)
        .collect();
    let mut expected = outputs.clone();
    expected.extend(
        md3.model_structure
            .continuous_state_derivatives
            .iter()
            .map(|u| u.value_reference),
    );
    expected.sort_unstable();
    assert_eq!(initial, expected);
    for v in &md3.model_variables.variables {
        if v.causality() == Some(Causality::Output) {
            assert_eq!(v.initial(), Some(Initial::Calculated), "{}", v.name());
        }
    }
}

/// Each event indicator (FMI 3.0.2, 2.4.8) references a continuous Float64 variable that is a
/// local, so no initial unknown (its dependencies in Initialization Mode are for debugging only),
/// one per indicator of `fmi3GetEventIndicators` and of FMI 2.0's `numberOfEventIndicators`.
fn event_indicators_are_continuous_float64_locals<M: Model>() {
    let (md2, md3, _) = both::<M>();
    let indicators = &md3.model_structure.event_indicators;
    assert_eq!(indicators.len(), M::EVENT_INDICATORS);
    assert_eq!(md2.number_of_event_indicators, Some(M::EVENT_INDICATORS as u32));
    for z in indicators {
        let v = md3
            .model_variables
            .variables
            .iter()
            .find(|v| v.value_reference() == z.value_reference)
            .unwrap();
        assert_eq!(v.type_name(), "Float64", "{}", v.name());
        assert_eq!(
            v.causality().unwrap_or(Causality::Local),
            Causality::Local,
            "{}",
            v.name()
        );
        assert_eq!(
            v.variability().unwrap_or(Variability::Continuous),
            Variability::Continuous,
            "{}",
            v.name()
        );
        assert!(
            md3.model_structure
                .initial_unknowns
                .iter()
                .all(|u| u.value_reference != z.value_reference),
            "{} is an initial unknown",
            v.name()
        );
        assert!(z.dependencies.is_some(), "{}: dependencies declared", v.name());
    }
}

/// A test for each check, which runs it on both models.
macro_rules! on_both_models {
    ($($test:ident => $check:ident,)*) => {
        $(
            #[test]
            fn $test() {
                $check::<Plant>();
                $check::<Controller>();
            }
        )*
    };
}

on_both_models! {
    every_variable_of_fmi_2_0_is_here_with_its_value_reference_plus_one
        => every_fmi2_variable_is_here_with_its_value_reference_plus_one,
    time_is_the_only_independent_variable_of_both => time_is_the_only_independent_variable,
    value_references_are_unique_and_in_table_order_in_both
        => value_references_are_unique_and_in_table_order,
    model_structure_is_that_of_fmi_2_0_by_value_reference_in_both
        => model_structure_is_that_of_fmi_2_0_by_value_reference,
    event_indicators_of_both_are_continuous_float64_locals
        => event_indicators_are_continuous_float64_locals,
}

#[test]
fn root_types_categories_and_experiment_are_those_of_fmi_2_0() {
    let (md2, md3, xml3) = both::<Controller>();
    assert_eq!(md3.fmi_version, "3.0");
    assert_eq!(md3.model_name, md2.model_name);
    assert_eq!(
        (
            &md3.description,
            &md3.author,
            &md3.version,
            &md3.copyright,
            &md3.license
        ),
        (
            &md2.description,
            &md2.author,
            &md2.version,
            &md2.copyright,
            &md2.license
        )
    );
    assert_eq!(md3.variable_naming_convention.as_deref(), Some("flat"));
    assert_eq!(md3.default_experiment, md2.default_experiment);
    let names = |c: &md2::LogCategories| c.categories.iter().map(|c| c.name.clone()).collect::<Vec<_>>();
    assert_eq!(
        names(md3.log_categories.as_ref().unwrap()),
        names(md2.log_categories.as_ref().unwrap())
    );
    assert!(
        !xml3.contains("fmi2"),
        "no FMI 2.0 function or status named in the FMI 3.0 XML"
    );

    let simple = &md2.type_definitions.unwrap().simple_types;
    let types = &md3.type_definitions.unwrap().types;
    assert_eq!(types.len(), simple.len());
    for (t3, t2) in types.iter().zip(simple) {
        let v3::TypeDefinition::EnumerationType(e3) = t3 else {
            panic!("{} is an EnumerationType", t2.name)
        };
        assert_eq!((&e3.name, &e3.description), (&t2.name, &t2.description));
        assert_eq!(e3.items, t2.enumeration.items);
    }
}

#[test]
fn capability_flags_are_those_of_the_contract() {
    let (_, md3, xml3) = both::<Plant>();
    assert_eq!(md3.co_simulation.unwrap().model_identifier, "DualArmPlant");
    // Read from the text, so that the attributes' spelling (fmi3InterfaceType.xsd) counts too.
    let element = xml3
        .lines()
        .find(|l| l.trim_start().starts_with("<CoSimulation "))
        .unwrap();
    for (flag, value) in [
        ("canHandleVariableCommunicationStepSize", true),
        ("canGetAndSetFMUState", true),
        ("canSerializeFMUState", true),
        ("canBeInstantiatedOnlyOncePerProcess", false),
        ("providesIntermediateUpdate", false),
        ("hasEventMode", false),
        ("canReturnEarlyAfterIntermediateUpdate", false),
        ("mightReturnEarlyFromDoStep", false),
        ("providesDirectionalDerivatives", true),
        ("providesAdjointDerivatives", true),
    ] {
        assert!(
            element.contains(&format!(" {flag}=\"{value}\"")),
            "{flag}={value} in {element}"
        );
    }
    // Model Exchange as in FMI 2.0, with FMI 3.0's flags (fmi3InterfaceType.xsd).
    let element = xml3
        .lines()
        .find(|l| l.trim_start().starts_with("<ModelExchange "))
        .unwrap();
    for (flag, value) in [
        ("modelIdentifier", "DualArmPlant"),
        ("canGetAndSetFMUState", "true"),
        ("canSerializeFMUState", "true"),
        ("providesDirectionalDerivatives", "true"),
        ("providesAdjointDerivatives", "true"),
        ("needsCompletedIntegratorStep", "false"),
    ] {
        assert!(
            element.contains(&format!(" {flag}=\"{value}\"")),
            "{flag}={value} in {element}"
        );
    }
    assert!(!xml3.contains("<ScheduledExecution"));
    // The controller provides no derivatives in either interface.
    let (_, _, xml3) = both::<Controller>();
    assert!(xml3.contains("<ModelExchange ") && !xml3.contains("Derivatives=\"true\""));
}

fn is_braced_uuid(token: &str) -> bool {
    let Some(inner) = token.strip_prefix('{').and_then(|t| t.strip_suffix('}')) else {
        return false;
    };
    let groups: Vec<&str> = inner.split('-').collect();
    groups.iter().map(|g| g.len()).eq([8, 4, 4, 4, 12])
        && inner
            .chars()
            .all(|c| c == '-' || c.is_ascii_digit() || ('a'..='f').contains(&c))
}

#[test]
fn token_is_a_fingerprint_of_the_description() {
    let md = fmi3::description::model_description::<Plant>();
    let token = fmi3::description::instantiation_token::<Plant>();
    assert!(is_braced_uuid(&token), "{token}");
    assert_eq!(md.instantiation_token, token);
    assert!(fmi3::description::model_description_xml::<Plant>()
        .unwrap()
        .contains(&format!("instantiationToken=\"{token}\"")));
    assert_eq!(
        md.computed_instantiation_token(),
        token,
        "the same description, the same token"
    );
    assert_ne!(token, fmi3::description::instantiation_token::<Controller>());
    // Not the FMI 2.0 GUID: the XML it hashes is another.
    assert_ne!(token, fmi2::description::model_description::<Plant>().guid);

    // A changed start value, name, unit or value reference changes it.
    let changed: [fn(&mut Variable); 4] = [
        |v| match v {
            Variable::Float64(f) => f.start = Some(f.start.unwrap_or(0.0) + 1.0),
            _ => panic!("a Float64"),
        },
        |v| match v {
            Variable::Float64(f) => f.name.push('x'),
            _ => panic!("a Float64"),
        },
        |v| match v {
            Variable::Float64(f) => f.unit = Some("m".into()),
            _ => panic!("a Float64"),
        },
        |v| match v {
            Variable::Float64(f) => f.value_reference += 1000,
            _ => panic!("a Float64"),
        },
    ];
    let first_real = md
        .model_variables
        .variables
        .iter()
        .position(|v| v.type_name() == "Float64" && v.causality() == Some(Causality::Parameter))
        .unwrap();
    for change in changed {
        let mut other = md.clone();
        change(&mut other.model_variables.variables[first_real]);
        assert_ne!(other.computed_instantiation_token(), token);
    }
}

#[test]
fn documentation_lists_time_and_the_fmi_3_0_value_references() {
    let html = fmi3::description::documentation_html::<Controller>();
    let token = fmi3::description::instantiation_token::<Controller>();
    assert!(html.contains("FMI 3.0 Model Exchange and Co-Simulation"));
    assert!(html.contains(&format!("instantiation token <code>{token}</code>")));
    assert!(html.contains("<tr><td><code>time</code></td><td>0</td><td>independent</td>"));
    assert!(html.contains("fmi3ExitInitializationMode"));
    // Every row of the FMI 2.0 page, with the value reference one more and the FMI 3.0 type.
    let html2 = fmi2::description::documentation_html::<Controller>();
    let rows2: Vec<&str> = html2
        .lines()
        .filter(|l| l.starts_with("<tr><td><code>"))
        .collect();
    assert_eq!(rows2.len(), Controller::variables().len());
    for row2 in rows2 {
        let mut cells: Vec<String> = row2.split("</td><td>").map(str::to_owned).collect();
        cells[1] = (cells[1].parse::<u32>().unwrap() + 1).to_string();
        cells[4] = match cells[4].as_str() {
            "Real" => "Float64".into(),
            "Integer" => "Int32".into(),
            other => other.into(),
        };
        let row3 = cells.join("</td><td>");
        assert_eq!(html.lines().filter(|l| *l == row3).count(), 1, "{row3}");
    }
}
