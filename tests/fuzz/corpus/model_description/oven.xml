<?xml version="1.0" encoding="UTF-8"?>
<!-- The microwave + electric oven of dissertation 5.3.1 as an FMI 2.0 co-simulation FMU; value references match oven.c. -->
<fmiModelDescription fmiVersion="2.0" modelName="oven" guid="{9c2d41e7-5b8a-4f3c-b6e0-7a1d3c5e8f92}"
  description="Microwave and electric oven: timer knob, 14 buttons, LCD with time, temperature and power"
  generationTool="IMP" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="oven" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="120" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="start" valueReference="0" causality="input" variability="discrete" description="start presses: start cooking, +30 s while cooking, express 30 s at 1000 W with no function (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="stop" valueReference="1" causality="input" variability="discrete" description="stop presses: pause while cooking, else clear (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="microwave" valueReference="2" causality="input" variability="discrete" description="microwave function (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="grill" valueReference="3" causality="input" variability="discrete" description="grill function (230 degC) (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="convection" valueReference="4" causality="input" variability="discrete" description="convection (hot air) function (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="combi_grill" valueReference="5" causality="input" variability="discrete" description="microwave + grill (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="combi_convection" valueReference="6" causality="input" variability="discrete" description="microwave + convection (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="defrost" valueReference="7" causality="input" variability="discrete" description="defrost (180 W) (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temp_up" valueReference="8" causality="input" variability="discrete" description="convection temperature +10 degC (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temp_down" valueReference="9" causality="input" variability="discrete" description="convection temperature -10 degC (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="power_up" valueReference="10" causality="input" variability="discrete" description="microwave power up a level (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="power_down" valueReference="11" causality="input" variability="discrete" description="microwave power down a level (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="light" valueReference="12" causality="input" variability="discrete" description="cavity light toggle (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="clock" valueReference="13" causality="input" variability="discrete" description="show/hide the clock while idle (press counter)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="door" valueReference="14" causality="input" variability="discrete" description="door open/close toggles (counter); opening pauses cooking">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="knob" valueReference="15" causality="input" variability="discrete" description="timer knob detents (signed counter): +/-10 s below 10 min, 30 s to 30 min, 1 min to 90 min">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="heat_rate" valueReference="20" causality="parameter" variability="fixed" description="cavity heating rate [degC/s]">
      <Real start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="cool_rate" valueReference="21" causality="parameter" variability="fixed" description="cavity cooling rate [degC/s]">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="ambient" valueReference="22" causality="parameter" variability="fixed" description="ambient temperature [degC]">
      <Real start="20"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="30" causality="output" variability="discrete" description="0 idle, 1 setting, 2 cooking, 3 paused, 4 done">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="function" valueReference="31" causality="output" variability="discrete" description="0 none, 1 microwave, 2 grill, 3 convection, 4 combi_grill, 5 combi_convection, 6 defrost">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="md" valueReference="32" causality="output" variability="discrete" description="LCD digit 1: minutes tens (clock: hours tens; -1 blank)">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="mu" valueReference="33" causality="output" variability="discrete" description="LCD digit 2">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="sd" valueReference="34" causality="output" variability="discrete" description="LCD digit 3">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="su" valueReference="35" causality="output" variability="discrete" description="LCD digit 4">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="colon" valueReference="36" causality="output" variability="discrete" description="LCD colon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="lcd_temp" valueReference="37" causality="output" variability="discrete" description="LCD temperature [degC], 0 = not shown">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="lcd_power" valueReference="38" causality="output" variability="discrete" description="LCD power [W], 0 = not shown">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="icon_micro" valueReference="39" causality="output" variability="discrete" description="microwave icon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="icon_grill" valueReference="40" causality="output" variability="discrete" description="grill icon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="icon_fan" valueReference="41" causality="output" variability="discrete" description="convection fan icon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="icon_defrost" valueReference="42" causality="output" variability="discrete" description="defrost icon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="lamp" valueReference="43" causality="output" variability="discrete" description="cavity lamp">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="door_open" valueReference="44" causality="output" variability="discrete" description="door state">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="turntable" valueReference="45" causality="output" variability="discrete" description="turntable turning">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="beep" valueReference="46" causality="output" variability="discrete" description="beeps so far (counter: +3 when a job ends)">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cavity_temperature" valueReference="47" causality="output" variability="continuous" description="cavity temperature [degC]">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="timer" valueReference="48" causality="output" variability="discrete" description="timer [s], 0..5400">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="setpoint" valueReference="49" causality="output" variability="discrete" description="convection temperature setpoint [degC], 100..230">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="power_w" valueReference="50" causality="output" variability="discrete" description="microwave power of the function [W]">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
