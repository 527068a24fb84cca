# Real haptic devices: copy one snippet into your rig's `devices:` in place of the
# sim arm. Neither has run on real hardware yet (docs/real-rig-haptics.md: what each
# was checked against, and a first-run checklist).
#
# Novint Falcon over libusb (backend falcon, drivers/falcon/falcon_device.hpp):
#   haptic:
#     backend: falcon
#     index: 0                          # which Falcon (0403:cb48) on the bus
#     firmware: /opt/novint/novint.bin  # your copy of Novint's firmware; imp does not ship it
#     max_force_n: 8.0
#     counts_per_nm: 10000              # motor counts per N m (libnifalcon's gain, unmeasured:
#                                       #   imp calibrate haptic --force-gain-kg M measures it)
#     workspace: {min: [-0.05, -0.05, 0.075], max: [0.05, 0.05, 0.175]}
#     reconnect_ms: 1000                # unplugged or power lost: look for it again this often
#
# 3D Systems Touch / Phantom Omni through OpenHaptics (backend openhaptics,
# drivers/openhaptics/hd_device.hpp):
#   haptic:
#     backend: openhaptics
#     library: libHD.so                 # dlopened; absent: "OpenHaptics is not installed"
#     device: ""                        # the name from Touch Setup; empty: the default device
#     # max_force_n: 2.0                # optional: only lowers the device's HD_NOMINAL_MAX_FORCE
#     stale_ms: 50
