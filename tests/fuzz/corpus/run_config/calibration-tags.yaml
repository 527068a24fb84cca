# Simulated calibration session (tags target): the head visits 12 viewpoints,
# one per second; frames at whole seconds are the views to calibrate from.
# Render them with: imp run --config config/sim/calibration-tags.yaml --record DIR
rig: !include rig.yaml
board: !include ../boards/calibration-grid.yaml
scenario:
  seed: 3
  desk_color_rgb: [120, 110, 100]
  head:
    keyframes:
    - {t: 0.0, position: [-0.135, -0.216, 0.282], look_at: [-0.030, -0.020, 0.0]}
    - {t: 1.0, position: [-0.049, -0.277, 0.312], look_at: [-0.010, -0.020, 0.0]}
    - {t: 2.0, position: [0.064, -0.301, 0.342], look_at: [0.010, -0.020, 0.0]}
    - {t: 3.0, position: [0.142, -0.211, 0.282], look_at: [0.030, -0.020, 0.0]}
    - {t: 4.0, position: [-0.104, -0.167, 0.371], look_at: [-0.030, 0.000, 0.0]}
    - {t: 5.0, position: [-0.038, -0.213, 0.406], look_at: [-0.010, 0.000, 0.0]}
    - {t: 6.0, position: [0.037, -0.175, 0.336], look_at: [0.010, 0.000, 0.0]}
    - {t: 7.0, position: [0.110, -0.163, 0.371], look_at: [0.030, 0.000, 0.0]}
    - {t: 8.0, position: [-0.059, -0.094, 0.446], look_at: [-0.030, 0.020, 0.0]}
    - {t: 9.0, position: [-0.016, -0.091, 0.369], look_at: [-0.010, 0.020, 0.0]}
    - {t: 10.0, position: [0.021, -0.099, 0.408], look_at: [0.010, 0.020, 0.0]}
    - {t: 11.0, position: [0.062, -0.092, 0.446], look_at: [0.030, 0.020, 0.0]}
run:
  frames: 331
