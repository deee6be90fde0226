#!/usr/bin/python3
"""DBC -> C++ header generator for greenwave (docs/spec.md §3.4: the DBC is the single source of truth).

Usage: dbc_codegen.py --dbc can_dbc/greenwave.dbc --output build/generated/can_dbc/greenwave_dbc.hpp

Emits, in namespace gw::dbc: one struct per message (physical values; integer signals with
factor 1 / offset 0 as integers, value tables as enums; a message family, dbc_families.py,
is one struct template with one set of codecs), constexpr ID / DLC / cycle time /
E2E layout, pack()/unpack() with range checks, <signal>_is_in_range(), a reflection table
(kMessages) and generic physical-value access used by trace tools and the canmatrix
cross-check. Errors in the DBC are printed as `file:line: error: what` and exit with 1.
"""

from __future__ import annotations

import argparse
import os
import re
import sys

sys.dont_write_bytecode = True  # the build must not write __pycache__ into the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dbc_model import Database, DbcError, Message, Signal  # noqa: E402
from dbc_validate import load  # noqa: E402
from dbc_names import assign_enum_names, enum_name, value_name, field_type, fnum, int_type, lit, snake  # noqa: E402
from dbc_families import emit_families, emit_family_struct, find_families, template_name  # noqa: E402
from dbc_limits import emit_saturated, limit_members  # noqa: E402


def default_value(msg: Message, sig: Signal) -> str:
    raw0 = min(max(0, sig.raw_min), sig.raw_max)
    if sig.values:
        first = min(sig.values)
        return f"{enum_name(msg, sig)}::{value_name(sig.values[first])}"
    if sig.is_integer:
        return str(raw0)
    return fnum(sig.offset + sig.factor * raw0) if sig.raw_min > 0 or sig.raw_max < 0 else "0.0"


def extract_expr(sig: Signal) -> str:
    fn = "extract_motorola" if sig.big_endian else "extract_intel"
    call = f"detail::{fn}(data, {sig.start_bit}U, {sig.length}U)"
    return f"detail::sign_extend({call}, {sig.length}U)" if sig.signed else f"static_cast<std::int64_t>({call})"


def emit_enum(out: list[str], name: str, msgs: list[Message], sig: Signal) -> None:
    out.append(f"// VAL_ of {sig.name} in " + ", ".join(m.name for m in msgs) + ".")
    out.append(f"enum class {name} : {int_type(sig)} {{")
    for value, text in sorted(sig.values.items()):
        out.append(f"  {value_name(text)} = {value},")
    out.append("};")
    out.append(f"constexpr const char* to_string({name} v) {{")
    out.append("  switch (v) {")
    for value, text in sorted(sig.values.items()):
        out.append(f"    case {name}::{value_name(text)}: return \"{text}\";")
    out.append("  }")
    out.append("  return \"?\";")
    out.append("}")
    out.append("")


def struct_constants(db: Database, msg: Message, index: int) -> list[tuple[str, str, str, object, str]]:
    """The constexpr members of a message struct, in order: (C++ type, name, literal, value
    for arithmetic in a family template or None, trailing comment, with its leading spaces)."""
    cycle = db.attr(msg, "GenMsgCycleTime")
    data_id = db.attr(msg, "GwE2eDataId") or 0
    fmt = "StandardCAN_FD" if msg.is_fd else "StandardCAN"
    c = [("std::uint32_t", "kId", f"{msg.frame_id:#05x}U", msg.frame_id, ""),
         ("std::uint8_t", "kDlc", f"{msg.dlc}", None, ""),
         ("bool", "kIsFd", "true" if msg.is_fd else "false", None, f"  // VFrameFormat {fmt}"),
         ("std::uint32_t", "kCycleTimeMs", f"{cycle}U", None, "  // GenMsgCycleTime, 0 = event"),
         ("const char*", "kName", f"\"{msg.name}\"", None, ""),
         ("Node", "kSender", f"Node::{value_name(msg.sender.lower().capitalize())}", None, ""),
         ("std::size_t", "kIndex", f"{index}", index, ""),
         ("bool", "kIsIsoTp", "true" if db.attr(msg, "GwIsoTp") else "false", None, ""),
         ("bool", "kHasE2e", "true" if data_id else "false", None, "")]
    if data_id:
        c += [("std::uint16_t", "kE2eDataId", f"{data_id:#06x}U", data_id, ""),
              ("std::uint8_t", "kE2eCrcByte", "0", None, "        // E2E_CRC: 0|8@1+"),
              ("std::uint8_t", "kE2eCounterBit", "8", None, "     // E2E_Counter: 8|4@1+ (byte 1, low nibble)"),
              ("std::uint8_t", "kE2eMaxDeltaCounter", f"{db.attr(msg, 'GwE2eMaxDeltaCounter')}", None, ""),
              ("std::uint32_t", "kE2eTimeoutMs", f"{cycle * db.attr(msg, 'GwE2eTimeoutCycles')}U", None,
               "  // GwE2eTimeoutCycles x cycle")]
    return c


