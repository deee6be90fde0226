"""C++ naming and literal helpers shared by the greenwave DBC generator modules."""

from __future__ import annotations

import os
import re

from dbc_model import Message, Signal


def snake(name: str) -> str:
    s = re.sub(r"(?<=[a-z])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", name)
    return re.sub(r"_+", "_", s).lower()


# C++ keywords and alternative tokens a snake_case value name could collide with.
_CPP_KEYWORDS = frozenset("""
alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t char32_t class
compl concept const consteval constexpr constinit const_cast continue co_await co_return co_yield decltype
default delete do double dynamic_cast else enum explicit export extern false float for friend goto if inline
int long mutable namespace new noexcept not not_eq nullptr operator or or_eq private protected public register
reinterpret_cast requires return short signed sizeof static static_assert static_cast struct switch template
this thread_local throw true try typedef typeid typename union unsigned using virtual void volatile wchar_t
while xor xor_eq""".split())


def value_name(text: str) -> str:
    """Enumerator of a VAL_ entry or a node: its text in snake_case ("DpTracking" -> dp_tracking)."""
    name = snake(text)
    if not re.fullmatch(r"[a-z_][a-z0-9_]*", name) or name in _CPP_KEYWORDS:
        raise ValueError(f"value name '{text}' gives the enumerator '{name}', which is not a C++ identifier")
    return name


# Enum type of each (message, signal) with a value table: assign_enum_names() fills it.
_ENUM_NAMES: dict[tuple[str, str], str] = {}


def assign_enum_names(messages: list[Message]) -> list[tuple[str, list[Message], Signal]]:
    """One enum per distinct value table. A signal name whose every occurrence in the DBC has
    the same value table names the enum by itself (SpatLight0..7's Phase -> Phase; SpeedCommand's
    and EcuStatus's Mode -> Mode). A name that occurs with different tables is qualified by
    the common prefix of the messages that share each table (SimSync's Command ->
    SimSyncCommand, PlatoonRoundTx/Rx's Command -> PlatoonRoundCommand). Returns each enum
    once, with the messages that use it and the first signal that has it."""
    _ENUM_NAMES.clear()
    tables: dict[str, dict[tuple, list[Message]]] = {}
    first: dict[tuple[str, tuple], Signal] = {}
    for msg in messages:
        for sig in msg.signals:
            if sig.values:
                key = tuple(sorted(sig.values.items()))
                tables.setdefault(sig.name, {}).setdefault(key, []).append(msg)
                first.setdefault((sig.name, key), sig)
    enums = []
    taken = {m.name for m in messages} | {"Node", "Status"}
    for sig_name, by_table in tables.items():
        for key, msgs in by_table.items():
            if len(by_table) == 1:
                name = sig_name
            else:
                prefix = os.path.commonprefix([m.name for m in msgs])
                prefix = re.sub(r"(\d+|[TR])$", "", prefix) if len(msgs) > 1 else prefix
                name = prefix + sig_name
            if name in taken:
                raise ValueError(f"enum {name} of signal {sig_name} collides with another name of the header")
            taken.add(name)
            for m in msgs:
                _ENUM_NAMES[(m.name, sig_name)] = name
            enums.append((name, msgs, first[(sig_name, key)]))
    return enums


def fnum(x) -> str:
    return repr(float(x))


def lit(v: int) -> str:
    return f"std::int64_t{{{v}}}" if v >= 0 else f"-std::int64_t{{{-v}}}"


def enum_name(msg: Message, sig: Signal) -> str:
    return _ENUM_NAMES[(msg.name, sig.name)]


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
