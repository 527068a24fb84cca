#!/usr/bin/env bash
# systemd/imp.service must verify clean and keep the exposure the README states, 1.6,
# in `systemd-analyze security` (the unit's ExecStart points at the installed binary,
# so it is checked with the freshly built one instead). scripts/setup installs
# systemd-analyze (package systemd); without it this check fails rather than pass
# having checked nothing.
set -euo pipefail
src="${1:-}" imp="${2:-}"
if ! command -v systemd-analyze >/dev/null; then
  echo "systemd-analyze is not installed (Debian package systemd; scripts/setup installs it)"
  exit 1
fi
# Every DeviceAllow= must be a device class (char-NAME / block-NAME, names as in
# /proc/devices) or a device node: systemd drops anything else at start with only a
# warning (bpf-devices.c: "... is not a device"), and systemd-analyze verify says nothing.
bad_device_allow() {
  local unit="$1" line spec
  while IFS= read -r line; do
    spec=${line#DeviceAllow=}
    spec=${spec%% *}
    [ -z "$spec" ] && continue
    if [[ "$spec" =~ ^(char|block)-[A-Za-z0-9_*.-]+$ ]]; then continue; fi
    if [[ "$spec" == /dev/* ]] && { [ -c "$spec" ] || [ -b "$spec" ]; }; then continue; fi
    echo "$unit: DeviceAllow=$spec is neither a char-/block- class nor a device node (systemd would drop it)"
  done < <(grep -E '^[[:space:]]*DeviceAllow=' "$unit" | sed 's/^[[:space:]]*//')
}
if [ "${1:-}" = "--device-allow" ]; then  # the check alone, on the units given
  shift
  out=$(for u in "$@"; do bad_device_allow "$u"; done)
  [ -z "$out" ] || { echo "$out"; exit 1; }
  exit 0
fi
out=$(for u in "$src"/systemd/*.service; do bad_device_allow "$u"; done)
[ -z "$out" ] || { echo "$out"; exit 1; }
echo "DeviceAllow: every entry of the shipped units is a device class or node"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed "s|/usr/local/bin/imp|$imp|" "$src/systemd/imp.service" > "$tmp/imp.service"
cp "$src/systemd/imp.socket" "$tmp/imp.socket"
out=$(systemd-analyze verify "$tmp/imp.service" "$tmp/imp.socket" 2>&1) || { echo "$out"; exit 1; }
[ -z "$out" ] || { echo "systemd-analyze verify is not clean:"; echo "$out"; exit 1; }
exposure=$(systemd-analyze security --offline=yes "$tmp/imp.service" 2>/dev/null | sed -n 's/.*Overall exposure level for imp.service: \([0-9.]*\).*/\1/p')
max=1.6
echo "systemd-analyze security: exposure ${exposure:-unknown} (at most $max)"
awk -v e="$exposure" -v m="$max" 'BEGIN { exit !(e != "" && e + 0 <= m + 0) }'
