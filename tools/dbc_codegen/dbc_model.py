"""A small, strict DBC reader for the greenwave code generator.

It reads the subset of the Vector DBC format that greenwave uses (VERSION, NS_, BS_, BU_,
BO_, SG_, CM_, BA_DEF_, BA_DEF_DEF_, BA_, VAL_) and rejects everything else with
`file:line: error: what is wrong`, so a broken DBC fails the build where the mistake is.
canmatrix is deliberately not used here: the build path must not depend on it (it is used
by the tests to cross-check our codecs).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from fractions import Fraction


class DbcError(Exception):
    def __init__(self, path: str, line: int, message: str):
        super().__init__(f"{path}:{line}: error: {message}")


@dataclass
class Signal:
    name: str
    line: int
    start_bit: int
    length: int
    big_endian: bool  # DBC @0 (Motorola); start bit is the MSB in sawtooth numbering
    signed: bool
    factor: Fraction
    offset: Fraction
    minimum: Fraction
    maximum: Fraction
    unit: str
    receivers: list[str]
    comment: str = ""
    values: dict[int, str] = field(default_factory=dict)
    raw_min: int = 0
    raw_max: int = 0

    def bits(self) -> list[int]:
        """Frame bit indices (byte*8 + bit-in-byte) in order MSB..LSB of the raw value."""
        if not self.big_endian:
            return [self.start_bit + k for k in reversed(range(self.length))]
        out, pos = [], self.start_bit
        for _ in range(self.length):
            out.append(pos)
            pos = pos + 15 if pos % 8 == 0 else pos - 1
        return out

    @property
    def is_integer(self) -> bool:
        return self.factor == 1 and self.offset == 0


@dataclass
class Message:
    frame_id: int
    name: str
    dlc: int
    sender: str
    line: int
    signals: list[Signal] = field(default_factory=list)
    comment: str = ""
    attributes: dict[str, object] = field(default_factory=dict)
    is_fd: bool = False  # VFrameFormat StandardCAN_FD (set by dbc_validate.load)


@dataclass
class Database:
    path: str
    version: str = ""
    nodes: list[str] = field(default_factory=list)
    messages: list[Message] = field(default_factory=list)
    comment: str = ""
    attr_defs: dict[str, tuple[str, str, object]] = field(default_factory=dict)  # name -> (scope, type, default)
    network_attributes: dict[str, object] = field(default_factory=dict)
    attr_ranges: dict[str, tuple[Fraction, Fraction]] = field(default_factory=dict)  # INT/HEX/FLOAT limits
    attr_enums: dict[str, list[str]] = field(default_factory=dict)  # ENUM attribute -> its values

    def message_by_id(self, frame_id: int) -> Message | None:
        return next((m for m in self.messages if m.frame_id == frame_id), None)

    def attr(self, msg: Message, name: str) -> object:
        if name in msg.attributes:
            return msg.attributes[name]
        return self.attr_defs[name][2] if name in self.attr_defs else None


_TOKEN = re.compile(r'\s*(?:(?P<str>"(?:[^"\\]|\\.)*")|(?P<num>-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?)'
                    r'|(?P<id>[A-Za-z_][A-Za-z0-9_]*)|(?P<punct>[:;|@+\-()\[\],]))')
_KEYWORDS = {"VERSION", "NS_", "BS_", "BU_", "BO_", "SG_", "CM_", "BA_DEF_", "BA_DEF_DEF_", "BA_",
             "VAL_", "VAL_TABLE_", "BO_TX_BU_", "SIG_VALTYPE_", "EV_", "SIG_GROUP_", "BA_DEF_REL_",
             "BA_REL_", "BA_DEF_DEF_REL_", "SG_MUL_VAL_", "ENVVAR_DATA_", "SGTYPE_"}
_SUPPORTED = {"VERSION", "NS_", "BS_", "BU_", "BO_", "SG_", "CM_", "BA_DEF_", "BA_DEF_DEF_", "BA_", "VAL_"}


def _tokenize(path: str, text: str) -> list[tuple[str, str, int]]:
    tokens, pos, line = [], 0, 1
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            rest = text[pos:]
            stripped = rest.lstrip()
            if not stripped:
                break
            line += rest[: len(rest) - len(stripped)].count("\n")
            raise DbcError(path, line, f"unexpected character {stripped[0]!r}")
        line += text[pos:m.start(m.lastgroup)].count("\n")
        kind = m.lastgroup
        value = m.group(kind)
        tokens.append((kind, value, line))
        line += value.count("\n")
        pos = m.end()
    return tokens


class _Parser:
    def __init__(self, path: str, text: str):
        self.path = path
        self.toks = _tokenize(path, text)
        self.i = 0
        self.db = Database(path=path)

    # --- token helpers -------------------------------------------------------------
    def line(self) -> int:
        return self.toks[min(self.i, len(self.toks) - 1)][2] if self.toks else 1

    def fail(self, message: str, line: int | None = None):
        raise DbcError(self.path, line if line is not None else self.line(), message)

    def peek(self) -> tuple[str, str, int] | None:
        return self.toks[self.i] if self.i < len(self.toks) else None

    def take(self, kind: str | None = None, value: str | None = None, what: str = "") -> str:
        tok = self.peek()
        if tok is None:
            self.fail(f"unexpected end of file, expected {what or value or kind}")
        if (kind and tok[0] != kind) or (value is not None and tok[1] != value):
            self.fail(f"expected {what or value or kind}, found {tok[1]!r}")
        self.i += 1
        return tok[1]

    def number(self, what: str) -> Fraction:
        return Fraction(self.take("num", what=what))

    def integer(self, what: str) -> int:
        value = self.number(what)
        if value.denominator != 1:
            self.fail(f"{what} must be an integer, found {float(value)}")
        return int(value)

    def string(self, what: str) -> str:
        return self.take("str", what=what)[1:-1].replace('\\"', '"')

    def at_keyword(self) -> bool:
        tok = self.peek()
        return tok is None or (tok[0] == "id" and tok[1] in _KEYWORDS)

    # --- statements ----------------------------------------------------------------
    def parse(self) -> Database:
        while self.peek() is not None:
            kind, word, line = self.peek()
            if kind != "id" or word not in _KEYWORDS:
                self.fail(f"unknown statement {word!r}")
            if word not in _SUPPORTED:
                self.fail(f"statement {word} is not supported by the greenwave generator")
            self.i += 1
            getattr(self, "_st_" + word.strip("_").lower())(line)
        return self.db

    def _st_version(self, _line):
        self.db.version = self.string("version string")

    def _st_ns(self, _line):
        self.take("punct", ":")
        while self.peek() is not None and not (self.peek()[0] == "id" and self.peek()[1] in {"BS_", "BU_"}):
            self.i += 1

    def _st_bs(self, _line):
        self.take("punct", ":")
        if self.peek() and self.peek()[0] == "num":
            self.fail("bit timing in BS_ is obsolete and not supported")

    def _st_bu(self, _line):
        self.take("punct", ":")
        while not self.at_keyword():
            name = self.take("id", what="node name")
            if name in self.db.nodes:
                self.fail(f"node {name} declared twice")
            self.db.nodes.append(name)

    def _st_bo(self, line):
        frame_id = self.integer("message id")
        name = self.take("id", what="message name")
        self.take("punct", ":")
        dlc = self.integer("DLC")
        sender = self.take("id", what="sender node")
        if frame_id & 0x80000000 or frame_id > 0x7FF:
            self.fail(f"message {name}: id {frame_id:#x} is not an 11-bit identifier", line)
        # The BO_ size is the payload in bytes (Vector writes 64 for a 64-byte CAN FD frame);
        # above 8 it must be a CAN FD length and the message VFrameFormat CAN FD (dbc_validate).
        if not 0 <= dlc <= 64:
            self.fail(f"message {name}: DLC {dlc} is not 0..64", line)
        if self.db.message_by_id(frame_id):
            self.fail(f"message {name}: id {frame_id:#x} already used by {self.db.message_by_id(frame_id).name}", line)
        if any(m.name == name for m in self.db.messages):
            self.fail(f"message name {name} used twice", line)
        if sender != "Vector__XXX" and sender not in self.db.nodes:
            self.fail(f"message {name}: sender {sender} is not a node of BU_", line)
        msg = Message(frame_id, name, dlc, sender, line)
        self.db.messages.append(msg)
        while self.peek() and self.peek()[1] == "SG_":
            sg_line = self.peek()[2]
            self.i += 1
            msg.signals.append(self._signal(msg, sg_line))

    def _signal(self, msg: Message, line: int) -> Signal:
        name = self.take("id", what="signal name")
        if self.peek() and self.peek()[0] == "id":
            self.fail(f"signal {name}: multiplexing is not supported", line)
        self.take("punct", ":")
        start = self.integer("start bit")
        self.take("punct", "|")
        length = self.integer("signal length")
        self.take("punct", "@")
        order = self.take("num", what="byte order 0 or 1")
        sign = self.take("punct", what="+ or -")
        if order not in ("0", "1") or sign not in "+-":
            self.fail(f"signal {name}: byte order must be @0/@1 followed by + or -", line)
        self.take("punct", "(")
        factor = self.number("factor")
        self.take("punct", ",")
        offset = self.number("offset")
        self.take("punct", ")")
        self.take("punct", "[")
        minimum = self.number("minimum")
        self.take("punct", "|")
        maximum = self.number("maximum")
        self.take("punct", "]")
        unit = self.string("unit")
        receivers = [self.take("id", what="receiver node")]
        while self.peek() and self.peek()[1] == ",":
            self.i += 1
            receivers.append(self.take("id", what="receiver node"))
        sig = Signal(name, line, start, length, order == "0", sign == "-", factor, offset, minimum,
                     maximum, unit, receivers)
        if any(s.name == name for s in msg.signals):
            self.fail(f"signal {name} defined twice in message {msg.name}", line)
        for r in receivers:
            if r != "Vector__XXX" and r not in self.db.nodes:
                self.fail(f"signal {name}: receiver {r} is not a node of BU_", line)
        return sig

    def _find_msg(self, frame_id: int, line: int) -> Message:
        msg = self.db.message_by_id(frame_id)
        if msg is None:
            self.fail(f"no message with id {frame_id} ({frame_id:#x})", line)
        return msg

    def _find_sig(self, msg: Message, name: str, line: int) -> Signal:
        sig = next((s for s in msg.signals if s.name == name), None)
        if sig is None:
            self.fail(f"message {msg.name} has no signal {name}", line)
        return sig

    def _st_cm(self, line):
        tok = self.peek()
        if tok and tok[0] == "str":
            self.db.comment = self.string("comment")
        else:
            scope = self.take("id", what="BU_, BO_ or SG_")
            if scope == "BU_":
                node = self.take("id", what="node")
                if node not in self.db.nodes:
                    self.fail(f"comment for unknown node {node}", line)
                self.string("comment")
            elif scope == "BO_":
                msg = self._find_msg(self.integer("message id"), line)
                msg.comment = self.string("comment")
            elif scope == "SG_":
                msg = self._find_msg(self.integer("message id"), line)
                sig = self._find_sig(msg, self.take("id", what="signal"), line)
                sig.comment = self.string("comment")
            else:
                self.fail(f"comments on {scope} are not supported", line)
        self.take("punct", ";")

    def _attr_value(self, name: str, type_name: str, line: int) -> object:
        if type_name == "STRING":
            return self.string("attribute value")
        if type_name == "ENUM":
            # BA_ gives the value's index (as Vector writes it), BA_DEF_DEF_ its name; both are
            # kept as the name.
            values = self.db.attr_enums[name]
            if self.peek() and self.peek()[0] == "num":
                index = self.integer("enum index")
                if not 0 <= index < len(values):
                    self.fail(f"attribute {name}: enum index {index} outside 0..{len(values) - 1}", line)
                return values[index]
            text = self.string("attribute value")
            if text not in values:
                self.fail(f"attribute {name}: {text!r} is not one of its enum values", line)
            return text
        value = self.number("attribute value")
        lo, hi = self.db.attr_ranges[name]
        if not lo <= value <= hi and not (lo == hi == 0):  # [0, 0] means unlimited in DBC
            self.fail(f"attribute {name}: value {value} outside its definition [{lo}, {hi}]", line)
        if type_name in ("INT", "HEX") and value.denominator != 1:
            self.fail(f"attribute {name}: {type_name} value {float(value)} is not an integer", line)
        return int(value) if type_name in ("INT", "HEX") else value

    def _st_ba_def(self, line):
        scope = ""
        if self.peek() and self.peek()[0] == "id":
            scope = self.take("id")
            if scope not in ("BU_", "BO_", "SG_", "EV_"):
                self.fail(f"unknown attribute scope {scope}", line)
        name = self.string("attribute name")
        type_name = self.take("id", what="attribute type")
        if type_name in ("INT", "HEX", "FLOAT"):
            lo = self.number("attribute minimum")
            hi = self.number("attribute maximum")
            if lo > hi:
                self.fail(f"attribute {name}: minimum {lo} above maximum {hi}", line)
            self.db.attr_ranges[name] = (lo, hi)
        elif type_name == "ENUM":
            values = [self.string("enum value")]
            while self.peek() and self.peek()[1] == ",":
                self.i += 1
                values.append(self.string("enum value"))
            self.db.attr_enums[name] = values
        elif type_name != "STRING":
            self.fail(f"unknown attribute type {type_name}", line)
        self.db.attr_defs[name] = (scope, type_name, None)
        self.take("punct", ";")

    def _st_ba_def_def(self, line):
        name = self.string("attribute name")
        if name not in self.db.attr_defs:
            self.fail(f"default for undefined attribute {name}", line)
        scope, type_name, _ = self.db.attr_defs[name]
        self.db.attr_defs[name] = (scope, type_name, self._attr_value(name, type_name, line))
        self.take("punct", ";")

    def _st_ba(self, line):
        name = self.string("attribute name")
        if name not in self.db.attr_defs:
            self.fail(f"attribute {name} is used but not defined by BA_DEF_", line)
        scope, type_name, _ = self.db.attr_defs[name]
        if self.peek() and self.peek()[0] == "id":
            where = self.take("id")
            if where != "BO_" or scope != "BO_":
                self.fail(f"attribute {name}: only message (BO_) attributes are supported here", line)
            msg = self._find_msg(self.integer("message id"), line)
            msg.attributes[name] = self._attr_value(name, type_name, line)
        else:
            if scope:
                self.fail(f"attribute {name} is defined for {scope} but set on the network", line)
            self.db.network_attributes[name] = self._attr_value(name, type_name, line)
        self.take("punct", ";")

    def _st_val(self, line):
        msg = self._find_msg(self.integer("message id"), line)
        sig = self._find_sig(msg, self.take("id", what="signal"), line)
        while self.peek() and self.peek()[0] == "num":
            value = self.integer("value")
            text = self.string("value description")
            if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", text):
                self.fail(f"value description {text!r} of {msg.name}.{sig.name} is not an identifier", line)
            if value in sig.values:
                self.fail(f"value {value} of {msg.name}.{sig.name} described twice", line)
            sig.values[value] = text
        self.take("punct", ";")
