# The simulated rig of the visuo-haptic desk: rig.yaml, and the camera also renders each
# view without the haptic device (ground truth `background`, to score camouflage against).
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
    truth_background: true  # also render each view without the device (scoring only)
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
