# The glove's key colour and the fingertip search (dissertation 3.3, 4.2.5).
# `imp calibrate color` estimates these from glove pixels; the values here match
# the simulated glove, RGB [40, 170, 70] (finger) and its shaded palm.
segmentation:
  key_hsi: [0.3686, 0.571, 0.34]  # hue (fraction of a turn, 1/3 = green), saturation, intensity
  weights: [0.002, 0.04, 0.03]    # kh, ks, ki: score = exp(-dH^2/kh - dS^2/ks - dI^2/ki)
  threshold: 0.3                  # t: a pixel is glove where the score is >= t
  closing_px: 0                   # hole filling (morphological closing) kernel; 0 = off
fingertip:
  width_m: 0.016                  # the glove's index finger across; k follows the distance:
  run_fraction: 0.4               #   k = run_fraction * width_m * fx / Z (Z: the prototype's depth
                                  #   in the camera; about 6 px at 0.6 m here). A full-width k skips
                                  #   the rounded tip's narrower rows and can meet the knuckles first
  run_px: 6                       # k while no pose is known (and always, when width_m is 0)
  window_px: 200                  # tracking window around the previous tip; 0 = full frame only
  tip_direction: [-0.9, -0.45]    # image direction the finger points in (x right, y down): left and
                                  # up, as the participant holds it in the scripted presses
  tip_inset_px: 3.5               # the rounded end shows this far beyond the tip (finger leans into the view)
