#!/usr/bin/python3
"""A broken DBC must stop the generator with exit code 1 and `file:line: error: what`.
Each fixture in bad/ is run through dbc_codegen.py; the line and text are checked."""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
EXPECT = {  # fixture: (line, text that must appear in the message)
    "overlap.dbc": (12, "overlaps signal X at bit 8"),
    "range_too_wide.dbc": (11, "beyond the 12-bit unsigned field"),
    "syntax.dbc": (11, "expected ]"),
    "unknown_sender.dbc": (10, "sender RSU is not a node"),
    "beyond_dlc.dbc": (12, "outside the 4-byte payload"),
    "duplicate_id.dbc": (13, "already used by A"),
    "e2e_missing_counter.dbc": (10, "lacks E2E_CRC or E2E_Counter"),
    "val_unknown_signal.dbc": (23, "has no signal Z"),
    "e2e_wrong_layout.dbc": (12, "A.E2E_CRC must be 0|8@1+"),
    "attr_out_of_range.dbc": (23, "GwE2eMaxDeltaCounter: value 20 outside its definition [1, 14]"),
    "fd_without_frame_format.dbc": (10, "DLC 64 needs VFrameFormat StandardCAN_FD"),
    "fd_not_a_dlc_length.dbc": (10, "DLC 40 is not a CAN FD data length"),
    "fd_bad_enum_index.dbc": (25, "VFrameFormat: enum index 16 outside 0..15"),
    "fd_extended_format.dbc": (10, "VFrameFormat ExtendedCAN_FD is not supported"),
}


def main():
    generator = sys.argv[1]
    failures = 0
    for name, (line, text) in sorted(EXPECT.items()):
        path = os.path.join(HERE, "bad", name)
        out = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"gw_bad_dbc_{os.getpid()}.hpp")
        r = subprocess.run([sys.executable, generator, "--dbc", path, "--output", out],
                           capture_output=True, text=True)
        if os.path.exists(out):
            print(f"FAIL {name}: a header was written for a broken DBC")
            failures += 1
            os.remove(out)
        prefix = f"{path}:{line}: error: "
        ok = r.returncode == 1 and r.stderr.startswith(prefix) and text in r.stderr
        print(("ok   " if ok else "FAIL ") + name + ": " + r.stderr.strip())
        if not ok:
            print(f"     expected exit 1 and '{prefix}...{text}'")
            failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
