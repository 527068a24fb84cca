# A lab rig: the HMD's two USB cameras (V4L2), a PowerMate-style HID knob with its
# push button as the glove switch stand-in, or a HID glove; PNG output until the
# compositor's display backends exist. Use with a run config like sim/hot-mixer.yaml
# whose `rig:` includes this file (see README: "Wiring a real rig").
devices:
  camera:
    backend: v4l2
    left: {device: /dev/v4l/by-id/usb-Vuzix_CamAR_left-video-index0}
    right: {device: /dev/v4l/by-id/usb-Vuzix_CamAR_right-video-index0}
    width: 800
    height: 600
    fps: 30
    format: YUYV              # or MJPG
    buffers: 4
    # pair_tolerance_ms: left out - half the frame period the cameras report, plus 1 ms
    calibration: ../calibration/sim-stereo.yaml   # replace with `imp calibrate stereo` output
    # Fixed exposure and white balance for the key colour (§3.3): setting them turns the
    # camera's auto modes off first. exposure in 100 us units (156 = 15.6 ms, under the
    # 33 ms frame), white_balance in kelvin; `imp devices` lists each camera's ranges.
    # saturation up: a saturated glove segments better (§6.5.2).
    controls: {exposure: 156, white_balance: 4600, saturation: 180}
    reopen_backoff_s: [0.25, 4]                   # an unplugged camera: retried after 0.25 s, doubling to 4 s
  switch:
    backend: hidapi
    vid: 077d
    pid: 0410
    report: {switch_byte: 0, switch_bit: 0}
    debounce_ms: 5
  encoder:
    backend: hidapi
    vid: 077d
    pid: 0410
    report: {dial_byte: 1}
    counts_per_revolution: 96
  haptic:
    backend: "null"
  display:
    backend: file
    dir: frames
    every: 30