def _constant_line(ctype: str, name: str, value: str, comment: str) -> str:
    return f"  static constexpr {ctype} {name} = {value};{comment}"


def emit_fields(out: list[str], msg: Message) -> None:
    for sig in msg.signals:
        order = "@0 big-endian" if sig.big_endian else "@1"
        sign = "signed" if sig.signed else "unsigned"
        unit = f" {sig.unit}" if sig.unit else ""
        out.append(f"  {field_type(msg, sig)} {snake(sig.name)} = {default_value(msg, sig)};  // "
                   f"{sig.start_bit}|{sig.length}{order} {sign}, x{fnum(sig.factor)} +{fnum(sig.offset)}, "
                   f"[{fnum(sig.minimum)}, {fnum(sig.maximum)}]{unit}")
    out.extend(limit_members(msg))


def emit_struct(out: list[str], db: Database, msg: Message, index: int) -> None:
    if msg.comment:
        out.append(f"// {msg.comment}")
    out.append(f"struct {msg.name} {{")
    for ctype, name, value, _, comment in struct_constants(db, msg, index):
        out.append(_constant_line(ctype, name, value, comment))
    emit_fields(out, msg)
    out.append("};")
    out.append("")


def range_check(sig: Signal, value: str) -> str:
    """Condition that is true when `value` (a field of the struct) is in range."""
    if sig.values:
        return " || ".join(f"static_cast<std::int64_t>({value}) == {v}" for v in sorted(sig.values))
    if sig.is_integer:
        # Bounds the field type already guarantees are left out (g++ -Wtype-limits).
        t = int_type(sig)
        bits = int(re.sub(r"\D", "", t))
        tmin, tmax = (0, (1 << bits) - 1) if t.startswith("std::u") else (-(1 << (bits - 1)), (1 << (bits - 1)) - 1)
        v = f"static_cast<std::int64_t>({value})"
        terms = ([f"{v} >= {lit(sig.raw_min)}"] if sig.raw_min > tmin or value == "raw" else []) + \
                ([f"{v} <= {lit(sig.raw_max)}"] if sig.raw_max < tmax or value == "raw" else [])
        return " && ".join(terms) if terms else f"((void){value}, true)"
    return (f"detail::physical_to_raw({value}, {fnum(sig.factor)}, {fnum(sig.offset)}, {lit(sig.raw_min)}, "
            f"{lit(sig.raw_max)}, raw)")


def emit_signal_helpers(out: list[str], msg: Message, ns: str) -> None:
    out.append(f"namespace {ns} {{")
    for sig in msg.signals:
        t = field_type(msg, sig)
        arg = "double v" if t == "double" else f"{t} v"
        out.append(f"[[nodiscard]] inline bool {snake(sig.name)}_is_in_range({arg}) {{")
        if t == "double":
            out.append("  std::int64_t raw = 0;")
        out.append(f"  return {range_check(sig, 'v')};")
        out.append("}")
    for sig in msg.signals:
        if sig.values:
            items = ", ".join(f"{{{v}, \"{t}\"}}" for v, t in sorted(sig.values.items()))
            out.append(f"inline constexpr ValueName k{sig.name}Values[] = {{{items}}};  // VAL_")
    out.append(f"inline constexpr SignalInfo kSignals[] = {{")
    for sig in msg.signals:
        out.append(f"    {{\"{sig.name}\", {sig.start_bit}, {sig.length}, {'true' if sig.big_endian else 'false'}, "
                   f"{'true' if sig.signed else 'false'}, {fnum(sig.factor)}, {fnum(sig.offset)}, "
                   f"{fnum(sig.minimum)}, {fnum(sig.maximum)}, {lit(sig.raw_min)}, {lit(sig.raw_max)}, "
                   f"\"{sig.unit}\", {'true' if sig.values else 'false'}, "
                   f"{f'k{sig.name}Values' if sig.values else 'nullptr'}, {len(sig.values)}}},")
    out.append("};")
    out.append(f"}}  // namespace {ns}")
    out.append("")


