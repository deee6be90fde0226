#!/usr/bin/python3
"""Cross-check of greenwave's generated codecs against python3-canmatrix (docs/spec.md §4:
the DBC's decoding of any frame by other tools must equal the project's own).

1. The DBC loads in canmatrix with no warning or error log records, and canmatrix reads the
   same frame format (VFrameFormat: classic or CAN FD) and size as the generator.
2. C++ packs random in-range values (fixed seed) -> canmatrix decodes them to the same
   physical values (within half a step) and canmatrix's own encoding gives the same bytes.
3. canmatrix encodes random in-range values -> C++ unpacks them to the same values.
Every message of the DBC is covered; the script exits non-zero on the first mismatch.
"""

import argparse
import decimal
import logging
import random
import subprocess
import sys


class Collect(logging.Handler):
    def __init__(self):
        super().__init__(logging.WARNING)
        self.records = []

    def emit(self, record):
        self.records.append(self.format(record))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--per-message", type=int, default=200)
    ap.add_argument("--seed", type=int, default=5)
    args = ap.parse_args()

    import canmatrix.formats  # import-time notices about xls/ldf are not about our DBC
    collect = Collect()
    logging.getLogger().addHandler(collect)
    db = canmatrix.formats.loadp_flat(args.dbc)
    if collect.records:
        print("canmatrix warnings while loading:", *collect.records, sep="\n  ")
        return 1
    if len(db.frames) == 0:
        print("canmatrix found no frames")
        return 1
    import os
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(args.dbc)), "..", "tools", "dbc_codegen"))
    from dbc_validate import load as gw_load
    ours = {m.frame_id: m for m in gw_load(args.dbc).messages}
    for frame in db.frames:
        m = ours[frame.arbitration_id.id]
        if bool(frame.is_fd) != m.is_fd or frame.size != m.dlc:
            print(f"{frame.name}: canmatrix reads fd={frame.is_fd} size={frame.size}, the generator fd={m.is_fd} "
                  f"size={m.dlc}")
            return 1
    fd_frames = sorted(f.name for f in db.frames if f.is_fd)
    print(f"CAN FD frames (canmatrix): {', '.join(fd_frames)}")

    rng = random.Random(args.seed)
    cases = []  # (frame, [raw values])
    for frame in db.frames:
        for i in range(args.per_message):
            raws = []
            for sig in frame.signals:
                lo = int((decimal.Decimal(sig.min) - sig.offset) / sig.factor)
                hi = int((decimal.Decimal(sig.max) - sig.offset) / sig.factor)
                if lo * sig.factor + sig.offset < sig.min:
                    lo += 1
                if sig.values:
                    raws.append(rng.choice(sorted(sig.values)))
                else:
                    raws.append(lo if i == 0 else hi if i == 1 else rng.randint(lo, hi))
            cases.append((frame, raws))

    def phys(sig, raw):
        return decimal.Decimal(raw) * sig.factor + sig.offset

    def encode_input(frame, raws):
        # canmatrix's Frame.encode packs raw values; its Signal.phys2raw does the DBC scaling,
        # so the physical value goes through canmatrix's own (offset, factor) arithmetic.
        return {s.name: s.phys2raw(phys(s, r)) for s, r in zip(frame.signals, raws)}

    def run(mode, lines):
        out = subprocess.run([args.tool, mode], input="\n".join(lines) + "\n", capture_output=True,
                             text=True, check=True).stdout.splitlines()
        if len(out) != len(lines):
            raise SystemExit(f"{mode}: {len(out)} answers for {len(lines)} lines")
        return out

    failures = 0
    # 2. C++ packs, canmatrix decodes (and encodes the same bytes).
    lines = [f"{f.arbitration_id.id:X} " + " ".join(str(phys(s, r)) for s, r in zip(f.signals, raws))
             for f, raws in cases]
    for (frame, raws), answer in zip(cases, run("pack", lines)):
        if "#" not in answer:
            print(f"C++ refused to pack {frame.name} {raws}: {answer}")
            failures += 1
            continue
        data = bytes.fromhex(answer.split("#")[1])
        decoded = frame.decode(data)
        for sig, raw in zip(frame.signals, raws):
            got = decoded[sig.name].phys_value
            if abs(decimal.Decimal(got) - phys(sig, raw)) > sig.factor / 2:
                print(f"{frame.name}.{sig.name}: C++ packed {phys(sig, raw)}, canmatrix decodes {got} ({answer})")
                failures += 1
        theirs = bytes(frame.encode(encode_input(frame, raws)))
        if theirs != data:
            print(f"{frame.name}: C++ bytes {data.hex()} != canmatrix bytes {theirs.hex()}")
            failures += 1
    # 3. canmatrix encodes, C++ decodes.
    rng.shuffle(cases)
    lines = []
    for frame, raws in cases:
        data = bytes(frame.encode(encode_input(frame, raws)))
        lines.append(f"{frame.arbitration_id.id:03X}#{data.hex().upper()}")
    for (frame, raws), answer in zip(cases, run("unpack", lines)):
        parts = answer.split()
        if len(parts) < 2 or parts[1] != "ok":
            print(f"C++ refused to unpack {frame.name}: {answer}")
            failures += 1
            continue
        for sig, raw, got in zip(frame.signals, raws, parts[2:]):
            if abs(decimal.Decimal(got) - phys(sig, raw)) > sig.factor / 2:
                print(f"{frame.name}.{sig.name}: canmatrix encoded {phys(sig, raw)}, C++ decodes {got}")
                failures += 1
    print(f"{len(db.frames)} messages, {len(cases)} frames each way, {failures} mismatches")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
