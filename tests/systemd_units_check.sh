#!/usr/bin/env bash
# systemd/imp.service must verify clean and keep an exposure of at most 3.0 in
# `systemd-analyze security` (the unit's ExecStart points at the installed binary,
# so it is checked with the freshly built one instead).
set -euo pipefail
src="$1" imp="$2"
if ! command -v systemd-analyze >/dev/null; then
  echo "systemd-analyze not installed; nothing checked"
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed "s|/usr/local/bin/imp|$imp|" "$src/systemd/imp.service" > "$tmp/imp.service"
cp "$src/systemd/imp.socket" "$tmp/imp.socket"
out=$(systemd-analyze verify "$tmp/imp.service" "$tmp/imp.socket" 2>&1) || { echo "$out"; exit 1; }
[ -z "$out" ] || { echo "systemd-analyze verify is not clean:"; echo "$out"; exit 1; }
exposure=$(systemd-analyze security --offline=yes "$tmp/imp.service" 2>/dev/null | sed -n 's/.*Overall exposure level for imp.service: \([0-9.]*\).*/\1/p')
echo "systemd-analyze security: exposure $exposure"
awk -v e="$exposure" 'BEGIN { exit !(e != "" && e <= 3.0) }'