def emit_pack_unpack(out: list[str], msg: Message, ns: str, tname: str, template: str) -> None:
    """pack, unpack, to_physical and from_physical of the struct `tname`; `template` is the
    template head ("template <std::size_t N>") of a family's shared codecs, or empty."""
    tmpl = [template] if template else []
    out.extend(tmpl)
    out.append(f"[[nodiscard]] inline Status pack(const {tname}& m, std::uint8_t* data) {{")
    out.append("  if (data == nullptr) {")
    out.append("    return Status::null_data;")
    out.append("  }")
    out.append(f"  std::uint8_t out[{max(msg.dlc, 1)}] = {{}};")
    out.append("  std::int64_t raw = 0;")
    for sig in msg.signals:
        fld = f"m.{snake(sig.name)}"
        out.append(f"  if (!{ns}::{snake(sig.name)}_is_in_range({fld})) {{")
        out.append("    return Status::out_of_range;")
        out.append("  }")
        if sig.values or sig.is_integer:
            out.append(f"  raw = static_cast<std::int64_t>({fld});")
        else:
            out.append(f"  (void)detail::physical_to_raw({fld}, {fnum(sig.factor)}, {fnum(sig.offset)}, "
                       f"{lit(sig.raw_min)}, {lit(sig.raw_max)}, raw);")
        fn = "insert_motorola" if sig.big_endian else "insert_intel"
        out.append(f"  detail::{fn}(out, {sig.start_bit}U, {sig.length}U, detail::to_field(raw, {sig.length}U));")
    out.append(f"  for (std::size_t i = 0; i < {msg.dlc}U; ++i) {{")
    out.append("    data[i] = out[i];")
    out.append("  }")
    out.append("  return Status::ok;")
    out.append("}")
    out.append("")
    out.extend(tmpl)
    out.append(f"[[nodiscard]] inline Status unpack(const std::uint8_t* data, std::uint8_t len, {tname}& m) {{")
    out.append("  if (data == nullptr) {")
    out.append("    return Status::null_data;")
    out.append("  }")
    out.append(f"  if (len != {tname}::kDlc) {{")
    out.append("    return Status::wrong_dlc;")
    out.append("  }")
    out.append(f"  {tname} t{{}};")
    out.append("  std::int64_t raw = 0;")
    for sig in msg.signals:
        out.append(f"  raw = {extract_expr(sig)};")
        out.append(f"  if (raw < {lit(sig.raw_min)} || raw > {lit(sig.raw_max)}) {{")
        out.append("    return Status::out_of_range;")
        out.append("  }")
        fld = f"t.{snake(sig.name)}"
        t = field_type(msg, sig)
        if sig.values:
            out.append(f"  if (!({range_check(sig, 'raw')})) {{")
            out.append("    return Status::out_of_range;")
            out.append("  }")
            out.append(f"  {fld} = static_cast<{t}>(raw);")
        elif sig.is_integer:
            out.append(f"  {fld} = static_cast<{t}>(raw);")
        else:
            out.append(f"  {fld} = detail::raw_to_physical(raw, {fnum(sig.factor)}, {fnum(sig.offset)});")
    out.append("  m = t;")
    out.append("  return Status::ok;")
    out.append("}")
    out.append("")
    # Generic physical access (values in DBC signal order).
    out.extend(tmpl)
    out.append(f"inline void to_physical(const {tname}& m, double* values) {{")
    for i, sig in enumerate(msg.signals):
        out.append(f"  values[{i}] = static_cast<double>(m.{snake(sig.name)});")
    out.append("}")
    out.extend(tmpl)
    out.append(f"[[nodiscard]] inline Status from_physical(const double* values, {tname}& m) {{")
    out.append(f"  {tname} t{{}};")
    out.append("  std::int64_t raw = 0;")
    for i, sig in enumerate(msg.signals):
        fld = f"t.{snake(sig.name)}"
        if sig.values or sig.is_integer:
            out.append(f"  if (!detail::physical_to_raw(values[{i}], 1.0, 0.0, {lit(sig.raw_min)}, "
                       f"{lit(sig.raw_max)}, raw)) {{")
            out.append("    return Status::out_of_range;")
            out.append("  }")
            out.append(f"  {fld} = static_cast<{field_type(msg, sig)}>(raw);")
        else:
            out.append(f"  {fld} = values[{i}];")
    out.append("  m = t;")
    out.append("  return Status::ok;")
    out.append("}")
    out.append("")


