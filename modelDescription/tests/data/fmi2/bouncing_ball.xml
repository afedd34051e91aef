<?xml version="1.0" encoding="UTF-8"?>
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
