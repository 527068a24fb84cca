# Where the simulated haptic arm stands on the visuo-haptic desk (config/sim/vhmr.yaml):
# T_board_base, its base frame in the board frame (dissertation 6.3.2; `imp calibrate
# haptic` writes files like this one for a real device). The scenario's arm stands there
# (scenarios/haptic-desk.yaml, haptic.base), and vhmr-masks.yaml's device.base says the same.
T_board_base: {position: [0.0, 0.05, 0.0], rpy_deg: [0, 0, 0]}
method: manual
