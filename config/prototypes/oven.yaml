# The microwave + electric oven of dissertation 5.3.1: its control panel on a Plexiglas
# box, the timer knob on the encoder, the 14 buttons, the LCD and the function lights the
# compositor draws, wired to the oven FMU (runtime/behavior/models/oven/README.md).
# Prototype frame: origin at the centre of the panel, x right, y away from the
# participant, z up out of the panel. Metres. The panel lies on top of the box, as the
# hot mixer's does, so the desk board of config/boards/hot-mixer-desk.yaml fits around it.
name: oven
pose_on_board: {position: [0.0, 0.06, 0.10], rpy_deg: [0, 0, 0]}
body:
  size: [0.30, 0.20, 0.10]     # the Plexiglas box below the panel: z from -0.10 to 0
  color_rgb: [210, 214, 220]
tags:                            # on the panel, so the prototype is tracked on its own too
  - {id: 10, size: 0.04, position: [-0.12, 0.07, 0.0], rpy_deg: [0, 0, 0]}
  - {id: 11, size: 0.04, position: [ 0.12, 0.07, 0.0], rpy_deg: [0, 0, 0]}
controls:
  buttons:                       # row 1: functions; row 2: settings; row 3: stop, start
    - {id: microwave,        center: [-0.105, -0.005, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: grill,            center: [-0.075, -0.005, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: convection,       center: [-0.045, -0.005, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: combi_grill,      center: [-0.015, -0.005, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: combi_convection, center: [ 0.015, -0.005, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: defrost,          center: [ 0.045, -0.005, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: temp_down,        center: [-0.105, -0.040, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: temp_up,          center: [-0.075, -0.040, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: power_down,       center: [-0.045, -0.040, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: power_up,         center: [-0.015, -0.040, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: light,            center: [ 0.015, -0.040, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: clock,            center: [ 0.045, -0.040, 0], size: [0.022, 0.016], shape: rect, normal: [0, 0, 1]}
    - {id: stop,             center: [-0.090, -0.075, 0], size: [0.034, 0.018], shape: rect, normal: [0, 0, 1]}
    - {id: start,            center: [-0.030, -0.075, 0], size: [0.034, 0.018], shape: rect, normal: [0, 0, 1]}
  knobs:
    # Endless: 90 min is 160 detents (10 s to 10 min, 30 s to 30 min, 1 min to 90 min),
    # six and a half turns. 4 counts a detent on the rig's 96-count encoder: 15 deg a detent.
    - {id: timer_knob, center: [0.100, -0.040, 0], axis: [0, 0, 1], radius: 0.025, counts_per_detent: 4}
outputs:
  lcd:                           # the timer (or the clock while idle)
    center: [-0.030, 0.045, 0]
    size: [0.090, 0.032]
    digits: [md, mu, sd, su]
    colon: colon
  # The LCD atlas has the hot mixer's icons only; the oven's function icons and the lamp
  # are lights beside the LCD (on while the model's boolean is 1).
  leds:
    - {id: icon_micro,   center: [0.040, 0.055, 0], radius: 0.003}
    - {id: icon_grill,   center: [0.055, 0.055, 0], radius: 0.003}
    - {id: icon_fan,     center: [0.070, 0.055, 0], radius: 0.003}
    - {id: icon_defrost, center: [0.040, 0.035, 0], radius: 0.003}
    - {id: lamp,         center: [0.070, 0.035, 0], radius: 0.003}
# The oven FMU built from runtime/behavior/models/oven (its README lists every variable).
# Event names are the control ids above; state names are what the outputs and the study
# files (config/studies/oven-usability.yaml) read.
behavior:
  kind: fmu
  fmu: oven.fmu                # next to this file, else $IMP_FMU_PATH, else the build's fmus/
  step: 0.01                   # s, real time
  catch_up_steps: 10
  events:                      # Integer inputs are press counters: each event adds 1
    start: start
    stop: stop
    microwave: microwave
    grill: grill
    convection: convection
    combi_grill: combi_grill
    combi_convection: combi_convection
    defrost: defrost
    temp_up: temp_up
    temp_down: temp_down
    power_up: power_up
    power_down: power_down
    light: light
    clock: clock
    # The interaction stage sends the knob's angle; the FMU counts detents.
    timer_knob: {variable: knob, mode: detents, per_detent_deg: 15, wrap_deg: 360, type: integer}
  states:                      # what each value may be: the link checks every state frame against it
    mode: {variable: mode, type: integer, range: [0, 4]}            # 0 idle, 1 setting, 2 cooking, 3 paused, 4 done
    function: {variable: function, type: integer, range: [0, 6]}    # 0 none, 1 microwave, 2 grill, ... 6 defrost
    md: {variable: md, type: integer, range: [-1, 9]}               # LCD digits, -1 = blank
    mu: {variable: mu, type: integer, range: [-1, 9]}
    sd: {variable: sd, type: integer, range: [-1, 9]}
    su: {variable: su, type: integer, range: [-1, 9]}
    colon: {variable: colon, type: boolean}
    lcd_temp: {variable: lcd_temp, type: integer, range: [0, 250], unit: degC}
    lcd_power: {variable: lcd_power, type: integer, range: [0, 1000], unit: W}
    icon_micro: {variable: icon_micro, type: boolean}
    icon_grill: {variable: icon_grill, type: boolean}
    icon_fan: {variable: icon_fan, type: boolean}
    icon_defrost: {variable: icon_defrost, type: boolean}
    lamp: {variable: lamp, type: boolean}
    door_open: {variable: door_open, type: boolean}
    turntable: {variable: turntable, type: boolean}
    beep: {variable: beep, type: integer, range: [0, 1000000]}
    cavity_temperature: {variable: cavity_temperature, type: real, range: [-50, 300], unit: degC}
    timer: {variable: timer, type: integer, range: [0, 5400], unit: s}
    setpoint: {variable: setpoint, type: integer, range: [100, 230], unit: degC}
    power_w: {variable: power_w, type: integer, range: [0, 1000], unit: W}
