//! Writing and reading whole FMI 2.0 model descriptions; the sample and the reference-style
//! description are files in tests/data/fmi2/.

// The sample file is the crate's own test data: one that does not read is a broken test.
#![allow(clippy::expect_used)]

use model_description::fmi2::*;

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// A description in the shape of this project's plant FMU: parameters with units, inputs,
/// outputs, an Integer, a Boolean and an Enumeration (tests/data/fmi2/sample.xml).
fn sample() -> ModelDescription {
    ModelDescription::from_xml(SAMPLE).expect("tests/data/fmi2/sample.xml reads")
}

const SAMPLE: &str = include_str!("data/fmi2/sample.xml");

/// Position of `needle` in `haystack`, as an error if missing.
fn position(haystack: &str, needle: &str) -> Result<usize, String> {
    haystack
        .find(needle)
        .ok_or_else(|| format!("{needle:?} not found in:\n{haystack}"))
}

#[test]
fn realistic_description_round_trips() -> TestResult {
    let md = sample();
    let xml = md.to_xml()?;
    let back = ModelDescription::from_xml(&xml)?;
    assert_eq!(back, md, "{xml}");
    // Writing again gives the same bytes.
    assert_eq!(back.to_xml()?, xml);
    Ok(())
}

#[test]
fn output_is_deterministic_and_indented() -> TestResult {
    let md = sample();
    let xml = md.to_xml()?;
    // Deterministic: `realistic_description_round_trips` writes the description read back from
    // these bytes and gets them again.
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription "));
    assert!(xml.contains("\n  <CoSimulation "), "{xml}");
    assert!(xml.contains("\n    <ScalarVariable "), "{xml}");
    assert!(xml.contains("\n      <Real "), "{xml}");
    assert!(xml.ends_with("</fmiModelDescription>\n"), "{xml}");
    Ok(())
}

#[test]
fn children_are_in_xsd_order() -> TestResult {
    let xml = sample().to_xml()?;
    let order = [
        "<fmiModelDescription ",
        "<CoSimulation ",
        "<UnitDefinitions>",
        "<TypeDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment ",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Outputs>",
        "<InitialUnknowns>",
    ];
    let positions = order
        .iter()
        .map(|tag| position(&xml, tag))
        .collect::<Result<Vec<_>, _>>()?;
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{xml}");
    assert!(!xml.contains("<Derivatives"), "{xml}");

    // Inside ModelStructure, Derivatives sits between Outputs and
    // InitialUnknowns.
    let mut md = sample();
    md.model_structure.derivatives = Some(Unknowns {
        unknowns: vec![Unknown {
            index: 5,
            dependencies: Some(vec![3]),
        }],
    });
    let xml = md.to_xml()?;
    let outputs = position(&xml, "<Outputs>")?;
    let derivatives = position(&xml, "<Derivatives>")?;
    let initial = position(&xml, "<InitialUnknowns>")?;
    assert!(outputs < derivatives && derivatives < initial, "{xml}");
    assert_eq!(ModelDescription::from_xml(&xml)?, md);
    Ok(())
}

