<?xml version="1.0" encoding="UTF-8"?>
<!-- Test-only: the host's FMI 2.0 conformance (conformance.c); configured per variant by tests/CMakeLists.txt. -->
<fmiModelDescription fmiVersion="2.0" modelName="conformance" guid="{conformance-test-only}" generationTool="IMP tests">
  <CoSimulation modelIdentifier="conformance" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <TypeDefinitions>
    <SimpleType name="Gear">
      <Enumeration>
        <Item name="first" value="1"/>
        <Item name="second" value="2"/>
        <Item name="third" value="3"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output" variability="continuous" description="k * rate * time"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="1" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="rate" valueReference="2" causality="parameter" variability="tunable"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="3" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="n_out" valueReference="4" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="flag" valueReference="5" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="flag_out" valueReference="6" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="gear" valueReference="7" causality="input" variability="discrete"><Enumeration declaredType="Gear" start="1"/></ScalarVariable>
    <ScalarVariable name="gear_out" valueReference="8" causality="output" variability="discrete"><Enumeration declaredType="Gear"/></ScalarVariable>
    <ScalarVariable name="level" valueReference="9" causality="parameter" variability="tunable"><Integer min="0" max="10" start="5"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="10" causality="parameter" variability="tunable"><String start="none"/></ScalarVariable>
    <ScalarVariable name="text" valueReference="11" causality="output" variability="discrete" description="label, as set"><String/></ScalarVariable>
    <ScalarVariable name="resource_text" valueReference="12" causality="output" variability="discrete" description="resources/greeting.txt, read at instantiation"><String/></ScalarVariable>
    <ScalarVariable name="discard_at" valueReference="13" causality="parameter" variability="tunable" description="the step past it is discarded"><Real start="1e9"/></ScalarVariable>
    <ScalarVariable name="terminate_on_discard" valueReference="14" causality="parameter" variability="tunable"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="error_at" valueReference="15" causality="parameter" variability="tunable"><Real start="1e9"/></ScalarVariable>
    <ScalarVariable name="fatal_at" valueReference="16" causality="parameter" variability="tunable"><Real start="1e9"/></ScalarVariable>
    <ScalarVariable name="pi" valueReference="17" causality="output" variability="constant" initial="exact"><Real start="3.141592653589793"/></ScalarVariable>
    <ScalarVariable name="twice_k" valueReference="18" causality="calculatedParameter" variability="fixed"><Real/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
