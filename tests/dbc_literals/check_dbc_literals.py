#!/usr/bin/python3
"""Fails when a number of the DBC is retyped by hand: a literal in firmware/ or sim_host/
(C++ sources, comments and strings stripped, generated files excluded) that equals a
distinctive signal limit of can_dbc/greenwave.dbc. Distinctive: a non-integer limit
(40.95, 6353.5, 204.7, ...) or an integer one of magnitude >= 100 that is not 2^k or 2^k - 1
(254, 10000, -200, ...); small and all-ones values (0, 1, 8, 255, 65535) are everywhere for
other reasons and are not checked. Use dbc::<Msg>::k<Signal>Min / k<Signal>Max instead.
Known coincidences (a number that is not the DBC's) are listed in ALLOWED with the reason.

Usage: check_dbc_literals.py SOURCE_DIR [TREE]   (exit 1 with file:line: error: ... per hit;
TREE, default SOURCE_DIR, is where firmware/ and sim_host/ are scanned)"""

from __future__ import annotations

import os
import re
import sys
from fractions import Fraction

sys.dont_write_bytecode = True

# (path relative to the source dir, literal as written): why it is not the DBC's number.
ALLOWED = {
    ("firmware/scheduler/task_table.hpp", "10'000"): "the base period in microseconds",
}

LITERAL = re.compile(r"(?<![\w.'])(-\s*)?(\d[\d']*(?:\.\d*)?(?:[eE][+-]?\d+)?)(?![\w.'])")


def strip_code(text: str) -> str:
    """Comments and string/char literals replaced by spaces (newlines kept for line numbers)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'" and not (c == "'" and i > 0 and text[i - 1].isdigit()):
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j + 1, n) - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def distinctive(v: Fraction) -> bool:
    if v.denominator != 1:
        return True
    a = abs(int(v))
    return a >= 100 and (a & (a - 1)) != 0 and (a & (a + 1)) != 0


def dbc_limits(src: str) -> dict[Fraction, str]:
    sys.path.insert(0, os.path.join(src, "tools", "dbc_codegen"))
    from dbc_validate import load  # noqa: E402
    db = load(os.path.join(src, "can_dbc", "greenwave.dbc"))
    limits: dict[Fraction, str] = {}
    for msg in db.messages:
        for sig in msg.signals:
            for name, v in (("min", sig.minimum), ("max", sig.maximum)):
                if distinctive(Fraction(v)):
                    limits.setdefault(Fraction(v), f"{msg.name}.{sig.name} {name}")
    return limits


def main() -> int:
    src = sys.argv[1] if len(sys.argv) > 1 else "."
    tree = sys.argv[2] if len(sys.argv) > 2 else src
    limits = dbc_limits(src)
    hits = 0
    for top in ("firmware", "sim_host"):
        for root, _, files in os.walk(os.path.join(tree, top)):
            for f in sorted(files):
                if not f.endswith((".cpp", ".hpp", ".h", ".cc")):
                    continue
                path = os.path.join(root, f)
                rel = os.path.relpath(path, tree)
                with open(path, encoding="utf-8") as fh:
                    text = fh.read()
                if "GENERATED FILE" in text[:400]:
                    continue
                for lineno, line in enumerate(strip_code(text).split("\n"), 1):
                    for m in LITERAL.finditer(line):
                        written = m.group(2)
                        try:
                            v = Fraction(written.replace("'", ""))
                        except ValueError:
                            continue
                        if m.group(1):
                            v = -v
                        if v in limits and (rel, written) not in ALLOWED:
                            print(f"{rel}:{lineno}: error: literal {m.group(0).strip()} is the DBC's {limits[v]}; "
                                  f"use the generated dbc:: limit")
                            hits += 1
    print(f"dbc_literals: {len(limits)} distinctive DBC limits, {hits} retyped", file=sys.stderr)
    return 1 if hits else 0


if __name__ == "__main__":
    sys.exit(main())
