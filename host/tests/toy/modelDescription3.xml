<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ToyMe" instantiationToken="{toy-me}">
  <ModelExchange modelIdentifier="ToyMe"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="x" valueReference="1" causality="output" start="1"/>
    <Float64 name="der(x)" valueReference="2" derivative="1"/>
    <Float64 name="z" valueReference="3"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
    <ContinuousStateDerivative valueReference="2"/>
    <EventIndicator valueReference="3"/>
  </ModelStructure>
</fmiModelDescription>
