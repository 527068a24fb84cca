# The hot mixer of dissertation 4.3: its rapid prototype on the desk, the controls
# on its top panel and the output elements the compositor draws.
# Prototype frame: origin at the centre of the top panel, x right, y away from the
# participant, z up out of the panel. Metres.
name: hot-mixer
pose_on_board: {position: [0.0, 0.06, 0.10], rpy_deg: [0, 0, 0]}
body:
  size: [0.30, 0.20, 0.10]     # the box below the panel: z from -0.10 to 0
  color_rgb: [225, 225, 228]
tags:                            # on the panel, so the prototype is tracked on its own too
  - {id: 10, size: 0.04, position: [-0.12, 0.07, 0.0], rpy_deg: [0, 0, 0]}
  - {id: 11, size: 0.04, position: [ 0.12, 0.07, 0.0], rpy_deg: [0, 0, 0]}
controls:
  buttons:
    - {id: power,       center: [-0.115, -0.070, 0], size: [0.022, 0.022], shape: circle, normal: [0, 0, 1]}
    - {id: timer_minus, center: [-0.060, -0.045, 0], size: [0.020, 0.014], shape: rect, normal: [0, 0, 1]}
    - {id: timer_plus,  center: [-0.035, -0.045, 0], size: [0.020, 0.014], shape: rect, normal: [0, 0, 1]}
    - {id: turbo,       center: [ 0.000, -0.045, 0], size: [0.020, 0.014], shape: rect, normal: [0, 0, 1]}
    - {id: weigh,       center: [ 0.025, -0.045, 0], size: [0.020, 0.014], shape: rect, normal: [0, 0, 1]}
    - {id: knead,       center: [ 0.050, -0.045, 0], size: [0.020, 0.014], shape: rect, normal: [0, 0, 1]}
    - {id: reverse,     center: [ 0.075, -0.045, 0], size: [0.020, 0.014], shape: rect, normal: [0, 0, 1]}
    - {id: temp_37,     center: [-0.0875, -0.005, 0], size: [0.020, 0.012], shape: rect, normal: [0, 0, 1]}
    - {id: temp_40,     center: [-0.0625, -0.005, 0], size: [0.020, 0.012], shape: rect, normal: [0, 0, 1]}
    - {id: temp_50,     center: [-0.0375, -0.005, 0], size: [0.020, 0.012], shape: rect, normal: [0, 0, 1]}
    - {id: temp_60,     center: [-0.0125, -0.005, 0], size: [0.020, 0.012], shape: rect, normal: [0, 0, 1]}
    - {id: temp_70,     center: [ 0.0125, -0.005, 0], size: [0.020, 0.012], shape: rect, normal: [0, 0, 1]}
    - {id: temp_80,     center: [ 0.0375, -0.005, 0], size: [0.020, 0.012], shape: rect, normal: [0, 0, 1]}
    - {id: temp_90,     center: [ 0.0625, -0.005, 0], size: [0.020, 0.012], shape: rect, normal: [0, 0, 1]}
    - {id: temp_100,    center: [ 0.0875, -0.005, 0], size: [0.020, 0.012], shape: rect, normal: [0, 0, 1]}
  knobs:
    - {id: speed, center: [0.110, -0.060, 0], axis: [0, 0, 1], radius: 0.025,
       counts_per_detent: 4, angle_range_deg: [0, 300]}
outputs:
  lcd:
    center: [0.0, 0.045, 0]
    size: [0.090, 0.032]
    digits: [md, mu, sd, su]
    colon: colon
    icons: [icon_timer, icon_weigh, icon_knead, icon_reverse]
  leds:
    - {id: "led[1]", center: [-0.0875, 0.013, 0], radius: 0.003}
    - {id: "led[2]", center: [-0.0625, 0.013, 0], radius: 0.003}
    - {id: "led[3]", center: [-0.0375, 0.013, 0], radius: 0.003}
    - {id: "led[4]", center: [-0.0125, 0.013, 0], radius: 0.003}
    - {id: "led[5]", center: [ 0.0125, 0.013, 0], radius: 0.003}
    - {id: "led[6]", center: [ 0.0375, 0.013, 0], radius: 0.003}
    - {id: "led[7]", center: [ 0.0625, 0.013, 0], radius: 0.003}
    - {id: "led[8]", center: [ 0.0875, 0.013, 0], radius: 0.003}
  knob_orientation: {knob: speed, state: OR}
# The product's behaviour runs in its own model (dissertation 4.2.1), here the hot-mixer FMU
# built from runtime/behavior/models/hot_mixer (its README lists every variable). Event names
# are the control ids above; state names are what the outputs above draw.
behavior:
  kind: fmu
  fmu: hot_mixer.fmu           # next to this file, else $IMP_FMU_PATH, else the build's fmus/
  step: 0.01                   # s, real time
  catch_up_steps: 10
  # With `kind: tcp` a live Simulink model connects here instead (TCP/IP Send/Receive blocks, raw
  # frames: one element per event, one per state, in the order below; `imp behavior layout` prints
  # both tables); `imp sim-peer` plays it. Big-endian: the blocks' default.
  tcp: {bind: 127.0.0.1, port: 25000, format: raw, element: double, byte_order: big}
  events:                      # Integer inputs are press counters: each event adds 1
    power: power
    timer_minus: timer_minus
    timer_plus: timer_plus
    turbo: turbo
    weigh: weigh
    knead: knead
    reverse: reverse
    temp_37: temp_37
    temp_40: temp_40
    temp_50: temp_50
    temp_60: temp_60
    temp_70: temp_70
    temp_80: temp_80
    temp_90: temp_90
    temp_100: temp_100
    speed: {variable: knob_angle, mode: set, type: real, range: [0, 300], unit: deg}   # the knob's angle
  states:                      # what each value may be: the link checks every state frame against it
    mode: {variable: mode, type: integer, range: [0, 2]}            # 0 OFF, 1 TEST, 2 ON
    OR: {variable: OR, type: real, range: [0, 300], unit: deg}      # knob orientation, snapped
    md: {variable: md, type: integer, range: [-1, 9]}               # LCD digits, -1 = blank
    mu: {variable: mu, type: integer, range: [-1, 9]}
    sd: {variable: sd, type: integer, range: [-1, 9]}
    su: {variable: su, type: integer, range: [-1, 9]}
    colon: {variable: colon, type: boolean}
    icon_timer: {variable: icon_timer, type: boolean}
    icon_weigh: {variable: icon_weigh, type: boolean}
    icon_knead: {variable: icon_knead, type: boolean}
    icon_reverse: {variable: icon_reverse, type: boolean}
    VEL_desired: {variable: VEL_desired, type: real, range: [-10200, 10200], unit: rpm}
    motor_speed: {variable: motor_speed, type: real, range: [-12000, 12000], unit: rpm}
    "led[1]": {variable: "led[1]", type: integer, range: [0, 2]}    # 0 off, 1 on, 2 flashing
    "led[2]": {variable: "led[2]", type: integer, range: [0, 2]}
    "led[3]": {variable: "led[3]", type: integer, range: [0, 2]}
    "led[4]": {variable: "led[4]", type: integer, range: [0, 2]}
    "led[5]": {variable: "led[5]", type: integer, range: [0, 2]}
    "led[6]": {variable: "led[6]", type: integer, range: [0, 2]}
    "led[7]": {variable: "led[7]", type: integer, range: [0, 2]}
    "led[8]": {variable: "led[8]", type: integer, range: [0, 2]}
    temperature: {variable: temperature, type: real, range: [-50, 150], unit: degC}
    timer: {variable: timer, type: integer, range: [0, 3600], unit: s}
