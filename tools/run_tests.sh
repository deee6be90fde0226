#!/usr/bin/env bash
# The full test suite: installs dependencies, builds the `cortex-m7` preset (the ECU image for
# the emulated Cortex-M7 that the `target` tests boot in QEMU) and the `dev` preset (Debug +
# ASan/UBSan), and runs every test with CTest. CTest's summary line is the verdict.
set -euo pipefail
cd "$(dirname "$0")/.."
# The real-SocketCAN tests boot a VM (qemu + Debian kernel), so install those too.
GREENWAVE_WITH_VM=1 tools/bootstrap
cmake --preset cortex-m7 >/dev/null
cmake --build --preset cortex-m7 -j "$(nproc)"
cmake --preset dev >/dev/null
cmake --build --preset dev -j "$(nproc)"
ctest --preset dev "$@"
