<?xml version="1.0" encoding="UTF-8"?>
<!-- The hot mixer of dissertation 4.3.1 as an FMI 2.0 co-simulation FMU; value references match hot_mixer.c. -->
<fmiModelDescription fmiVersion="2.0" modelName="hot_mixer" guid="{4f1b7c2e-9d3a-4e61-a8c5-0b6d2f9e3a71}"
  description="Hot mixer behaviour: power/TEST/ON chart, timer, temperature, knob speed table, PID motor"
  generationTool="IMP" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="hot_mixer" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="power" valueReference="0" causality="input" variability="discrete" description="stand-by button presses: OFF->TEST, ON->OFF">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="timer_plus" valueReference="1" causality="input" variability="discrete" description="timer + presses">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="timer_minus" valueReference="2" causality="input" variability="discrete" description="timer - presses">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="turbo" valueReference="3" causality="input" variability="discrete" description="turbo button presses (toggle)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="weigh" valueReference="4" causality="input" variability="discrete" description="weighing button presses (toggle)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="knead" valueReference="5" causality="input" variability="discrete" description="kneading button presses (toggle)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="reverse" valueReference="6" causality="input" variability="discrete" description="counter-clockwise button presses (toggle)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temp_37" valueReference="7" causality="input" variability="discrete" description="37 degC button presses (needs a timer)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temp_40" valueReference="8" causality="input" variability="discrete" description="40 degC button presses (needs a timer)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temp_50" valueReference="9" causality="input" variability="discrete" description="50 degC button presses (needs a timer)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temp_60" valueReference="10" causality="input" variability="discrete" description="60 degC button presses (needs a timer)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temp_70" valueReference="11" causality="input" variability="discrete" description="70 degC button presses (needs a timer)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temp_80" valueReference="12" causality="input" variability="discrete" description="80 degC button presses (needs a timer)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temp_90" valueReference="13" causality="input" variability="discrete" description="90 degC button presses (needs a timer)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temp_100" valueReference="14" causality="input" variability="discrete" description="100 degC button presses (needs a timer)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="knob_angle" valueReference="15" causality="input" variability="continuous" description="speed knob angle [deg], 0..300">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="test_duration" valueReference="16" causality="parameter" variability="fixed" description="TEST state length [s]">
      <Real start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="heat_rate" valueReference="17" causality="parameter" variability="fixed" description="bowl heating rate [degC/s]">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="cool_rate" valueReference="18" causality="parameter" variability="fixed" description="heat dissipation rate [degC/s]">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="ambient" valueReference="19" causality="parameter" variability="fixed" description="ambient temperature [degC]">
      <Real start="20"/>
    </ScalarVariable>
    <ScalarVariable name="motor_kp" valueReference="20" causality="parameter" variability="fixed" description="motor PID proportional gain">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="motor_ki" valueReference="21" causality="parameter" variability="fixed" description="motor PID integral gain [1/s]">
      <Real start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="motor_kd" valueReference="22" causality="parameter" variability="fixed" description="motor PID derivative gain [s]">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="motor_tau" valueReference="23" causality="parameter" variability="fixed" description="motor time constant [s]">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="30" causality="output" variability="discrete" description="0 OFF, 1 TEST, 2 ON">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="off_state" valueReference="31" causality="output" variability="discrete" description="OFF substate: 0 cold_off, 1 hot_dissipate, -1 not OFF">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="OR" valueReference="32" causality="output" variability="continuous" description="knob orientation [deg], snapped to the ORs table">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="md" valueReference="33" causality="output" variability="discrete" description="LCD minutes tens (-1 blank)">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="mu" valueReference="34" causality="output" variability="discrete" description="LCD minutes units (-1 blank)">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="sd" valueReference="35" causality="output" variability="discrete" description="LCD seconds tens (-1 blank)">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="su" valueReference="36" causality="output" variability="discrete" description="LCD seconds units (-1 blank)">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="colon" valueReference="37" causality="output" variability="discrete" description="LCD colon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="icon_timer" valueReference="38" causality="output" variability="discrete" description="timer icon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="icon_weigh" valueReference="39" causality="output" variability="discrete" description="weighing icon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="icon_knead" valueReference="40" causality="output" variability="discrete" description="kneading icon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="icon_reverse" valueReference="41" causality="output" variability="discrete" description="counter-clockwise icon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="icon_turbo" valueReference="42" causality="output" variability="discrete" description="turbo icon">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="VEL_desired" valueReference="43" causality="output" variability="continuous" description="desired motor speed [rpm] from the VELs/ORs table">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="motor_speed" valueReference="44" causality="output" variability="continuous" description="PID-controlled motor speed [rpm]">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="led[1]" valueReference="45" causality="output" variability="discrete" description="temperature LED: 0 off, 1 on, 2 flashing">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="led[2]" valueReference="46" causality="output" variability="discrete" description="temperature LED: 0 off, 1 on, 2 flashing">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="led[3]" valueReference="47" causality="output" variability="discrete" description="temperature LED: 0 off, 1 on, 2 flashing">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="led[4]" valueReference="48" causality="output" variability="discrete" description="temperature LED: 0 off, 1 on, 2 flashing">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="led[5]" valueReference="49" causality="output" variability="discrete" description="temperature LED: 0 off, 1 on, 2 flashing">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="led[6]" valueReference="50" causality="output" variability="discrete" description="temperature LED: 0 off, 1 on, 2 flashing">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="led[7]" valueReference="51" causality="output" variability="discrete" description="temperature LED: 0 off, 1 on, 2 flashing">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="led[8]" valueReference="52" causality="output" variability="discrete" description="temperature LED: 0 off, 1 on, 2 flashing">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="temperature" valueReference="53" causality="output" variability="continuous" description="bowl temperature [degC]">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="target_temperature" valueReference="54" causality="output" variability="continuous" description="selected temperature [degC], 0 none">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="timer" valueReference="55" causality="output" variability="discrete" description="timer [s], 0..3600">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="job_done" valueReference="56" causality="output" variability="discrete" description="the timer ran out; the motor waits for the knob at 0">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
