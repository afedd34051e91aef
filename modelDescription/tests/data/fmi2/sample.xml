<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="DualArmPlant" guid="{18c00370-6e7e-5a80-9fec-297d9956f217}" description="Planar two-link arm" author="Robotics team" version="0.1.0" license="MIT OR Apache-2.0" generationTool="model-description" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="dual_arm_plant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="degC">
      <BaseUnit A="0" K="1" factor="1" offset="273.15"/>
    </Unit>
    <Unit name="m"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Integrator" description="Fixed-step integration scheme">
      <Enumeration>
        <Item name="euler" value="1" description="Explicit Euler"/>
        <Item name="rk4" value="2"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Log events"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="l1" valueReference="0" description="Length of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="m1" valueReference="1" causality="parameter" variability="fixed">
      <Real quantity="Mass" unit="kg" min="0" nominal="2" start="2.0833"/>
    </ScalarVariable>
    <ScalarVariable name="tau1" valueReference="2" causality="input" variability="continuous" canHandleMultipleSetPerTimeInstant="true">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q1" valueReference="3" description="Joint angle θ1 in rad (shown in °)" causality="output" variability="continuous" initial="exact">
      <Real quantity="Angle" unit="rad" displayUnit="deg" start="0.0833"/>
    </ScalarVariable>
    <ScalarVariable name="qd1" valueReference="4" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="4"/>
    </ScalarVariable>
    <ScalarVariable name="d1" valueReference="5" causality="parameter" variability="tunable">
      <Real unit="N.m.s/rad" min="0" max="1000" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="substeps" valueReference="0" description="Integrator steps per communication step" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="1000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="brake" valueReference="0" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="integrator" valueReference="1" causality="parameter" variability="fixed">
      <Enumeration declaredType="Integrator" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed">
      <String start="left arm"/>
    </ScalarVariable>
    <ScalarVariable name="time" valueReference="6" causality="independent">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies="1 2 6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
