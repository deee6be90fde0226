#!/usr/bin/python3
"""Emits a Wireshark Lua dissector from the DBC: message and signal names, physical values
with units, and VAL_ names, on the payload of SocketCAN captures (LINKTYPE_CAN_SOCKETCAN).

Each DBC message becomes a protocol registered in Wireshark's "can.id" dissector table
(11-bit IDs; "can.extended_id" for 29-bit ones), so `tshark -X lua_script:greenwave.lua -V`
shows e.g. "VehicleState" with "Speed [m/s]: 12.34". Signals are extracted bit by bit in
the DBC's own bit order (Signal.bits(): Intel from the LSB upwards, Motorola in sawtooth
numbering), raw → physical as raw × factor + offset (Vector DBC scaling), two's complement
for signed signals. The output is generated: never edit it, regenerate it (the build does).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dbc_model import DbcError  # noqa: E402
from dbc_validate import load  # noqa: E402


def lua_str(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def num(x) -> str:
    return repr(float(x))


def generate(db, display: str) -> str:
    out = [
        f"-- GENERATED from {display} by tools/dbc_codegen/dbc_wireshark.py. Do not edit.",
        "-- Wireshark dissector for the greenwave CAN messages (SocketCAN captures).",
        "",
        "local function bit_at(bytes, b)",
        "  local byte = bytes[math.floor(b / 8) + 1]",
        "  if byte == nil then return 0 end",
        "  return math.floor(byte / 2 ^ (b % 8)) % 2",
        "end",
        "",
        "-- bits: frame bit indices, MSB first (the DBC's order for this signal).",
        "local function raw_of(bytes, bits, signed)",
        "  local raw = 0",
        "  for i = 1, #bits do raw = raw * 2 + bit_at(bytes, bits[i]) end",
        "  if signed and raw >= 2 ^ (#bits - 1) then raw = raw - 2 ^ #bits end",
        "  return raw",
        "end",
        "",
        "local can_id = DissectorTable.get(\"can.id\")",
        "local can_ext = DissectorTable.get(\"can.extended_id\")",
        "",
    ]
    for msg in db.messages:
        p = f"p_{msg.name}"
        abbr = f"greenwave.{msg.name.lower()}"
        out.append(f"local {p} = Proto({lua_str(abbr)}, {lua_str(f'greenwave {msg.name} (0x{msg.frame_id:03X})')})")
        out.append(f"local {p}_sig = {{")
        for sig in msg.signals:
            fabbr = f"{abbr}.{sig.name}"
            label = sig.name + (f" [{sig.unit}]" if sig.unit and not sig.values else "")
            if sig.values:
                vs = ", ".join(f"[{v}] = {lua_str(t)}" for v, t in sorted(sig.values.items()))
                ftype = "int32" if sig.signed else "uint32"
                field = f"ProtoField.{ftype}({lua_str(fabbr)}, {lua_str(label)}, base.DEC, {{{vs}}})"
            elif sig.is_integer:
                ftype = "int64" if sig.signed else "uint64"
                field = f"ProtoField.{ftype}({lua_str(fabbr)}, {lua_str(label)}, base.DEC)"
            else:
                field = f"ProtoField.double({lua_str(fabbr)}, {lua_str(label)})"
            bits = ", ".join(str(b) for b in sig.bits())
            kind = "enum" if sig.values else ("int" if sig.is_integer else "phys")
            out.append(f"  {{field = {field}, bits = {{{bits}}}, signed = {'true' if sig.signed else 'false'}, "
                       f"factor = {num(sig.factor)}, offset = {num(sig.offset)}, kind = {lua_str(kind)}}},")
        out.append("}")
        out.append(f"{p}.fields = {{}}")
        out.append(f"for i, s in ipairs({p}_sig) do {p}.fields[i] = s.field end")
        out.append(f"function {p}.dissector(tvb, pinfo, tree)")
        out.append("  local n = tvb:len()")
        out.append("  local bytes = {}")
        out.append("  for i = 0, n - 1 do bytes[i + 1] = tvb(i, 1):uint() end")
        out.append(f"  local sub = tree:add({p}, tvb())")
        if db.attr(msg, "GwIsoTp") and msg.dlc > 8:
            # ISO-TP over CAN FD: padded frames of 8 up to TX_DL bytes; the signals cover the first 8.
            out.append(f"  if n < 8 or n > {msg.dlc} then")
            out.append(f"    sub:add_expert_info(PI_MALFORMED, PI_ERROR, \"length \" .. n .. \", the DBC says 8..{msg.dlc}\")")
        else:
            out.append(f"  if n ~= {msg.dlc} then")
            out.append(f"    sub:add_expert_info(PI_MALFORMED, PI_ERROR, \"length \" .. n .. \", the DBC says {msg.dlc}\")")
        out.append("    return n")
        out.append("  end")
        out.append(f"  pinfo.cols.protocol = {lua_str(msg.name)}")
        out.append(f"  for _, s in ipairs({p}_sig) do")
        out.append("    local raw = raw_of(bytes, s.bits, s.signed)")
        out.append("    if s.kind == \"phys\" then")
        out.append("      sub:add(s.field, tvb(), raw * s.factor + s.offset)")
        out.append("    elseif s.kind == \"int\" and s.signed then")
        out.append("      sub:add(s.field, tvb(), Int64(raw))")
        out.append("    elseif s.kind == \"int\" then")
        out.append("      sub:add(s.field, tvb(), UInt64(raw))")
        out.append("    else")
        out.append("      sub:add(s.field, tvb(), raw)")
        out.append("    end")
        out.append("  end")
        out.append("  return n")
        out.append("end")
        table = "can_ext" if msg.frame_id > 0x7FF else "can_id"
        out.append(f"{table}:add({msg.frame_id:#x}, {p})")
        out.append("")
    return "\n".join(out) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--output", required=True)
    ap.add_argument("--display-name")
    args = ap.parse_args()
    try:
        db = load(args.dbc)
    except DbcError as e:
        print(e, file=sys.stderr)
        return 1
    text = generate(db, args.display_name or args.dbc)
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    tmp = args.output + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
