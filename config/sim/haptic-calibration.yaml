# `imp calibrate haptic --config config/sim/haptic-calibration.yaml --out FILE` on the
# simulated rig: the scripted user samples every reachable corner of the calibration
# jig three times (0.5 mm tip noise) and skips the tag out of reach.
rig: !include rig.yaml
board: !include ../boards/haptic-calibration.yaml
scenario: !include scenarios/haptic-calibration.yaml
