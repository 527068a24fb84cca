# The visuo-haptic masks and the virtual tool of the haptic desk (dissertation 6.5, 6.6).
# Keys: runtime/vhmr/vhmr_settings.hpp, device_mask.hpp and tool_model.hpp.
device:
  base: {position: [0.0, 0.05, 0.0], rpy_deg: [0, 0, 0]}   # the haptic calibration (6.3.2): T_board_base
  base_block: [0.15, 0.17, 0.035]   # the heavy foot under joint 0
  inflate_m: 0.004                  # every radius and the block grown by this
  inflate_px: 3                     # then the mask dilated by this
tool:                               # in the stylus tip frame; the stylus runs 60 deg down along -y
  color_rgb: [205, 170, 60]
  handle: {from: [0, 0.03, 0.052], to: [0, 0, 0], radius: 0.010}
  shaft: {from: [0, 0, 0], to: [0, -0.035, -0.061], radius: 0.005}
# The background capture `imp run` erases the device with (relative to where imp runs):
#   imp capture-scene --config config/sim/vhmr-capture.yaml --out out/scene
# `imp bench vhmr` takes its own (--dataset, default OUT/scene).
dataset: out/scene
