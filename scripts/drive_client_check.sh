#!/usr/bin/env bash
# examples/drive_client.py against `steercal drive` on 127.0.0.1 for 3 s (ctest's
# drive_client_example): the client must see every state packet in sequence.
#   scripts/drive_client_check.sh STEERCAL WORK_DIR
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
steercal=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
read -r in_port out_port < <(python3 -c '
import socket
a, b = socket.socket(type=socket.SOCK_DGRAM), socket.socket(type=socket.SOCK_DGRAM)
a.bind(("127.0.0.1", 0)); b.bind(("127.0.0.1", 0))
print(a.getsockname()[1], b.getsockname()[1])')
"$steercal" drive --vehicle "$root/data/vehicles/reference.yaml" \
  --maneuver "$root/data/maneuvers/drive-80kph.yaml" --duration 3 \
  --input "udp:127.0.0.1:$in_port" --send "udp:127.0.0.1:$out_port" --send-rate 100 \
  --summary "$work/summary.json" > "$work/drive.out" 2> "$work/drive.err" &
drive=$!
trap 'kill $drive 2> /dev/null || true' EXIT
python3 "$root/examples/drive_client.py" --to "127.0.0.1:$in_port" \
  --listen "127.0.0.1:$out_port" --seconds 20
wait $drive
python3 - "$work/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["steps"] == 3000, s
assert s["inputs"]["accepted"] > 0 and s["inputs"]["malformed"] == 0, s["inputs"]
PY
