<?xml version="1.0" encoding="UTF-8"?>
<!-- Test-only: fails in fmi2DoStep once time passes fail_time. -->
<fmiModelDescription fmiVersion="2.0" modelName="faulty" guid="{faulty-test-only}" generationTool="IMP tests">
  <CoSimulation modelIdentifier="faulty"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="poke" valueReference="0" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="fail_time" valueReference="1" causality="parameter" variability="tunable"><Real start="0.05"/></ScalarVariable>
    <ScalarVariable name="count" valueReference="2" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="step_delay" valueReference="3" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
