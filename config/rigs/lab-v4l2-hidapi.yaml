# A lab rig: the HMD's two USB cameras (V4L2), a Griffin PowerMate knob with its push
# button as the glove switch stand-in; PNG output until the compositor's display
# backends exist. Use with a run config like sim/hot-mixer.yaml whose `rig:` includes
# this file (see README: "Wiring a real rig"). The file keeps its name, but the knob is
# not a HID device to Linux: the HID core ignores 077d:0410 (hid-quirks.c
# hid_ignore_list) and drivers/input/misc/powermate.c makes it an input device, so both
# read its event node (backend evdev; docs/real-rig-input.md has the first-run
# checklist). A HID glove would stay `backend: hidapi` with its own vid/pid and report.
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
    backend: evdev
    # By USB ids (any PowerMate); or one knob by its stable path, as `ls /dev/input/by-id`
    # lists it, e.g. device: /dev/input/by-id/usb-Griffin_Technology__Inc._Griffin_PowerMate-event-if00
    # (what udev makes of the PowerMate's USB strings: check the name on the lab PC)
    vid: 077d
    pid: "0410"
    key: BTN_0                # powermate.c reports the press as BTN_0
    debounce_ms: 5
  encoder:
    backend: evdev
    vid: 077d
    pid: "0410"
    axis: REL_DIAL            # and the rotation as REL_DIAL
    # powermate.c's header: "approximately 94 \"clicks\" for one full rotation" (its
    # author's measurement; Griffin say it loses a pulse or two on a direction change).
    counts_per_revolution: 94
  haptic:
    backend: "null"
  display:
    backend: file
    dir: frames
    every: 30
