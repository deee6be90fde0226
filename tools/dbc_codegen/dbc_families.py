"""Message families: messages named <Base><N> (N = 0, 1, ...) with identical payloads (DLC,
frame format and signal layout), such as SpatLight0..SpatLight7 (one ID and E2E data ID per
traffic light). A family is emitted as one layout: the struct template <Base>N<N> whose
constants that differ between members (ID, name, index in kMessages, E2E data ID) are
computed from N, with `using <Base>K = <Base>N<K>;` per member, and one set of codecs
(pack, unpack, to_physical, from_physical, saturated) templated on N. <Base>0 is the
canonical member: every member converts to it (to_<base>0), and its pack() bytes are valid
for every member."""

from __future__ import annotations

import re

from dbc_model import Database, Message
from dbc_names import snake

# Family tables of member constants that code indexes by member number; any other constant
# that differs between members, not as a + d * N, is read from k<Base><Constant>ByMember.
_TABLES = {"kId": "Ids", "kIndex": "Indices", "kName": "Names"}


def _layout(msg: Message):
    return (msg.dlc, msg.is_fd) + tuple(
        (s.name, s.start_bit, s.length, s.big_endian, s.signed, s.factor, s.offset, s.minimum, s.maximum,
         tuple(sorted(s.values.items()))) for s in msg.signals)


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
    taken = {m.name for m in db.messages} | {snake(m.name) for m in db.messages}
    for base in families:
        for name in (template_name(base), snake(base)):
            if name in taken:
                raise ValueError(f"family {base}: the generated name {name} collides with a message")
    return families


def template_name(base: str) -> str:
    return f"{base}N"


def table_name(base: str, constant: str) -> str:
    return f"k{base}{_TABLES.get(constant, constant[1:] + 'ByMember')}"


def _step(numbers: list) -> int | None:
    """d when numbers[k] == numbers[0] + d * k for every k (d > 0), else None."""
    if any(v is None for v in numbers):
        return None
    d = numbers[1] - numbers[0]
    if d <= 0 or any(v != numbers[0] + d * k for k, v in enumerate(numbers)):
        return None
    return d


def _comment(base: str, members: list[Message]) -> list[str]:
    """The members' CM_ text with the member number written N, when that makes them one text;
    else each member's own."""
    def generic(msg: Message, k: int) -> str:
        return re.sub(rf"(?<![0-9]){k}(?![0-9A-Za-z])", "N", msg.comment)

    texts = {generic(m, k) for k, m in enumerate(members)}
    if len(texts) == 1:
        return [f"// {texts.pop()}"] if members[0].comment else []
    return [f"// {m.name}: {m.comment}" for m in members if m.comment]


def emit_family_struct(out: list[str], base: str, members: list[Message], constants: list[list[tuple]],
                       emit_fields) -> None:
    """The family's member tables and struct template. constants[k] are member k's struct
    constants as (C++ type, name, literal, number or None, trailing comment); emit_fields
    appends the (shared) signal fields and limits."""
    n = len(members)
    tname = template_name(base)
    out.append(f"// Family {base}: {members[0].name}..{members[-1].name} share one layout, {tname}<N>.")
    out.append(f"inline constexpr std::size_t k{base}Count = {n};")
    lines = []
    for column in zip(*constants):
        ctype, name, _, _, comment = column[0]
        literals = [c[2] for c in column]
        if len(set(literals)) == 1 and name not in _TABLES:
            lines.append(f"  static constexpr {ctype} {name} = {literals[0]};{comment}")
            continue
        d = _step([c[3] for c in column])
        if d is None or name in _TABLES:
            out.append(f"inline constexpr {ctype} {table_name(base, name)}[k{base}Count] = {{{', '.join(literals)}}};")
        if d is None:
            value = f"{table_name(base, name)}[N]"
        else:
            term = "N" if d == 1 else f"{d}U * N"
            value = f"{literals[0]} + {term}" if ctype == "std::size_t" else f"static_cast<{ctype}>({literals[0]} + {term})"
        lines.append(f"  static constexpr {ctype} {name} = {value};{comment}")
    out.extend(_comment(base, members))
    out.append("template <std::size_t N>")
    out.append(f"struct {tname} {{")
    out.append(f"  static_assert(N < k{base}Count, \"{tname}<N>: N is a member number, 0..{n - 1}\");")
    out.extend(lines)
    emit_fields(out, members[0])
    out.append("};")
    for k, m in enumerate(members):
        out.append(f"using {m.name} = {tname}<{k}>;")
    out.append("")


def emit_families(out: list[str], db: Database) -> None:
    """What follows the codecs of each family: member number of an ID, the membership trait
    and the conversion to the canonical member."""
    for base, members in find_families(db).items():
        canon = members[0]
        tname = template_name(base)
        ids = [m.frame_id for m in members]
        out.append(f"// Member number of a {base} identifier, or -1.")
        out.append(f"constexpr int {snake(base)}_number(std::uint32_t id) {{")
        if ids == list(range(ids[0], ids[0] + len(ids))):
            low = f"id >= {canon.name}::kId && " if ids[0] > 0 else ""  # (unsigned >= 0: -Wtype-limits)
            out.append(f"  return {low}id <= {members[-1].name}::kId ? static_cast<int>(id - {canon.name}::kId) : -1;")
        else:
            out.append(f"  for (std::size_t k = 0; k < k{base}Count; ++k) {{")
            out.append(f"    if (k{base}Ids[k] == id) {{")
            out.append("      return static_cast<int>(k);")
            out.append("    }")
            out.append("  }")
            out.append("  return -1;")
        out.append("}")
        out.append("template <class T>")
        out.append(f"struct {base}Family {{")
        out.append("  static constexpr bool kMember = false;")
        out.append("};")
        out.append("template <std::size_t N>")
        out.append(f"struct {base}Family<{tname}<N>> {{")
        out.append("  static constexpr bool kMember = true;")
        out.append("  static constexpr std::size_t kNumber = N;")
        out.append("};")
        out.append("template <std::size_t N>")
        out.append(f"constexpr {canon.name} to_{snake(canon.name)}(const {tname}<N>& m) {{")
        out.append(f"  {canon.name} t{{}};")
        for sig in canon.signals:
            fld = snake(sig.name)
            out.append(f"  t.{fld} = m.{fld};")
        out.append("  return t;")
        out.append("}")
        out.append("")
