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
  # frames: one element per event, one per state, in the order below); `imp sim-peer` plays it.
  tcp: {bind: 127.0.0.1, port: 25000, format: raw, element: double, byte_order: little}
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
    speed: {variable: knob_angle, mode: set}   # the knob's angle in degrees
  states:
    mode: mode
    OR: OR
    md: md
    mu: mu
    sd: sd
    su: su
    colon: colon
    icon_timer: icon_timer
    icon_weigh: icon_weigh
    icon_knead: icon_knead
    icon_reverse: icon_reverse
    VEL_desired: VEL_desired
    motor_speed: motor_speed
    "led[1]": "led[1]"
    "led[2]": "led[2]"
    "led[3]": "led[3]"
    "led[4]": "led[4]"
    "led[5]": "led[5]"
    "led[6]": "led[6]"
    "led[7]": "led[7]"
    "led[8]": "led[8]"
    temperature: temperature
    timer: timer
