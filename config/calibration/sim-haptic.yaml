# Where the simulated haptic arm stands on the desk: T_board_base, its base frame in the
# board (desk) frame (dissertation §6.3.2; `imp calibrate haptic` writes files like this
# one for a real device). An assumption of the simulated rig, not a measurement: the arm's
# base sits on the desk surface (z = 0) to the right of the hot mixer, 0.40 m right of the
# board's origin, turned by -90 deg about z so that it reaches towards -x (the hot mixer's
# right side, x = 0.15) instead of towards the participant. Its workspace centre, (0, -0.17,
# 0.06) in its base frame, is then at (0.23, 0.06, 0.06) on the desk, inside the cameras'
# view of the board. The sim camera does not draw the arm.
T_board_base: {position: [0.40, 0.06, 0.0], rpy_deg: [0, 0, -90]}
method: manual
