//! Writing and reading whole model descriptions.

use model_description::*;

type TestResult = Result<(), Box<dyn std::error::Error>>;

fn real(
    name: &str,
    vr: u32,
    causality: Causality,
    variability: Variability,
    attrs: RealAttributes,
) -> ScalarVariable {
    ScalarVariable {
        name: name.to_owned(),
        value_reference: vr,
        description: None,
        causality: Some(causality),
        variability: Some(variability),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableKind::Real(attrs),
    }
}

/// A description in the shape of this project's plant FMU: parameters with
/// units, inputs, outputs, an Integer, a Boolean and an Enumeration.
fn sample() -> ModelDescription {
    let mut link_length = real(
        "l1",
        0,
        Causality::Parameter,
        Variability::Fixed,
        RealAttributes {
            unit: Some("m".to_owned()),
            min: Some(0.0),
            start: Some(0.5),
            ..Default::default()
        },
    );
    link_length.description = Some("Length of link 1".to_owned());
    link_length.initial = Some(Initial::Exact);

    let mass = real(
        "m1",
        1,
        Causality::Parameter,
        Variability::Fixed,
        RealAttributes {
            quantity: Some("Mass".to_owned()),
            unit: Some("kg".to_owned()),
            min: Some(0.0),
            nominal: Some(2.0),
            start: Some(2.0833),
            ..Default::default()
        },
    );
    let mut torque = real(
        "tau1",
        2,
        Causality::Input,
        Variability::Continuous,
        RealAttributes {
            unit: Some("N.m".to_owned()),
            start: Some(0.0),
            ..Default::default()
        },
    );
    torque.can_handle_multiple_set_per_time_instant = Some(true);
    let mut angle = real(
        "q1",
        3,
        Causality::Output,
        Variability::Continuous,
        RealAttributes {
            quantity: Some("Angle".to_owned()),
            unit: Some("rad".to_owned()),
            display_unit: Some("deg".to_owned()),
            start: Some(0.0833),
            ..Default::default()
        },
    );
    angle.initial = Some(Initial::Exact);
    angle.description = Some("Joint angle θ1 in rad (shown in °)".to_owned());
    let mut rate = real(
        "qd1",
        4,
        Causality::Output,
        Variability::Continuous,
        RealAttributes {
            unit: Some("rad/s".to_owned()),
            derivative: Some(4),
            ..Default::default()
        },
    );
    rate.initial = Some(Initial::Calculated);
    let damping = real(
        "d1",
        5,
        Causality::Parameter,
        Variability::Tunable,
        RealAttributes {
            unit: Some("N.m.s/rad".to_owned()),
            min: Some(0.0),
            max: Some(1000.0),
            start: Some(0.0001),
            ..Default::default()
        },
    );
    let substeps = ScalarVariable {
        name: "substeps".to_owned(),
        value_reference: 0,
        description: Some("Integrator steps per communication step".to_owned()),
        causality: Some(Causality::Parameter),
        variability: Some(Variability::Fixed),
        initial: Some(Initial::Exact),
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableKind::Integer(IntegerAttributes {
            min: Some(1),
            max: Some(1000),
            start: Some(10),
            ..Default::default()
        }),
    };
    let brake = ScalarVariable {
        name: "brake".to_owned(),
        value_reference: 0,
        description: None,
        causality: Some(Causality::Input),
        variability: Some(Variability::Discrete),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableKind::Boolean(BooleanAttributes {
            declared_type: None,
            start: Some(false),
        }),
    };
    let integrator = ScalarVariable {
        name: "integrator".to_owned(),
        value_reference: 1,
        description: None,
        causality: Some(Causality::Parameter),
        variability: Some(Variability::Fixed),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableKind::Enumeration(EnumerationAttributes {
            declared_type: "Integrator".to_owned(),
            quantity: None,
            min: None,
            max: None,
            start: Some(2),
        }),
    };
    let label = ScalarVariable {
        name: "label".to_owned(),
        value_reference: 0,
        description: None,
        causality: Some(Causality::Parameter),
        variability: Some(Variability::Fixed),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableKind::String(StringAttributes {
            declared_type: None,
            start: Some("left arm".to_owned()),
        }),
    };
    let mut time = real(
        "time",
        6,
        Causality::Independent,
        Variability::Continuous,
        RealAttributes::default(),
    );
    time.variability = None;

    ModelDescription {
        fmi_version: "2.0".to_owned(),
        model_name: "DualArmPlant".to_owned(),
        guid: String::new(),
        description: Some("Planar two-link arm".to_owned()),
        author: Some("Robotics team".to_owned()),
        version: Some("0.1.0".to_owned()),
        copyright: None,
        license: Some("MIT OR Apache-2.0".to_owned()),
        generation_tool: Some("model-description".to_owned()),
        variable_naming_convention: Some("flat".to_owned()),
        number_of_event_indicators: Some(0),
        co_simulation: Some(CoSimulation {
            model_identifier: "dual_arm_plant".to_owned(),
            needs_execution_tool: Some(false),
            can_handle_variable_communication_step_size: Some(true),
            can_interpolate_inputs: Some(false),
            max_output_derivative_order: Some(0),
            can_run_asynchronuously: Some(false),
            can_be_instantiated_only_once_per_process: Some(false),
            can_not_use_memory_management_functions: Some(true),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            provides_directional_derivative: Some(false),
        }),
        unit_definitions: Some(UnitDefinitions {
            units: vec![
                Unit {
                    name: "rad".to_owned(),
                    base_unit: Some(BaseUnit {
                        rad: Some(1),
                        ..Default::default()
                    }),
                    display_units: vec![DisplayUnit {
                        name: "deg".to_owned(),
                        factor: Some(57.29577951308232),
                        offset: None,
                    }],
                },
                Unit {
                    name: "N.m".to_owned(),
                    base_unit: Some(BaseUnit {
                        kg: Some(1),
                        m: Some(2),
                        s: Some(-2),
                        ..Default::default()
                    }),
                    display_units: vec![],
                },
                Unit {
                    name: "degC".to_owned(),
                    base_unit: Some(BaseUnit {
                        k: Some(1),
                        a: Some(0),
                        factor: Some(1.0),
                        offset: Some(273.15),
                        ..Default::default()
                    }),
                    display_units: vec![],
                },
                Unit {
                    name: "m".to_owned(),
                    base_unit: None,
                    display_units: vec![],
                },
            ],
        }),
        type_definitions: Some(TypeDefinitions {
            simple_types: vec![SimpleType {
                name: "Integrator".to_owned(),
                description: Some("Fixed-step integration scheme".to_owned()),
                enumeration: EnumerationType {
                    quantity: None,
                    items: vec![
                        Item {
                            name: "euler".to_owned(),
                            value: 1,
                            description: Some("Explicit Euler".to_owned()),
                        },
                        Item {
                            name: "rk4".to_owned(),
                            value: 2,
                            description: None,
                        },
                    ],
                },
            }],
        }),
        log_categories: Some(LogCategories {
            categories: vec![
                Category {
                    name: "logEvents".to_owned(),
                    description: Some("Log events".to_owned()),
                },
                Category {
                    name: "logStatusError".to_owned(),
                    description: None,
                },
            ],
        }),
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(10.0),
            tolerance: Some(1e-6),
            step_size: Some(0.001),
        }),
        model_variables: ModelVariables {
            variables: vec![
                link_length, // 1
                mass,        // 2
                torque,      // 3
                angle,       // 4
                rate,        // 5
                damping,     // 6
                substeps,    // 7
                brake,       // 8
                integrator,  // 9
                label,       // 10
                time,        // 11
            ],
        },
        model_structure: ModelStructure {
            outputs: Some(Unknowns {
                unknowns: vec![
                    Unknown {
                        index: 4,
                        dependencies: Some(vec![]),
                    },
                    Unknown {
                        index: 5,
                        dependencies: None,
                    },
                ],
            }),
            derivatives: None,
            initial_unknowns: Some(Unknowns {
                unknowns: vec![Unknown {
                    index: 5,
                    dependencies: Some(vec![1, 2, 6]),
                }],
            }),
        },
    }
    .with_computed_guid()
}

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
const BOUNCING_BALL: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="BouncingBall"
  description="This model calculates the trajectory, over time, of a ball dropped from a height of 1 m."
  guid="{1AE5E10D-9521-4DE3-80B9-D0EAAA7D5AF1}"
  generationTool="Reference FMUs (development build)"
  generationDateAndTime="2024-01-01T00:00:00Z"
  numberOfEventIndicators="1">

  <ModelExchange modelIdentifier="BouncingBall" canGetAndSetFMUstate="true"/>

  <CoSimulation
    modelIdentifier="BouncingBall"
    canHandleVariableCommunicationStepSize="true"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true">
    <SourceFiles>
      <File name="all.c"/>
    </SourceFiles>
  </CoSimulation>

  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="Mode">
      <Enumeration>
        <Item name="Flying" value="1"/>
        <Item name="Resting" value="2" description="On the ground"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Height">
      <Real quantity="Position" unit="m" min="0"/>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logEvents" description="Log events"/>
    <Category name="logStatusError" description="Log error messages"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="3" stepSize="1e-2"/>

  <VendorAnnotations>
    <Tool name="SomeTool"><Settings solver="none"/></Tool>
  </VendorAnnotations>

  <ModelVariables>

    <!-- Index 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time">
      <Real/>
    </ScalarVariable>

    <!-- Index 2 -->
    <ScalarVariable name="h" valueReference="1" description="Position of the ball" causality="output" variability="continuous" initial="exact">
      <Real quantity="Position" unit="m" start="1"/>
    </ScalarVariable>

    <!-- Index 3 -->
    <ScalarVariable name="der(h)" valueReference="2" description="Derivative of h" causality="local" variability="continuous" initial="calculated">
      <Real quantity="Velocity" unit="m/s" derivative="2"/>
    </ScalarVariable>

    <!-- Index 4 -->
    <ScalarVariable name="v" valueReference="3" description="Velocity of the ball" causality="output" variability="continuous" initial="exact">
      <Real quantity="Velocity" unit="m/s" start="0" reinit="true"/>
    </ScalarVariable>

    <!-- Index 5 -->
    <ScalarVariable name="der(v)" valueReference="4" causality="local" variability="continuous" initial="calculated">
      <Real quantity="Acceleration" unit="m/s2" derivative="4"/>
    </ScalarVariable>

    <!-- Index 6 -->
    <ScalarVariable name="g" valueReference="5" causality="parameter" variability="fixed" initial="exact">
      <Real quantity="Acceleration" unit="m/s2" start="-9.81"/>
      <Annotations>
        <Tool name="SomeTool"><Hint key="group">gravity</Hint></Tool>
      </Annotations>
    </ScalarVariable>

    <!-- Index 7 -->
    <ScalarVariable name="e" valueReference="6" description="Coefficient of restitution" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.5" max="1" start="0.7"/>
    </ScalarVariable>

    <!-- Index 8 -->
    <ScalarVariable name="v_min" valueReference="7" variability="constant">
      <Real start="0.1"/>
    </ScalarVariable>

    <!-- Index 9 -->
    <ScalarVariable name="mode" valueReference="0" causality="local" variability="discrete" initial="exact">
      <Enumeration declaredType="Mode" start="1"/>
    </ScalarVariable>

    <!-- Index 10 -->
    <ScalarVariable name="bounces" valueReference="0" causality="output" variability="discrete" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>

  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="" dependenciesKind=""/>
      <Unknown index="4"/>
      <Unknown index="10" dependencies=" 2  4 "/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="5"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="2"/>
      <Unknown index="3" dependencies="4"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
"#;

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