HEADER_TOP = """\
// ============================================================================================
// GENERATED FILE — DO NOT EDIT.
// Source: {dbc}   Generator: tools/dbc_codegen/dbc_codegen.py
// Regenerated at build time by the gw_dbc target; edit the DBC instead.
// ============================================================================================
#pragma once

#include <cstddef>
#include <cstdint>

#include "can_dbc/dbc_runtime.hpp"

namespace gw::dbc {{

inline constexpr std::uint32_t kBitrate = {bitrate}U;  // BA_ "Baudrate" (CAN FD: the arbitration rate)
inline constexpr std::uint32_t kDataBitrate = {data_bitrate}U;  // BA_ "GwDataBitrate": CAN FD data phase (BRS)

enum class Node : std::uint8_t {{
{nodes}
}};

struct ValueName {{  // one VAL_ entry
  std::int64_t raw;
  const char* name;
}};

struct SignalInfo {{
  const char* name;
  std::uint16_t start_bit;  // DBC start bit: LSB for Intel, MSB (sawtooth) for Motorola
  std::uint8_t length;
  bool big_endian;
  bool is_signed;
  double factor;
  double offset;
  double minimum;
  double maximum;
  std::int64_t raw_min;
  std::int64_t raw_max;
  const char* unit;
  bool has_value_table;
  const ValueName* values;  // VAL_ table sorted by raw value, nullptr without one
  std::size_t value_count;
}};

struct MessageInfo {{
  std::uint32_t id;
  const char* name;
  std::uint8_t dlc;             // payload bytes (0..8 classic, up to 64 CAN FD)
  bool is_fd;                   // VFrameFormat StandardCAN_FD
  std::uint32_t cycle_time_ms;  // 0 = event driven
  Node sender;
  std::uint8_t receivers;  // bit i set = Node with value i receives it
  bool is_iso_tp;
  bool has_e2e;
  std::uint16_t e2e_data_id;
  std::uint8_t e2e_max_delta_counter;
  std::uint32_t e2e_timeout_ms;
  const SignalInfo* signals;
  std::size_t signal_count;
}};

"""


