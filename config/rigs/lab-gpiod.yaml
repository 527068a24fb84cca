# A lab rig with the glove switch and the knob's quadrature encoder on GPIO lines
# (e.g. a Raspberry Pi header or a USB GPIO adapter; libgpiod 1.6).
devices:
  camera:
    backend: v4l2
    left: {device: /dev/video0}
    right: {device: /dev/video2}
    calibration: ../calibration/sim-stereo.yaml
  switch:
    backend: gpiod
    chip: gpiochip0
    line: 17
    active_low: true          # the micro-switch pulls the line to ground
    bias: pull-up
    debounce_ms: 5
  encoder:
    backend: gpiod
    chip: gpiochip0
    lines: [22, 23]           # A, B
    bias: pull-up
    counts_per_revolution: 24
    transitions_per_count: 4  # one count per detent of a 24-detent encoder
  display:
    backend: file
    dir: frames
    every: 30
