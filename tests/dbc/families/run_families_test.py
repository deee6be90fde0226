#!/usr/bin/python3
"""Message families in the generated header: each family is one struct template and one
set of codecs, not a copy per member. Checks the text generated from greenwave.dbc and from
the fixture families.dbc (consecutive IDs, non-consecutive IDs and per-member attributes, a
family at ID 0, same-named messages with different layouts, a lone <Name>2), then compiles
families_test.cpp against the fixture's header with the firmware's warnings and runs it.

Usage: run_families_test.py GENERATOR SOURCE_DIR CXX"""

import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
FLAGS = ["-std=c++20", "-O1", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-Wshadow", "-Wconversion",
         "-Wold-style-cast", "-Wdouble-promotion", "-fno-exceptions", "-fno-rtti"]


def generate(generator: str, dbc: str, out: str) -> str:
    subprocess.run([sys.executable, generator, "--dbc", dbc, "--output", out], check=True)
    with open(out, encoding="utf-8") as f:
        return f.read()


def count(text: str, pattern: str) -> int:
    return len(re.findall(pattern, text, re.MULTILINE))


def main() -> int:
    generator, src, cxx = sys.argv[1:4]
    failures = []

    def expect(ok: bool, what: str) -> None:
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        real = generate(generator, os.path.join(src, "can_dbc", "greenwave.dbc"), os.path.join(tmp, "real.hpp"))
        for base in ("SpatLight", "SpatAuth"):
            expect(count(real, rf"^struct {base}N {{$") == 1, f"{base}: one struct template")
            expect(count(real, rf"^struct {base}\d+ {{$") == 0, f"{base}: no struct per member")
            expect(count(real, rf"^\[\[nodiscard\]\] inline Status pack\(const {base}N<N>& m") == 1,
                   f"{base}: one pack template")
            expect(count(real, rf"^using {base}[0-7] = {base}N<[0-7]>;$") == 8, f"{base}: a using per member")
            expect(count(real, rf"^namespace {re.sub(r'(?<!^)(?=[A-Z])', '_', base).lower()}\d+ {{") == 0,
                   f"{base}: no signal helpers per member")
        expect("kSpatLightIds[N]" not in real and "static_cast<std::uint32_t>(0x400U + N)" in real,
               "SpatLight: consecutive IDs computed from N")

        inc = os.path.join(tmp, "inc", "can_dbc")
        os.makedirs(inc)
        fx = generate(generator, os.path.join(HERE, "families.dbc"), os.path.join(inc, "greenwave_dbc.hpp"))
        expect(count(fx, r"^struct LampN {$") == 1 and count(fx, r"^struct ZeroN {$") == 1, "fixture: Lamp and Zero")
        expect(count(fx, r"^struct Odd0 {$") == 1 and count(fx, r"^struct Odd1 {$") == 1,
               "fixture: Odd0/Odd1 (different layouts) stay separate")
        expect(count(fx, r"^struct Solo2 {$") == 1, "fixture: Solo2 (no Solo0) stays a message")
        expect("kId = kLampIds[N];" in fx and "kCycleTimeMs = kLampCycleTimeMsByMember[N];" in fx,
               "fixture: non-consecutive constants read from the member tables")
        exe = os.path.join(tmp, "families_test")
        r = subprocess.run([cxx, *FLAGS, "-I", os.path.join(tmp, "inc"), "-I", src,
                            os.path.join(HERE, "families_test.cpp"), "-o", exe], capture_output=True, text=True)
        expect(r.returncode == 0, "fixture header compiles with the firmware warnings")
        if r.returncode != 0:
            print(r.stderr)
        else:
            r = subprocess.run([exe], capture_output=True, text=True)
            print(r.stdout, end="")
            expect(r.returncode == 0, "families_test runs")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
