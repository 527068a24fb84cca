# Scene capture of the haptic desk (dissertation §6.3.1): the same room with the
# device off the desk (no `haptic.base`), the head sweeping the region the participant
# will look from - four rows of viewpoints, left to right and back - for
# `imp capture-scene` to store images and tracked poses of.
pace: realtime
seed: 11
background: !include haptic-desk-room.yaml
head:
  keyframes:
    - {t: 0.0, position: [-0.16, -0.40, 0.42], look_at: [-0.04, 0.16, 0.08]}
    - {t: 2.0, position: [ 0.16, -0.40, 0.42], look_at: [ 0.04, 0.16, 0.08]}
    - {t: 2.5, position: [ 0.16, -0.44, 0.47], look_at: [ 0.04, 0.16, 0.10]}
    - {t: 4.5, position: [-0.16, -0.44, 0.47], look_at: [-0.04, 0.16, 0.10]}
    - {t: 5.0, position: [-0.16, -0.48, 0.52], look_at: [-0.04, 0.16, 0.12]}
    - {t: 7.0, position: [ 0.16, -0.48, 0.52], look_at: [ 0.04, 0.16, 0.12]}
    - {t: 7.5, position: [ 0.10, -0.36, 0.37], look_at: [ 0.03, 0.16, 0.06]}
    - {t: 9.5, position: [-0.10, -0.36, 0.37], look_at: [-0.03, 0.16, 0.06]}
