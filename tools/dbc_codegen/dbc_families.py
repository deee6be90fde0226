"""Message families: messages named <Base><N> (N = 0, 1, ...) with identical signal layouts,
such as SpatLight0..SpatLight7 (one ID and E2E data ID per traffic light). Because their
layouts are identical, <Base>0 serves as the canonical type for the whole family: its pack()
bytes are valid for every member, and each member converts to it."""

from __future__ import annotations

import re

from dbc_model import Database, Message
from dbc_names import field_type, snake


def _layout(msg: Message):
    return [(s.name, s.start_bit, s.length, s.big_endian, s.signed, s.factor, s.offset, s.minimum, s.maximum,
             tuple(sorted(s.values.items()))) for s in msg.signals]


def find_families(db: Database) -> dict[str, list[Message]]:
    groups: dict[str, list[tuple[int, Message]]] = {}
    for msg in db.messages:
        m = re.fullmatch(r"(.*\D)(\d+)", msg.name)
        if m:
            groups.setdefault(m.group(1), []).append((int(m.group(2)), msg))
    families = {}
    for base, members in groups.items():
        members.sort(key=lambda x: x[0])
        if len(members) < 2 or [n for n, _ in members] != list(range(len(members))):
            continue
        if any(_layout(msg) != _layout(members[0][1]) for _, msg in members):
            continue
        families[base] = [msg for _, msg in members]
    return families


def emit_families(out: list[str], db: Database) -> None:
    for base, members in find_families(db).items():
        canon = members[0]
        n = len(members)
        out.append(f"// Family {base}: {canon.name}..{members[-1].name} share one layout; {canon.name} is canonical.")
        out.append(f"inline constexpr std::size_t k{base}Count = {n};")
        out.append(f"inline constexpr std::uint32_t k{base}Ids[k{base}Count] = {{"
                   + ", ".join(f"{m.name}::kId" for m in members) + "};")
        out.append(f"inline constexpr std::size_t k{base}Indices[k{base}Count] = {{"
                   + ", ".join(f"{m.name}::kIndex" for m in members) + "};")
        out.append(f"// Member number of a {base} identifier, or -1.")
        out.append(f"constexpr int {snake(base)}_number(std::uint32_t id) {{")
        out.append("  switch (id) {")
        for k, m in enumerate(members):
            out.append(f"    case {m.name}::kId: return {k};")
        out.append("    default: return -1;")
        out.append("  }")
        out.append("}")
        out.append(f"template <class T>")
        out.append(f"struct {base}Family {{")
        out.append("  static constexpr bool kMember = false;")
        out.append("};")
        for k, m in enumerate(members):
            out.append(f"template <>")
            out.append(f"struct {base}Family<{m.name}> {{")
            out.append("  static constexpr bool kMember = true;")
            out.append(f"  static constexpr std::size_t kNumber = {k};")
            out.append("};")
        for m in members:
            out.append(f"constexpr {canon.name} to_{snake(canon.name)}(const {m.name}& m) {{")
            out.append(f"  {canon.name} t{{}};")
            for sig, csig in zip(m.signals, canon.signals):
                fld = snake(sig.name)
                if sig.values:
                    out.append(f"  t.{fld} = static_cast<{field_type(canon, csig)}>(m.{fld});")
                else:
                    out.append(f"  t.{fld} = m.{fld};")
            out.append("  return t;")
            out.append("}")
        out.append("")
