"""C++ naming and literal helpers shared by the greenwave DBC generator modules."""

from __future__ import annotations

import re

from dbc_model import Message, Signal


def snake(name: str) -> str:
    s = re.sub(r"(?<=[a-z])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", name)
    return re.sub(r"_+", "_", s).lower()


def const_name(text: str) -> str:
    return "k" + text[0].upper() + text[1:]


def fnum(x) -> str:
    return repr(float(x))


def lit(v: int) -> str:
    return f"std::int64_t{{{v}}}" if v >= 0 else f"-std::int64_t{{{-v}}}"


def enum_name(msg: Message, sig: Signal) -> str:
    return msg.name + sig.name


def int_type(sig: Signal) -> str:
    lo, hi = sig.raw_min, sig.raw_max
    for bits in (8, 16, 32):
        if lo >= 0 and hi < (1 << bits):
            return f"std::uint{bits}_t"
        if lo >= -(1 << (bits - 1)) and hi < (1 << (bits - 1)):
            return f"std::int{bits}_t"
    return "std::int64_t"


def field_type(msg: Message, sig: Signal) -> str:
    if sig.values:
        return enum_name(msg, sig)
    return int_type(sig) if sig.is_integer else "double"
