//! Writing and reading whole FMI 3.0 model descriptions.

use model_description::fmi3::*;

type TestResult = Result<(), Box<dyn std::error::Error>>;

/// A description in the shape of this project's FMUs: time, a parameter with a unit and a
/// display unit, an input, outputs of every type, and an enumeration.
fn sample() -> ModelDescription {
    let variables = vec![
        Variable::Float64(Float64 {
            name: "time".into(),
            value_reference: 0,
            causality: Some(Causality::Independent),
            variability: Some(Variability::Continuous),
            ..Default::default()
        }),
        Variable::Float64(Float64 {
            name: "L[1]".into(),
            value_reference: 1,
            description: Some("Length of link 1 <m> & \"more\"".into()),
            causality: Some(Causality::Parameter),
            variability: Some(Variability::Fixed),
            initial: Some(Initial::Exact),
            unit: Some("rad".into()),
            display_unit: Some("deg".into()),
            min: Some(0.0),
            start: Some(0.1),
            ..Default::default()
        }),
        Variable::Float64(Float64 {
            name: "u[1]".into(),
            value_reference: 2,
            causality: Some(Causality::Input),
            variability: Some(Variability::Continuous),
            start: Some(-1e-7),
            ..Default::default()
        }),
        Variable::Int32(Int32 {
            name: "steps".into(),
            value_reference: 3,
            causality: Some(Causality::Output),
            variability: Some(Variability::Discrete),
            initial: Some(Initial::Calculated),
            ..Default::default()
        }),
        Variable::Boolean(Boolean {
            name: "grasp".into(),
            value_reference: 4,
            causality: Some(Causality::Input),
            variability: Some(Variability::Discrete),
            start: Some(false),
            ..Default::default()
        }),
        Variable::Enumeration(Enumeration {
            name: "law".into(),
            value_reference: 5,
            causality: Some(Causality::Parameter),
            variability: Some(Variability::Tunable),
            initial: Some(Initial::Exact),
            declared_type: "ControlLaw".into(),
            start: Some(2),
            ..Default::default()
        }),
    ];
    ModelDescription {
        model_name: "Sample".into(),
        description: Some("A sample".into()),
        generation_tool: Some("tests".into()),
        variable_naming_convention: Some("flat".into()),
        co_simulation: Some(CoSimulation {
            model_identifier: "Sample".into(),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            can_handle_variable_communication_step_size: Some(true),
            has_event_mode: Some(false),
            max_output_derivative_order: Some(0),
            ..Default::default()
        }),
        unit_definitions: Some(UnitDefinitions {
            units: vec![Unit {
                name: "rad".into(),
                base_unit: Some(BaseUnit {
                    rad: Some(1),
                    ..Default::default()
                }),
                display_units: vec![DisplayUnit {
                    name: "deg".into(),
                    factor: Some(180.0 / std::f64::consts::PI),
                    offset: None,
                }],
            }],
        }),
        type_definitions: Some(TypeDefinitions {
            types: vec![TypeDefinition::EnumerationType(EnumerationType {
                name: "ControlLaw".into(),
                description: Some("The law".into()),
                quantity: None,
                items: vec![
                    Item {
                        name: "PID".into(),
                        value: 1,
                        description: None,
                    },
                    Item {
                        name: "SMC".into(),
                        value: 2,
                        description: Some("Sliding mode".into()),
                    },
                ],
            })],
        }),
        log_categories: Some(LogCategories {
            categories: vec![Category {
                name: "logEvents".into(),
                description: None,
            }],
        }),
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(5.0),
            tolerance: None,
            step_size: Some(1e-4),
        }),
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure {
            outputs: vec![Unknown {
                value_reference: 3,
                dependencies: Some(vec![]),
            }],
            initial_unknowns: vec![Unknown {
                value_reference: 3,
                dependencies: Some(vec![1, 5]),
            }],
            ..Default::default()
        },
        ..Default::default()
    }
    .with_computed_instantiation_token()
}

#[test]
fn a_description_round_trips() -> TestResult {
    let md = sample();
    let xml = md.to_xml()?;
    assert_eq!(ModelDescription::from_xml(&xml)?, md);
    assert_eq!(md.to_xml()?, xml, "the same data, the same bytes");
    Ok(())
}

