# The glove's key colour and the fingertip search (dissertation 3.3, 4.2.5).
# `imp calibrate color` estimates these from glove pixels; the values here match
# the simulated glove, RGB [40, 170, 70] (finger) and its shaded palm.
segmentation:
  key_hsi: [0.3686, 0.571, 0.34]  # hue (fraction of a turn, 1/3 = green), saturation, intensity
  weights: [0.002, 0.04, 0.03]    # kh, ks, ki: score = exp(-dH^2/kh - dS^2/ks - dI^2/ki)
  threshold: 0.3                  # t: a pixel is glove where the score is >= t
  closing_px: 0                   # hole filling (morphological closing) kernel; 0 = off
fingertip:
  run_px: 6                       # k: pixels of finger across, near the tip
  window_px: 200                  # tracking window around the previous tip; 0 = full frame only
  tip_direction: [-1, 0]          # image direction the finger points in (x right, y down): left, as
                                  # the scripted presses show it (it leans into the view, so the tip is its left end)
  tip_inset_px: 3                 # the rounded end shows this far beyond the tip (finger leans into the view)