def generate(db: Database, dbc_display: str) -> str:
    out: list[str] = []
    nodes = "\n".join(f"  {value_name(n.lower().capitalize())} = {i}," for i, n in enumerate(db.nodes))
    bitrate = db.network_attributes.get("Baudrate", db.attr_defs.get("Baudrate", ("", "", 500000))[2])
    data_bitrate = db.network_attributes.get("GwDataBitrate", db.attr_defs.get("GwDataBitrate", ("", "", 0))[2]) or 0
    out.append(HEADER_TOP.format(dbc=dbc_display, bitrate=bitrate, data_bitrate=data_bitrate, nodes=nodes))
    for name, msgs, sig in assign_enum_names(db.messages):
        emit_enum(out, name, msgs, sig)
    families = find_families(db)
    family_of = {m.name: base for base, members in families.items() for m in members}
    index_of = {m.name: i for i, m in enumerate(db.messages)}
    helpers = {m.name: snake(family_of.get(m.name, m.name)) for m in db.messages}  # signal helper namespace
    for index, msg in enumerate(db.messages):
        base = family_of.get(msg.name)
        if base is None:
            emit_struct(out, db, msg, index)
            emit_signal_helpers(out, msg, helpers[msg.name])
            emit_pack_unpack(out, msg, helpers[msg.name], msg.name, "")
            emit_saturated(out, msg, msg.name, "")
        elif msg is families[base][0]:  # the family's one layout, where its first member stands
            members = families[base]
            constants = [struct_constants(db, m, index_of[m.name]) for m in members]
            emit_family_struct(out, base, members, constants, emit_fields)
            tname = f"{template_name(base)}<N>"
            emit_signal_helpers(out, msg, helpers[msg.name])
            emit_pack_unpack(out, msg, helpers[msg.name], tname, "template <std::size_t N>")
            emit_saturated(out, msg, tname, "template <std::size_t N>")
    emit_families(out, db)
    out.append(f"inline constexpr std::size_t kMessageCount = {len(db.messages)};")
    out.append("inline constexpr MessageInfo kMessages[kMessageCount] = {")
    for msg in db.messages:
        data_id = db.attr(msg, "GwE2eDataId") or 0
        receivers = sorted({db.nodes.index(r) for s in msg.signals for r in s.receivers if r in db.nodes})
        mask = sum(1 << r for r in receivers)
        timeout = db.attr(msg, "GenMsgCycleTime") * db.attr(msg, "GwE2eTimeoutCycles") if data_id else 0
        ns = helpers[msg.name]
        out.append(f"    {{{msg.frame_id:#05x}U, \"{msg.name}\", {msg.dlc}, {'true' if msg.is_fd else 'false'}, "
                   f"{db.attr(msg, 'GenMsgCycleTime')}U, "
                   f"Node::{value_name(msg.sender.lower().capitalize())}, {mask:#04x}U, "
                   f"{'true' if db.attr(msg, 'GwIsoTp') else 'false'}, {'true' if data_id else 'false'}, "
                   f"{data_id:#06x}U, {db.attr(msg, 'GwE2eMaxDeltaCounter') if data_id else 0}, {timeout}U, "
                   f"{ns}::kSignals, {len(msg.signals)}}},")
    out.append("};")
    out.append("")
    out.append("// Index of the message with this identifier in kMessages, or -1.")
    out.append("constexpr int find_message_index(std::uint32_t id) {")
    out.append("  switch (id) {")
    for i, msg in enumerate(db.messages):
        out.append(f"    case {msg.name}::kId: return {i};")
    out.append("    default: return -1;")
    out.append("  }")
    out.append("}")
    out.append("")
    out.append("// Unpacks the message with identifier `id` and calls visitor(const Msg&) on success.")
    out.append("template <class Visitor>")
    out.append("[[nodiscard]] Status unpack_visit(std::uint32_t id, const std::uint8_t* data, std::uint8_t len,")
    out.append("                                  Visitor&& visitor) {")
    out.append("  switch (id) {")
    for msg in db.messages:
        out.append(f"    case {msg.name}::kId: {{")
        out.append(f"      {msg.name} m{{}};")
        out.append("      const Status s = unpack(data, len, m);")
        out.append("      if (s == Status::ok) {")
        out.append("        visitor(static_cast<const " + msg.name + "&>(m));")
        out.append("      }")
        out.append("      return s;")
        out.append("    }")
    out.append("    default: return Status::unknown_id;")
    out.append("  }")
    out.append("}")
    out.append("")
    out.append("// Generic access in DBC signal order (kMessages[i].signals), through the typed codecs.")
    out.append("[[nodiscard]] inline Status unpack_physical(std::uint32_t id, const std::uint8_t* data, std::uint8_t len,")
    out.append("                                            double* values, std::size_t capacity) {")
    out.append("  const int index = find_message_index(id);")
    out.append("  if (index < 0) {")
    out.append("    return Status::unknown_id;")
    out.append("  }")
    out.append("  if (values == nullptr || capacity < kMessages[index].signal_count) {")
    out.append("    return Status::bad_count;")
    out.append("  }")
    out.append("  return unpack_visit(id, data, len, [values](const auto& m) { to_physical(m, values); });")
    out.append("}")
    out.append("")
    out.append("[[nodiscard]] inline Status pack_physical(std::uint32_t id, const double* values, std::size_t count,")
    out.append("                                          std::uint8_t* data) {")
    out.append("  switch (id) {")
    for msg in db.messages:
        out.append(f"    case {msg.name}::kId: {{")
        out.append(f"      if (values == nullptr || count != {len(msg.signals)}U) {{")
        out.append("        return Status::bad_count;")
        out.append("      }")
        out.append(f"      {msg.name} m{{}};")
        out.append("      const Status s = from_physical(values, m);")
        out.append("      return s == Status::ok ? pack(m, data) : s;")
        out.append("    }")
    out.append("    default: return Status::unknown_id;")
    out.append("  }")
    out.append("}")
    out.append("")
    out.append("}  // namespace gw::dbc")
    return "\n".join(out) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--output", help="header to write; omit to only validate")
    ap.add_argument("--display-name", help="DBC name printed in the banner (default: as given)")
    args = ap.parse_args()
    try:
        db = load(args.dbc)
    except DbcError as e:
        print(e, file=sys.stderr)
        return 1
    except OSError as e:
        print(f"{args.dbc}:0: error: {e.strerror}", file=sys.stderr)
        return 1
    if args.output:
        try:
            text = generate(db, args.display_name or args.dbc)
        except ValueError as e:
            print(f"{args.dbc}:0: error: {e}", file=sys.stderr)
            return 1
        os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
        tmp = args.output + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, args.output)  # atomic: a failed run never leaves a half header
    return 0


if __name__ == "__main__":
    sys.exit(main())
