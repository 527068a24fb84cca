# A calibration jig beside the hot mixer, in the board (desk) frame: four tags within
# the simulated arm's reach, two of them raised on blocks (6 and 9 cm) so that the
# corners span a volume and the affine fit of the seed is determined too, and one tag
# out of reach (the user skips its corners). Used by config/sim/haptic-calibration.yaml.
family: tag36h11
tags:
  - {id: 20, size: 0.04, position: [0.19, 0.00, 0.00], rpy_deg: [0, 0, 0]}
  - {id: 21, size: 0.04, position: [0.27, 0.12, 0.00], rpy_deg: [0, 0, 0]}
  - {id: 22, size: 0.04, position: [0.20, 0.12, 0.06], rpy_deg: [0, 0, 0]}
  - {id: 23, size: 0.04, position: [0.27, 0.01, 0.09], rpy_deg: [0, 0, 0]}
  - {id: 24, size: 0.04, position: [-0.20, 0.10, 0.00], rpy_deg: [0, 0, 0]}