#[test]
fn attribute_spellings_follow_the_xsd() -> TestResult {
    let xml = sample().to_xml()?;
    for expected in [
        r#"fmiVersion="2.0""#,
        r#"modelName="DualArmPlant""#,
        r#"variableNamingConvention="flat""#,
        r#"numberOfEventIndicators="0""#,
        r#"modelIdentifier="dual_arm_plant""#,
        r#"canRunAsynchronuously="false""#,
        r#"canGetAndSetFMUstate="true""#,
        r#"canSerializeFMUstate="true""#,
        r#"canNotUseMemoryManagementFunctions="true""#,
        r#"canHandleVariableCommunicationStepSize="true""#,
        r#"canHandleMultipleSetPerTimeInstant="true""#,
        r#"causality="independent""#,
        r#"variability="tunable""#,
        r#"initial="calculated""#,
        r#"<BaseUnit A="0" K="1" factor="1" offset="273.15"/>"#,
        r#"<DisplayUnit name="deg" factor="57.29577951308232"/>"#,
        r#"<Enumeration declaredType="Integrator" start="2"/>"#,
        r#"<Boolean start="false"/>"#,
        r#"start="0.0833""#,
        r#"max="1000""#,
        r#"start="0.0001""#,
        r#"tolerance="1e-6""#,
    ] {
        position(&xml, expected)?;
    }
    assert!(!xml.contains("canRunAsynchronously"), "{xml}");
    assert!(!xml.contains("copyright"), "absent Option written: {xml}");

    let mut md = sample();
    md.model_variables.variables[1].causality = Some(Causality::CalculatedParameter);
    position(&md.to_xml()?, r#"causality="calculatedParameter""#)?;
    Ok(())
}

#[test]
fn dependencies_distinguish_empty_from_absent() -> TestResult {
    let xml = sample().to_xml()?;
    position(&xml, r#"<Unknown index="4" dependencies=""/>"#)?;
    position(&xml, r#"<Unknown index="5"/>"#)?;
    position(&xml, r#"<Unknown index="5" dependencies="1 2 6"/>"#)?;

    let back = ModelDescription::from_xml(&xml)?;
    let outputs = back.model_structure.outputs.ok_or("no Outputs")?.unknowns;
    assert_eq!(outputs[0].dependencies, Some(vec![]));
    assert_eq!(outputs[1].dependencies, None);
    Ok(())
}

#[test]
fn special_characters_round_trip() -> TestResult {
    let mut md = sample();
    let nasty = "a < b && c > d, \"quoted\" and 'single', 90 °, θ̇ → ∞,\ttab\nnew line\r\n]]>";
    md.description = Some(nasty.to_owned());
    md.model_variables.variables[0].description = Some(nasty.to_owned());
    md.model_variables.variables[9].kind = VariableKind::String(StringAttributes {
        declared_type: None,
        start: Some(nasty.to_owned()),
    });
    md.log_categories = Some(LogCategories {
        categories: vec![Category {
            name: "<&>".to_owned(),
            description: Some(String::new()),
        }],
    });
    let xml = md.to_xml()?;
    assert!(xml.contains("&lt;") && xml.contains("&amp;") && xml.contains("&quot;"));
    assert!(xml.contains("90 °, θ̇"), "non-ASCII should be written as is");
    assert_eq!(ModelDescription::from_xml(&xml)?, md);
    Ok(())
}

#[test]
fn floats_round_trip_bit_for_bit() -> TestResult {
    let values = [
        0.1,
        1.0 / 3.0,
        -0.0,
        1e-300,
        f64::MAX,
        f64::MIN_POSITIVE,
        5e-324,
        123_456_789.012_345_68,
        -std::f64::consts::E,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut md = sample();
    for (i, v) in values.iter().enumerate() {
        md.model_variables.variables.push(ScalarVariable {
            name: format!("x{i}"),
            value_reference: 100 + i as u32,
            description: None,
            causality: None,
            variability: None,
            initial: None,
            can_handle_multiple_set_per_time_instant: None,
            kind: VariableKind::Real(RealAttributes {
                start: Some(*v),
                min: Some(-v),
                ..Default::default()
            }),
        });
    }
    let xml = md.to_xml()?;
    position(&xml, r#"start="1e-300""#)?;
    position(&xml, r#"start="INF""#)?;
    position(&xml, r#"min="-INF""#)?;
    let back = ModelDescription::from_xml(&xml)?;
    for (a, b) in md
        .model_variables
        .variables
        .iter()
        .zip(&back.model_variables.variables)
    {
        if let (VariableKind::Real(a), VariableKind::Real(b)) = (&a.kind, &b.kind) {
            assert_eq!(a.start.map(f64::to_bits), b.start.map(f64::to_bits));
            assert_eq!(a.min.map(f64::to_bits), b.min.map(f64::to_bits));
        }
    }
    assert_eq!(back, md);
    Ok(())
}

/// In the style of the FMI Reference FMUs' BouncingBall, with elements and
/// attributes this crate does not model (ModelExchange, SourceFiles, a Real
/// SimpleType, Annotations, VendorAnnotations, comments,
/// generationDateAndTime, dependenciesKind).
const BOUNCING_BALL: &str = include_str!("data/fmi2/bouncing_ball.xml");

#[test]
fn reads_a_reference_style_description() -> TestResult {
    let md = ModelDescription::from_xml(BOUNCING_BALL)?;
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "BouncingBall");
    assert_eq!(md.guid, "{1AE5E10D-9521-4DE3-80B9-D0EAAA7D5AF1}");
    assert_eq!(md.number_of_event_indicators, Some(1));
    assert_eq!(md.author, None);

    let cs = md.co_simulation.as_ref().ok_or("no CoSimulation")?;
    assert_eq!(cs.model_identifier, "BouncingBall");
    assert_eq!(cs.can_handle_variable_communication_step_size, Some(true));
    assert_eq!(cs.can_get_and_set_fmu_state, Some(true));
    assert_eq!(cs.can_serialize_fmu_state, Some(true));
    assert_eq!(cs.needs_execution_tool, None);

    let units = &md.unit_definitions.as_ref().ok_or("no units")?.units;
    assert_eq!(units.len(), 3);
    assert_eq!(
        units[2].base_unit,
        Some(BaseUnit {
            m: Some(1),
            s: Some(-2),
            ..Default::default()
        })
    );

    let types = &md.type_definitions.as_ref().ok_or("no types")?.simple_types;
    assert_eq!(types.len(), 1, "non-enumeration SimpleType is skipped");
    assert_eq!(types[0].name, "Mode");
    assert_eq!(types[0].enumeration.items[1].value, 2);
    assert_eq!(
        types[0].enumeration.items[1].description.as_deref(),
        Some("On the ground")
    );

    let categories = &md.log_categories.as_ref().ok_or("no categories")?.categories;
    assert_eq!(categories.len(), 2);

    assert_eq!(
        md.default_experiment,
        Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(3.0),
            tolerance: None,
            step_size: Some(0.01),
        })
    );

    let vars = &md.model_variables.variables;
    assert_eq!(vars.len(), 10);
    assert_eq!(vars[0].causality, Some(Causality::Independent));
    assert_eq!(vars[0].kind, VariableKind::Real(RealAttributes::default()));
    assert_eq!(vars[1].name, "h");
    assert_eq!(vars[1].value_reference, 1);
    assert_eq!(vars[1].initial, Some(Initial::Exact));
    assert_eq!(
        vars[1].kind,
        VariableKind::Real(RealAttributes {
            quantity: Some("Position".to_owned()),
            unit: Some("m".to_owned()),
            start: Some(1.0),
            ..Default::default()
        })
    );
    assert_eq!(
        vars[2].kind,
        VariableKind::Real(RealAttributes {
            quantity: Some("Velocity".to_owned()),
            unit: Some("m/s".to_owned()),
            derivative: Some(2),
            ..Default::default()
        })
    );
    assert!(matches!(&vars[3].kind, VariableKind::Real(r) if r.reinit == Some(true)));
    assert!(matches!(&vars[5].kind, VariableKind::Real(r) if r.start == Some(-9.81)));
    assert_eq!(vars[6].variability, Some(Variability::Tunable));
    assert!(matches!(
        &vars[6].kind,
        VariableKind::Real(r) if r.min == Some(0.5) && r.max == Some(1.0) && r.start == Some(0.7)
    ));
    assert_eq!(vars[7].variability, Some(Variability::Constant));
    assert_eq!(vars[7].causality, None);
    assert_eq!(
        vars[8].kind,
        VariableKind::Enumeration(EnumerationAttributes {
            declared_type: "Mode".to_owned(),
            quantity: None,
            min: None,
            max: None,
            start: Some(1),
        })
    );
    assert_eq!(
        vars[9].kind,
        VariableKind::Integer(IntegerAttributes {
            min: Some(0),
            start: Some(0),
            ..Default::default()
        })
    );

    let structure = &md.model_structure;
    let outputs = &structure.outputs.as_ref().ok_or("no Outputs")?.unknowns;
    assert_eq!(
        outputs,
        &vec![
            Unknown {
                index: 2,
                dependencies: Some(vec![]),
            },
            Unknown {
                index: 4,
                dependencies: None,
            },
            Unknown {
                index: 10,
                dependencies: Some(vec![2, 4]),
            },
        ]
    );
    let derivatives = &structure.derivatives.as_ref().ok_or("no Derivatives")?;
    assert_eq!(derivatives.unknowns[0].dependencies, Some(vec![4]));
    assert_eq!(derivatives.unknowns[1].dependencies, None);
    let initial = &structure.initial_unknowns.as_ref().ok_or("no InitialUnknowns")?;
    assert_eq!(initial.unknowns.len(), 2);

    // What was read writes and reads back unchanged.
    assert_eq!(ModelDescription::from_xml(&md.to_xml()?)?, md);
    Ok(())
}

#[test]
fn rejects_malformed_input() {
    assert!(matches!(
        ModelDescription::from_xml("<fmiModelDescription fmiVersion=\"2.0\""),
        Err(Error::Deserialize(_))
    ));
    let bad_float = BOUNCING_BALL.replace(r#"start="-9.81""#, r#"start="-9,81""#);
    assert!(ModelDescription::from_xml(&bad_float).is_err());
    let bad_deps = BOUNCING_BALL.replace(r#"dependencies=" 2  4 ""#, r#"dependencies="2 x""#);
    assert!(ModelDescription::from_xml(&bad_deps).is_err());
}

fn is_braced_v5_uuid(guid: &str) -> bool {
    let bytes = guid.as_bytes();
    let groups: Vec<&str> = guid
        .trim_start_matches('{')
        .trim_end_matches('}')
        .split('-')
        .collect();
    guid.len() == 38
        && bytes[0] == b'{'
        && bytes[37] == b'}'
        && groups.iter().map(|g| g.len()).collect::<Vec<_>>() == [8, 4, 4, 4, 12]
        && groups.iter().all(|g| {
            g.bytes()
                .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
        })
        && groups[2].starts_with('5')
        && groups[3].starts_with(['8', '9', 'a', 'b'])
}

#[test]
fn guid_has_braced_lowercase_uuid_v5_format() -> TestResult {
    let md = sample();
    assert!(is_braced_v5_uuid(&md.guid), "{}", md.guid);
    position(&md.to_xml()?, &format!("guid=\"{}\"", md.guid))?;
    Ok(())
}

#[test]
fn guid_is_deterministic_and_ignores_old_guid() {
    let a = sample();
    let b = sample();
    assert_eq!(a.guid, b.guid);
    assert_eq!(a.computed_guid(), a.guid);

    let mut other = a.clone();
    other.guid = "{00000000-0000-0000-0000-000000000000}".to_owned();
    assert_eq!(other.computed_guid(), a.guid);
    assert_eq!(other.with_computed_guid(), a);
}

#[test]
fn guid_changes_with_the_interface() {
    let base = sample();

    let mut start_changed = base.clone();
    if let VariableKind::Real(r) = &mut start_changed.model_variables.variables[0].kind {
        r.start = Some(0.6);
    }
    assert_ne!(start_changed, base);
    assert_ne!(start_changed.computed_guid(), base.guid);

    let mut added = base.clone();
    added.model_variables.variables.push(ScalarVariable {
        name: "extra".to_owned(),
        value_reference: 99,
        description: None,
        causality: Some(Causality::Output),
        variability: None,
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableKind::Real(RealAttributes::default()),
    });
    assert_ne!(added.computed_guid(), base.guid);

    let mut unit_changed = base.clone();
    if let VariableKind::Real(r) = &mut unit_changed.model_variables.variables[0].kind {
        r.unit = Some("mm".to_owned());
    }
    assert_ne!(unit_changed.computed_guid(), base.guid);

    let mut deps_changed = base.clone();
    if let Some(outputs) = &mut deps_changed.model_structure.outputs {
        outputs.unknowns[0].dependencies = None;
    }
    assert_ne!(deps_changed.computed_guid(), base.guid);
}

#[test]
fn minimal_description_writes_required_elements_only() -> TestResult {
    let md = ModelDescription {
        model_name: "Empty".to_owned(),
        ..Default::default()
    };
    let xml = md.to_xml()?;
    assert_eq!(
        xml,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <fmiModelDescription fmiVersion=\"2.0\" modelName=\"Empty\" guid=\"\">\n  \
         <ModelVariables/>\n  \
         <ModelStructure/>\n\
         </fmiModelDescription>\n"
    );
    assert_eq!(ModelDescription::from_xml(&xml)?, md);
    Ok(())
}

#[test]
fn empty_lists_keep_their_presence() -> TestResult {
    let md = ModelDescription {
        model_name: "Lists".to_owned(),
        unit_definitions: Some(UnitDefinitions::default()),
        log_categories: Some(LogCategories::default()),
        model_structure: ModelStructure {
            outputs: Some(Unknowns::default()),
            derivatives: None,
            initial_unknowns: Some(Unknowns::default()),
        },
        ..Default::default()
    };
    let xml = md.to_xml()?;
    position(&xml, "<Outputs/>")?;
    assert_eq!(ModelDescription::from_xml(&xml)?, md);
    Ok(())
}

#[test]
fn the_sample_file_is_what_the_writer_writes() -> TestResult {
    assert_eq!(sample().to_xml()?, SAMPLE);
    Ok(())
}
