"""Signal limits and saturation for the greenwave DBC generator.

For every message: constexpr physical limits of each non-enum signal (k<Signal>Min /
k<Signal>Max, the DBC's [min|max], in the field's type), and saturated(m), which clamps every
such field into them, so code never retypes a DBC number to keep a value packable. Clamping
is v < min ? min : (v > max ? max : v), so a NaN stays NaN and pack() refuses it."""

from __future__ import annotations

import re

from dbc_model import Message, Signal
from dbc_names import field_type, fnum, snake


def _type_range(t: str) -> tuple[int, int]:
    bits = int(re.sub(r"\D", "", t))
    return (0, (1 << bits) - 1) if t.startswith("std::u") else (-(1 << (bits - 1)), (1 << (bits - 1)) - 1)


def _limit(msg: Message, sig: Signal, value) -> str:
    t = field_type(msg, sig)
    if t == "double":
        return fnum(value)
    return f"{int(value)}"


def limit_members(msg: Message) -> list[str]:
    """Lines inside `struct <Msg> {`: the limits of its non-enum signals."""
    out = []
    for sig in msg.signals:
        if sig.values:
            continue
        t = field_type(msg, sig)
        t = "double" if t == "double" else t
        out.append(f"  static constexpr {t} k{sig.name}Min = {_limit(msg, sig, sig.minimum)};  // DBC [min|max]")
        out.append(f"  static constexpr {t} k{sig.name}Max = {_limit(msg, sig, sig.maximum)};")
    return out


def emit_saturated(out: list[str], msg: Message, tname: str, template: str) -> None:
    """saturated() of the struct `tname` (a family's template when `template` is its head)."""
    out.append(f"// {tname} with every non-enum signal clamped into its DBC [min|max].")
    if template:
        out.append(template)
    out.append(f"[[nodiscard]] constexpr {tname} saturated({tname} m) {{")
    for sig in msg.signals:
        if sig.values:
            continue
        f = f"m.{snake(sig.name)}"
        lo, hi = f"{tname}::k{sig.name}Min", f"{tname}::k{sig.name}Max"
        t = field_type(msg, sig)
        if t == "double":
            out.append(f"  {f} = {f} < {lo} ? {lo} : ({f} > {hi} ? {hi} : {f});")
            continue
        # Integer fields: only the bounds the field type does not already guarantee.
        tmin, tmax = _type_range(t)
        if int(sig.minimum) > tmin:
            out.append(f"  if ({f} < {lo}) {{")
            out.append(f"    {f} = {lo};")
            out.append("  }")
        if int(sig.maximum) < tmax:
            out.append(f"  if ({f} > {hi}) {{")
            out.append(f"    {f} = {hi};")
            out.append("  }")
    out.append("  return m;")
    out.append("}")
    out.append("")
