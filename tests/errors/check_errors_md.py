#!/usr/bin/python3
"""Runs every case of docs/errors.md and checks its exit code and message.

Each table row of docs/errors.md is `| class | bad input | `command` | exit | `message` |`.
The command runs under bash from the repository root, with:
  greenwave, greenwave-trace, greenwave-busload   the built executables (put first on PATH)
  $TMP    a fresh scratch folder for this row (results, channels)
  $UBUS   $TMP/ubus, also exported as GREENWAVE_UBUS_DIR
  $FULL   a 64 KiB tmpfs (mounted here when permitted; otherwise a folder whose files
          are capped at 64 KiB by `ulimit -f`, where writes fail with EFBIG instead of
          ENOSPC — the row's message then reads "File too large")
The row passes when the exit code matches and the combined stdout+stderr contains the
message (with $TMP etc. substituted). Every bad-input class of the list below must appear.
Usage: check_errors_md.py --bin-dir DIR [--doc docs/errors.md]
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

REQUIRED = [
    "scenario: missing key", "scenario: unknown key", "scenario: wrong type", "scenario: out of range",
    "scenario: NaN/inf", "scenario: lights out of order", "scenario: light past the route end",
    "scenario: empty platoon", "scenario: unknown vehicle class", "scenario: unstable CACC gains",
    "DBC: overlapping signals", "DBC: bad multiplexer", "DBC: unknown E2E layout",
    "trace: bad hex", "trace: wrong length", "trace: truncated last line", "trace: binary garbage",
    "trace: gzip error",
    "CLI: unknown flag", "CLI: missing value", "CLI: conflicting pair",
    "bus URI: unknown scheme", "bus URI: missing interface", "bus URI: no permission",
    "bus URI: ubus channel owned by another user",
    "bus URI: slcan: no device path", "bus URI: slcan: bit rate without an S code", "bus URI: slcan: no such device",
    "bus URI: slcan: line speed on a UNIX socket",
    "output: directory not writable", "output: disk full", "output: the source tree",
]


def split_row(line):
    cells, cur, i = [], "", 0
    while i < len(line):
        c = line[i]
        if c == "\\" and i + 1 < len(line) and line[i + 1] == "|":
            cur += "|"
            i += 2
            continue
        if c == "|":
            cells.append(cur.strip())
            cur = ""
        else:
            cur += c
        i += 1
    return cells[1:]  # before the first '|'


def rows(doc):
    for n, line in enumerate(open(doc, encoding="utf-8"), 1):
        if not line.startswith("| ") or line.startswith("| class") or line.startswith("|---"):
            continue
        cells = split_row(line.rstrip("\n"))
        if len(cells) < 5 or not cells[2].startswith("`"):
            continue
        yield n, cells[0], cells[1], cells[2].strip("`"), int(cells[3]), cells[4].strip("`")


def mount_full(path):
    os.makedirs(path, exist_ok=True)
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", path], capture_output=True)
    return r.returncode == 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True, help="folder with greenwave, greenwave-trace, greenwave-busload")
    ap.add_argument("--src", default=os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    ap.add_argument("--doc", default=None)
    a = ap.parse_args()
    doc = a.doc or os.path.join(a.src, "docs", "errors.md")
    failures, seen = 0, set()
    with tempfile.TemporaryDirectory(prefix="gw_errors_") as tmp_root:
        shims = os.path.join(tmp_root, "bin")
        os.makedirs(shims)
        for exe, sub in [("greenwave", "sim_host/cli/greenwave"), ("greenwave-trace", "tools/trace/greenwave-trace"),
                         ("greenwave-busload", "tools/busload/greenwave-busload"),
                         ("greenwave-ecu", "sim_host/ecu_main/greenwave-ecu")]:
            target = os.path.join(os.path.abspath(a.bin_dir), sub)
            if os.path.exists(target):
                os.symlink(target, os.path.join(shims, exe))
        full = os.path.join(tmp_root, "full")
        mounted = mount_full(full)
        try:
            for i, (line, cls, case, cmd, code, msg) in enumerate(rows(doc)):
                seen.add(f"{cls}: {case}")
                tmp = os.path.join(tmp_root, f"row{i}")
                os.makedirs(os.path.join(tmp, "ubus"))
                env = dict(os.environ, PATH=shims + ":" + os.environ["PATH"], TMP=tmp, UBUS=os.path.join(tmp, "ubus"),
                           GREENWAVE_UBUS_DIR=os.path.join(tmp, "ubus"), FULL=full)
                script = cmd
                if not mounted and "$FULL" in cmd:
                    script = "trap '' XFSZ; ulimit -f 64; " + cmd
                    msg = msg.replace("No space left on device", "File too large")
                r = subprocess.run(["bash", "-c", script], cwd=a.src, env=env, capture_output=True, text=True,
                                   errors="replace", timeout=300)
                out = r.stdout + r.stderr
                want = (msg.replace("$TMP", tmp).replace("$UBUS", os.path.join(tmp, "ubus")).replace("$SRC", a.src)
                        .replace("$FULL", full))
                # "a … b": the parts appear in this order (a part of the message varies, e.g. a pid)
                pos, ok = 0, r.returncode == code
                for part in want.split(" … "):
                    at = out.find(part, pos)
                    ok = ok and at >= 0
                    pos = at + len(part) if at >= 0 else pos
                print(("ok   " if ok else "FAIL ") + f"docs/errors.md:{line}: {cls}: {case}: exit {r.returncode}")
                if not ok:
                    failures += 1
                    print(f"     command: {cmd}\n     expected exit {code} and: {want}\n     got:\n" +
                          "\n".join("       " + l for l in out.strip().splitlines()[-8:]))
                if mounted:
                    for f in os.listdir(full):
                        shutil.rmtree(os.path.join(full, f), ignore_errors=True)
        finally:
            if mounted:
                subprocess.run(["umount", full])
    missing = [c for c in REQUIRED if c not in seen]
    for c in missing:
        print(f"FAIL docs/errors.md has no row for the class '{c}'")
    failures += len(missing)
    print(f"{failures} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
