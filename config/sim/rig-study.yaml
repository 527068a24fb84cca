# The simulated rig of `imp study simulate`: the station of rig.yaml with the camera at
# 10 Hz and drawn without supersampling - a simulated study is some 3000 s x fps of
# frames, and the synthetic camera is most of each - and nothing displayed: each session
# records its own video (session.video) in its folder.
devices:
  camera:
    backend: sim
    required: true
    calibration: ../calibration/sim-stereo.yaml
    fps: 10
    buffers: 4
    noise_sigma: 2.0
    blur_sigma: 0.6
    exposure: 1.0
    supersample: 1
  switch:
    backend: sim
    debounce_ms: 5
  encoder:
    backend: sim
    counts_per_revolution: 96
  display:
    backend: null