#[test]
fn elements_and_attributes_are_spelled_and_ordered_as_the_xsd_says() -> TestResult {
    let xml = sample().to_xml()?;
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"3.0\" modelName=\"Sample\" instantiationToken=\"{"));
    for expected in [
        r#"canGetAndSetFMUState="true""#,
        r#"canSerializeFMUState="true""#,
        r#"canHandleVariableCommunicationStepSize="true""#,
        r#"hasEventMode="false""#,
        r#"<Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>"#,
        r#"<Float64 name="L[1]" valueReference="1" description="Length of link 1 &lt;m&gt; &amp; &quot;more&quot;" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0" start="0.1"/>"#,
        r#"start="-1e-7""#,
        r#"<Int32 name="steps" valueReference="3" causality="output" variability="discrete" initial="calculated"/>"#,
        r#"<Boolean name="grasp" valueReference="4" causality="input" variability="discrete" start="false"/>"#,
        r#"initial="exact" declaredType="ControlLaw" start="2"/>"#,
        r#"<EnumerationType name="ControlLaw" description="The law">"#,
        r#"<Item name="PID" value="1"/>"#,
        r#"<Output valueReference="3" dependencies=""/>"#,
        r#"<InitialUnknown valueReference="3" dependencies="1 5"/>"#,
    ] {
        assert!(xml.contains(expected), "{expected} in\n{xml}");
    }
    let order = [
        "<CoSimulation",
        "<UnitDefinitions>",
        "<TypeDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Output ",
        "<InitialUnknown ",
    ];
    let positions: Vec<usize> = order.iter().map(|e| xml.find(e).unwrap_or(usize::MAX)).collect();
    assert!(
        positions.windows(2).all(|w| w[0] < w[1]),
        "{order:?} at {positions:?}"
    );
    for gone in [
        "guid=",
        "numberOfEventIndicators",
        "<ScalarVariable",
        "<SimpleType",
        "FMUstate",
    ] {
        assert!(!xml.contains(gone), "{gone} is FMI 2.0");
    }
    Ok(())
}

#[test]
fn shared_accessors_read_every_type() {
    let md = sample();
    let vars = &md.model_variables.variables;
    let summary: Vec<(&str, u32, &str)> = vars
        .iter()
        .map(|v| (v.name(), v.value_reference(), v.type_name()))
        .collect();
    assert_eq!(
        summary,
        [
            ("time", 0, "Float64"),
            ("L[1]", 1, "Float64"),
            ("u[1]", 2, "Float64"),
            ("steps", 3, "Int32"),
            ("grasp", 4, "Boolean"),
            ("law", 5, "Enumeration"),
        ]
    );
    assert_eq!(vars[0].causality(), Some(Causality::Independent));
    assert_eq!(vars[3].initial(), Some(Initial::Calculated));
    assert_eq!(vars[5].variability(), Some(Variability::Tunable));
    assert_eq!(vars[1].description(), Some("Length of link 1 <m> & \"more\""));
}

#[test]
fn token_is_a_braced_name_based_uuid_of_the_rest() {
    let md = sample();
    let token = &md.instantiation_token;
    assert_eq!(token.len(), 38, "{token}");
    assert!(token.starts_with('{') && token.ends_with('}'), "{token}");
    assert_eq!(&token[15..16], "5", "a version 5 UUID: {token}");

    let mut stale = md.clone();
    stale.instantiation_token = "{not the token}".into();
    assert_eq!(
        stale.computed_instantiation_token(),
        *token,
        "the old token does not count"
    );

    let mut changed = md.clone();
    if let Variable::Float64(f) = &mut changed.model_variables.variables[1] {
        f.start = Some(0.2);
    }
    assert_ne!(changed.computed_instantiation_token(), *token);
    let mut flag = md.clone();
    if let Some(cs) = &mut flag.co_simulation {
        cs.has_event_mode = Some(true);
    }
    assert_ne!(flag.computed_instantiation_token(), *token);
}

#[test]
fn dependencies_distinguish_empty_from_absent() -> TestResult {
    let mut md = sample();
    md.model_structure.outputs[0].dependencies = None;
    let xml = md.to_xml()?;
    assert!(xml.contains(r#"<Output valueReference="3"/>"#), "{xml}");
    assert_eq!(
        ModelDescription::from_xml(&xml)?.model_structure.outputs[0].dependencies,
        None
    );
    Ok(())
}

#[test]
fn reading_skips_what_is_not_modelled() -> TestResult {
    let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Other" instantiationToken="{x}" generationDateAndTime="2024-01-01T00:00:00Z">
  <CoSimulation modelIdentifier="other" canGetAndSetFMUState="true" vendorFlag="1"><Annotations/></CoSimulation>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="calculated"><Annotations/></Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependenciesKind="dependent" dependencies="0"/>
    <ContinuousStateDerivative valueReference="1"/>
    <InitialUnknown valueReference="1"/>
  </ModelStructure>
</fmiModelDescription>
"#;
    let md = ModelDescription::from_xml(xml)?;
    assert_eq!(
        md.generation_date_and_time.as_deref(),
        Some("2024-01-01T00:00:00Z")
    );
    assert_eq!(
        md.co_simulation.and_then(|c| c.can_get_and_set_fmu_state),
        Some(true)
    );
    assert_eq!(md.model_variables.variables.len(), 2);
    assert_eq!(md.model_structure.outputs[0].dependencies, Some(vec![0]));
    assert_eq!(md.model_structure.initial_unknowns[0].dependencies, None);
    Ok(())
}

#[test]
fn malformed_input_is_an_error() {
    assert!(ModelDescription::from_xml("<fmiModelDescription").is_err());
    assert!(ModelDescription::from_xml(
        r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t"><ModelVariables><Float64 name="x"/></ModelVariables><ModelStructure/></fmiModelDescription>"#
    )
    .is_err(), "a variable without valueReference");
}
