# Image-based background of the haptic desk (dissertation §3.2, §6.3.1): the proxy and
# how `imp capture-scene` picks the views it keeps. Keys: runtime/ibr/ibr_config.hpp.
proxy: !include ../scenes/haptic-desk-proxy.yaml
capture:
  min_move_m: 0.01     # a view is kept when its camera moved this far from every kept one ...
  min_turn_deg: 4      # ... or looks this much away from each of them
  max_images: 121      # as in §6.7
  eyes: left           # left | both: which eye's images are stored
  max_rms_px: 1.5      # tracked poses with a larger corner residual are not kept
  preview_every: 30    # frames between previews (PNG under the dataset's preview/)
