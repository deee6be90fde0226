#!/usr/bin/python3
"""Size report of a target ECU image, read from the ELF (docs/target.md "Memory").

Usage: target_size_report.py --elf IMAGE.elf --nm arm-none-eabi-nm --size arm-none-eabi-size
                             --source-root REPO [--out IMAGE.size.json]
                             [--ram-budget BYTES] [--flash-budget BYTES]

Flash and RAM per section (`size -A`), and per source folder (firmware/planner, hal/board/…,
mbedTLS, the C library) from every defined symbol (`nm -S -l`: its size, its kind and the
source file its debug information names). Flash = code, read-only data, the vector table, the
init array and the load image of .data; RAM = .data + .bss (the EcuNode, every task stack, the
crypto pool, …) + the main stack. Heap: the image must define no allocator (malloc, _sbrk,
operator new); a defined one is reported and fails the check. Exit 1 when RAM, flash or heap
is over its budget, 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys

FLASH_SECTIONS = {".isr_vector", ".text", ".ARM.extab", ".ARM.exidx", ".init_array", ".data"}
RAM_SECTIONS = {".data", ".bss", ".main_stack"}
# Symbols whose presence means a heap is linked.
HEAP_SYMBOLS = {"malloc", "_malloc_r", "calloc", "_calloc_r", "realloc", "_realloc_r", "free", "_free_r",
                "_sbrk", "_sbrk_r", "_Znwj", "_Znaj", "_Znwm", "_Znam"}
MIB = 1024 * 1024


def run(cmd: list[str]) -> str:
    try:
        return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        sys.exit(f"target_size_report: {' '.join(cmd)}: {e}")


def sections(size_tool: str, elf: str) -> dict[str, int]:
    out = {}
    for line in run([size_tool, "-A", elf]).splitlines():
        m = re.match(r"^(\.\S+)\s+(\d+)\s+(\d+)", line)
        if m:
            out[m.group(1)] = int(m.group(2))
    return out


def folder_of(path: str, root: str) -> str:
    if not path:
        return "toolchain (newlib, libstdc++, libgcc)"
    if not os.path.isabs(path):  # newlib's and libgcc's debug info names their build tree
        return "toolchain (newlib, libstdc++, libgcc)"
    path = os.path.normpath(path)
    if "mbedtls" in path:
        return "mbedTLS (Debian source package)"
    if path.startswith("/usr/") or "arm-none-eabi" in path:
        return "toolchain (newlib, libstdc++, libgcc)"
    rel = os.path.relpath(path, root) if os.path.isabs(path) else path
    if rel.startswith("build"):
        parts = rel.split(os.sep)
        return "can_dbc (generated)" if "generated" in parts else "toolchain (newlib, libstdc++, libgcc)"
    parts = rel.split(os.sep)
    if parts[0] == "hal" and len(parts) > 2 and parts[1] == "board":
        return "/".join(parts[:3])
    if parts[0] in ("firmware", "hal") and len(parts) > 2:
        return "/".join(parts[:2])
    return parts[0] if len(parts) > 1 else "(other)"


def symbols(nm_tool: str, elf: str, root: str):
    for line in run([nm_tool, "-S", "-l", "--defined-only", elf]).splitlines():
        # address size type name[\tfile:line]
        m = re.match(r"^([0-9a-fA-F]+)\s+([0-9a-fA-F]+)\s+(\S)\s+(\S+)(?:\s+(\S+):\d+)?", line)
        if not m:
            continue
        yield m.group(4), int(m.group(2), 16), m.group(3), folder_of(m.group(5) or "", root)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--source-root", default=".")
    ap.add_argument("--out")
    ap.add_argument("--ram-budget", type=int, default=MIB)
    ap.add_argument("--flash-budget", type=int, default=2 * MIB)
    a = ap.parse_args()
    if not os.path.isfile(a.elf):
        print(f"target_size_report: --elf {a.elf}: no such file", file=sys.stderr)
        return 2
    root = os.path.abspath(a.source_root)
    sec = sections(a.size, a.elf)
    flash = sum(v for k, v in sec.items() if k in FLASH_SECTIONS)
    ram = sum(v for k, v in sec.items() if k in RAM_SECTIONS)
    per: dict[str, dict[str, int]] = {}
    heap = []
    biggest = []
    for name, size, kind, folder in symbols(a.nm, a.elf, root):
        if name in HEAP_SYMBOLS:
            heap.append(name)
        k = kind.lower()
        f = per.setdefault(folder, {"flash": 0, "ram": 0})
        if k in "tr":
            f["flash"] += size
        elif k == "d":
            f["flash"] += size
            f["ram"] += size
        elif k == "b":
            f["ram"] += size
        if k in "bd":
            biggest.append((size, name, folder))
    biggest.sort(reverse=True)
    report = {
        "elf": os.path.basename(a.elf),
        "sections": sec,
        "flash_bytes": flash,
        "flash_budget_bytes": a.flash_budget,
        "ram_bytes": ram,
        "ram_budget_bytes": a.ram_budget,
        "main_stack_bytes": sec.get(".main_stack", 0),
        "heap_bytes": 0 if not heap else None,
        "heap_symbols": sorted(heap),
        "per_folder": dict(sorted(per.items())),
        "largest_ram_objects": [{"name": n, "bytes": s, "folder": f} for s, n, f in biggest[:8]],
    }
    print(f"{report['elf']}: flash {flash} B of {a.flash_budget} ({100.0 * flash / a.flash_budget:.1f} %), "
          f"RAM {ram} B of {a.ram_budget} ({100.0 * ram / a.ram_budget:.1f} %, main stack "
          f"{report['main_stack_bytes']} B), heap {'0 B (no allocator linked)' if not heap else 'LINKED: ' + ', '.join(heap)}")
    print(f"  {'folder':<40} {'flash [B]':>10} {'RAM [B]':>10}")
    for folder, v in report["per_folder"].items():
        print(f"  {folder:<40} {v['flash']:>10} {v['ram']:>10}")
    if a.out:
        tmp = a.out + ".tmp"
        with open(tmp, "w") as fh:
            json.dump(report, fh, indent=2)
            fh.write("\n")
        os.replace(tmp, a.out)
    bad = []
    if ram > a.ram_budget:
        bad.append(f"RAM {ram} B > {a.ram_budget} B")
    if flash > a.flash_budget:
        bad.append(f"flash {flash} B > {a.flash_budget} B")
    if heap:
        bad.append(f"a heap allocator is linked ({', '.join(sorted(heap))})")
    if bad:
        print(f"target_size_report: {a.elf}: " + "; ".join(bad), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
