#!/usr/bin/python3
"""Static RAM and constant data of the linked greenwave-ecu, grouped by firmware folder.

Reads the symbol sizes of the linked binary (`nm -S -C`) and attributes each data symbol to
the firmware folder whose static library (build/<preset>/firmware/<folder>/libgw_*.a) defines
it; the ECU image's own statics (the EcuNode g_node, holding every firmware part, and the
painted task stacks) are named; the rest is the host side (HAL backends, libstdc++, CLI,
trace). RAM = .bss/.data symbols (nm types b B d D), const = .rodata (r R: flash on a target).
Section totals come from `size -A`. Writes JSON with --out.
Usage: static_ram.py BUILD_DIR [--out FILE.json]
"""
import argparse
import glob
import json
import os
import subprocess
import sys


def nm(path, defined_only=False):
    args = ["nm", "-S", "-C"] + (["--defined-only"] if defined_only else []) + [path]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"nm {path}: {p.stderr.strip()}")
    out = []
    for line in p.stdout.splitlines():
        parts = line.split(None, 3)
        if len(parts) == 4 and len(parts[2]) == 1:
            out.append((int(parts[1], 16), parts[2], parts[3]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build_dir")
    ap.add_argument("--out")
    a = ap.parse_args()
    exe = os.path.join(a.build_dir, "sim_host", "ecu_main", "greenwave-ecu")
    if not os.path.isfile(exe):
        print(f"static_ram: {exe}: not built (cmake --build --preset release --target greenwave-ecu)", file=sys.stderr)
        return 2
    owner = {}
    for lib in sorted(glob.glob(os.path.join(a.build_dir, "firmware", "*", "libgw_*.a"))):
        folder = "firmware/" + os.path.basename(os.path.dirname(lib))
        for _, t, name in nm(lib, defined_only=True):
            if t in "bBdDrR":
                owner.setdefault(name, folder)
    image = {"(anonymous namespace)::g_node": "ecu image: EcuNode g_node (all firmware parts)",
             "(anonymous namespace)::g_task_stacks": "ecu image: task stacks (painted)"}
    groups = {}
    for size, t, name in nm(exe):
        if t not in "bBdDrR":
            continue
        kind = "ram" if t in "bBdD" else "const"
        g = image.get(name) or owner.get(name) or "host (HAL, libstdc++, CLI, trace, heap guard)"
        e = groups.setdefault(g, {"ram": 0, "const": 0, "largest": []})
        e[kind] += size
        e["largest"].append((size, name))
    for e in groups.values():
        e["largest"] = [f"{n} ({s} B)" for s, n in sorted(e["largest"], reverse=True)[:3]]
    sections = {}
    p = subprocess.run(["size", "-A", exe], capture_output=True, text=True)
    for line in p.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0] in (".bss", ".data", ".tbss", ".tdata", ".rodata", ".data.rel.ro"):
            sections[parts[0]] = int(parts[1])
    print(f"{'group':<52} {'RAM B':>10} {'const B':>9}  largest")
    for g, e in sorted(groups.items(), key=lambda kv: -kv[1]["ram"]):
        print(f"{g:<52} {e['ram']:>10} {e['const']:>9}  {', '.join(e['largest'][:2])}")
    ram = sum(e["ram"] for e in groups.values())
    print(f"{'total (symbols)':<52} {ram:>10} {sum(e['const'] for e in groups.values()):>9}")
    print("sections (size -A): " + ", ".join(f"{k} {v}" for k, v in sections.items()))
    if a.out:
        with open(a.out, "w") as fh:
            json.dump({"groups": groups, "total_ram_symbols": ram, "sections": sections}, fh, indent=2)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except RuntimeError as e:
        print(f"static_ram: {e}", file=sys.stderr)
        sys.exit(2)
