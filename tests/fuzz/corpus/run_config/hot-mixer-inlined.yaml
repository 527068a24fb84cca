# config/sim/hot-mixer.yaml with its !includes written out, for the fuzzer to mutate
# The embedded default run: the simulated rig with the hot-mixer prototype.
# `imp run` with no --config runs this; each part is its own readable file.
rig:
  # Which backend drives each device of the station. Here: everything simulated.
  devices:
    camera:
      backend: sim
      required: true
      calibration: ../calibration/sim-stereo.yaml
      fps: 30
      buffers: 4
      noise_sigma: 2.0       # grey levels, Gaussian per pixel
      blur_sigma: 0.6        # px
      exposure: 1.0          # gain on scene radiance
      supersample: 2         # render at 2x and average: anti-aliased edges
    switch:
      backend: sim
      debounce_ms: 5
    encoder:
      backend: sim
      counts_per_revolution: 96
    haptic:
      backend: sim
      required: false
    display:
      backend: file
      dir: frames           # under the run's --out directory
      every: 5              # every 5th frame as PNG
      video: frames.avi     # and every frame into one Motion-JPEG AVI (under --out); "" = none
board:
  # Tags on the desk around the prototype, in the board (desk) frame: x right,
  # y away from the participant, z up. A tag's frame: x right, y up as its bitmap
  # is seen, z out of the tag; size = edge of the black square, metres.
  family: tag36h11
  tags:
    - {id: 0, size: 0.05, position: [-0.24, -0.06, 0.0], rpy_deg: [0, 0, 0]}
    - {id: 1, size: 0.05, position: [ 0.24, -0.06, 0.0], rpy_deg: [0, 0, 0]}
    - {id: 2, size: 0.05, position: [-0.24,  0.18, 0.0], rpy_deg: [0, 0, 0]}
    - {id: 3, size: 0.05, position: [ 0.24,  0.18, 0.0], rpy_deg: [0, 0, 0]}
prototype:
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
scenario:
  # What happens on the simulated rig: the participant looks at the hot mixer,
  # presses power, waits for the self-test (1.5 s), presses timer + twice and 70 degC
  # with the gloved index finger (the micro-switch closes as the fingertip touches
  # the panel), then turns the knob.
  pace: realtime        # realtime: paced at the camera rate, like the behaviour model's clock; fast: as quick as the machine
  seed: 7               # image noise
  desk_color_rgb: [96, 84, 72]
  head:                 # left camera pose, board frame; keyframes interpolated linearly
    keyframes:
      - {t: 0.0, position: [ 0.00, -0.38, 0.50], look_at: [0.0, 0.05, 0.08]}
      - {t: 3.2, position: [ 0.05, -0.36, 0.48], look_at: [0.0, 0.05, 0.08]}
      - {t: 6.5, position: [-0.03, -0.40, 0.52], look_at: [0.0, 0.05, 0.08]}
  hand:
    color_rgb: [40, 170, 70]       # the glove's key colour
    finger_radius: 0.008
    finger_length: 0.075
    palm_radius: 0.028
    pointing: [-0.50, 0.75, -0.40] # knuckle -> fingertip, board frame
    fingertip:                     # the fingertip's keyframes, prototype frame
      - {t: 0.0, position: [ 0.100, -0.160, 0.080]}
      - {t: 0.8, position: [-0.115, -0.070, 0.020]}
      - {t: 1.0, position: [-0.115, -0.070, 0.002]}
      - {t: 1.3, position: [-0.115, -0.070, 0.020]}
      - {t: 2.8, position: [-0.035, -0.045, 0.020]}
      - {t: 3.0, position: [-0.035, -0.045, 0.002]}
      - {t: 3.25, position: [-0.035, -0.045, 0.015]}
      - {t: 3.5, position: [-0.035, -0.045, 0.002]}
      - {t: 3.8, position: [-0.035, -0.045, 0.020]}
      - {t: 4.3, position: [ 0.0125, -0.005, 0.020]}
      - {t: 4.5, position: [ 0.0125, -0.005, 0.002]}
      - {t: 4.8, position: [ 0.0125, -0.005, 0.020]}
      - {t: 5.3, position: [ 0.120, -0.150, 0.060]}
  switch:
    presses:                       # the micro-switch closes as the fingertip touches
      - {at: 1.00, hold: 0.20}
      - {at: 3.00, hold: 0.15}
      - {at: 3.50, hold: 0.15}
      - {at: 4.50, hold: 0.20}
  encoder:
    turns:
      - {at: 5.30, duration: 0.60, counts: 24}
  haptic:
    hand:
      stiffness: 200
      damping: 5
      targets:
        - {t: 0.0, position: [0.0, 0.0, 0.0]}
vision:
  # The glove's key colour and the fingertip search (dissertation 3.3, 4.2.5).
  # `imp calibrate color` estimates these from glove pixels; the values here match
  # the simulated glove, RGB [40, 170, 70] (finger) and its shaded palm.
  segmentation:
    key_hsi: [0.3686, 0.571, 0.34]  # hue (fraction of a turn, 1/3 = green), saturation, intensity
    weights: [0.002, 0.04, 0.03]    # kh, ks, ki: score = exp(-dH^2/kh - dS^2/ks - dI^2/ki)
    threshold: 0.3                  # t: a pixel is glove where the score is >= t
    closing_px: 0                   # hole filling (morphological closing) kernel; 0 = off
  fingertip:
    width_m: 0.016                  # the glove's index finger across; k follows the distance:
    run_fraction: 0.4               #   k = run_fraction * width_m * fx / Z (Z: the prototype's depth
                                    #   in the camera; about 6 px at 0.6 m here). A full-width k skips
                                    #   the rounded tip's narrower rows and can meet the knuckles first
    run_px: 6                       # k while no pose is known (and always, when width_m is 0)
    window_px: 200                  # tracking window around the previous tip; 0 = full frame only
    tip_direction: [-0.9, -0.45]    # image direction the finger points in (x right, y down): left and
                                    # up, as the participant holds it in the scripted presses
    tip_inset_px: 3.5               # the rounded end shows this far beyond the tip (finger leans into the view)
run:
  frames: 195          # 6.5 s at 30 Hz: power on, self-test, timer + twice, 70 degC, knob
  out: out
  # budget_hz: 90      # the CPU stages' deadline per frame; default: the camera's rate
render:                # the compositor (OpenGL ES 3): camera, product, model state, hand in front
  enabled: true        # false: the camera image with what the pipeline saw drawn on it (CPU)
  headless_platform: auto   # EGL for file/null displays: auto, surfaceless, device, default
  debug_overlay: false # also draw detected tags, fingertips and the status line
  highlight_hovered: true
  hand_in_front: true
  # model: {file: mixer-body.glb, position: [0, 0, 0], rpy_deg: [90, 0, 0]}  # glTF body
tracking:              # marker tracking (all optional): detector, ROI, LM, pose filter
  family: tag36h11
  decimate: 2
  threads: 1
  min_white_black_diff: 20   # grey levels of local contrast: above the cameras' noise
  full_frame_every: 15
  huber_px: 4
  filter: {enabled: false, min_cutoff_hz: 1.0, beta: 0.5}
