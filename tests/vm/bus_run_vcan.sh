#!/bin/sh
# Runs inside the VM: a short platoon scenario as 5 greenwave-ecu processes plus the host on
# real SocketCAN (vcan1..vcan5), lockstep, while can-utils' candump records every interface.
# Must show: the run completes; its per-vehicle results equal those of the same run on ubus,
# and so do the frames on every channel; candump (the kernel's view of each bus) saw exactly
# the frames the host logged, each once.
#   bus_run_vcan.sh GREENWAVE GREENWAVE_ECU SCENARIO OUT_DIR
set -eu
. "$(dirname "$0")/can_receivers.sh"
gw=$1; ecu=$2; scen=$3; out=$4
n=5
rm -rf "$out/vcan" "$out/ubus" "$out/candump"
mkdir -p "$out/candump"
# ubus maps its rings from a tmpfs (the shared folders here are 9p, which cannot mmap shared).
mkdir -p /dev/shm
mountpoint -q /dev/shm || mount -t tmpfs tmpfs /dev/shm
for k in $(seq 1 $n); do
  ip link add "vcan$k" type vcan
  ip link set "vcan$k" up
  before=$(can_receivers "vcan$k")
  # -r: a 16 MiB receive buffer (as root, SO_RCVBUFFORCE): lockstep bursts outrun an emulated
  # candump, and a dropped frame would be a false difference.
  candump -r 16777216 -L "vcan$k" >"$out/candump/vcan$k.log" &
  pids="${pids:-} $!"
  wait_for_receiver "vcan$k" "$before"
done
"$gw" run --scenario "$scen" --out "$out/vcan" --bus socketcan:vcan --ecu-binary "$ecu" --no-plots --progress 0 \
  --deterministic
sleep 1
kill $pids 2>/dev/null || true
wait 2>/dev/null || true
GREENWAVE_UBUS_DIR=/dev/shm "$gw" run --scenario "$scen" --out "$out/ubus" --bus ubus --ecu-binary "$ecu" \
  --no-plots --progress 0 --deterministic
/usr/bin/python3 - "$out" "$n" <<'PY'
import json, sys
out, n = sys.argv[1], int(sys.argv[2])
a = json.load(open(f"{out}/vcan/summary.json"))
b = json.load(open(f"{out}/ubus/summary.json"))
assert a["transport"].startswith("socketcan"), a["transport"]
if a["vehicles"] != b["vehicles"]:
    for x, y in zip(a["vehicles"], b["vehicles"]):
        if x != y:
            sys.exit(f"vehicle {x['index']} differs between vcan and ubus: {x} vs {y}")
    sys.exit("vehicle lists differ")
def frames(path):  # "(ts) iface ID#DATA" -> "ID#DATA"
    return [l.split()[2] for l in open(path) if l.strip()]
# vcan on an SMP kernel delivers per CPU, so two sockets can see frames of different senders
# (and even of one sender that migrated between two writes) in a different order: the host's
# log is in the order the host read and wrote them, candump's in the order its socket got
# them. What must hold is that every frame is there, exactly once, in both.
from collections import Counter
moved = 0
for k in range(1, n + 1):
    ours = frames(f"{out}/vcan/can/gw{k:02}.log")
    kernel = frames(f"{out}/candump/vcan{k}.log")
    if Counter(ours) != Counter(kernel):
        missing = Counter(ours) - Counter(kernel)
        extra = Counter(kernel) - Counter(ours)
        sys.exit(f"vcan{k}: candump and the host log differ ({len(ours)} vs {len(kernel)} frames): "
                 f"only in the host log {list(missing.elements())[:5]}, only in candump {list(extra.elements())[:5]}")
    moved += sum(1 for p, q in zip(ours, kernel) if p != q)
    ubus = frames(f"{out}/ubus/can/gw{k:02}.log")
    if Counter(ours) != Counter(ubus):
        sys.exit(f"vcan{k}: frames differ from the ubus run's ({len(ours)} vs {len(ubus)})")
print(f"bus_run_vcan: {n} ECUs on vcan1..vcan{n}: results equal the ubus run's, and so do the frames; candump "
      f"saw each of the host's {sum(len(frames(f'{out}/candump/vcan{k}.log')) for k in range(1, n + 1))} frames "
      f"exactly once ({moved} at another position: SMP delivery order)")
PY
