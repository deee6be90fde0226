"""Semantic checks of a parsed DBC: everything the generated code relies on is proven here,
so a mistake in the DBC fails the build with `file:line: error: ...` instead of producing a
codec that silently truncates."""

from __future__ import annotations

import math
from fractions import Fraction

from dbc_model import Database, DbcError, Message, Signal, _Parser

E2E_CRC = "E2E_CRC"
E2E_COUNTER = "E2E_Counter"


def _raw_limits(sig: Signal) -> tuple[int, int]:
    if sig.signed:
        return -(1 << (sig.length - 1)), (1 << (sig.length - 1)) - 1
    return 0, (1 << sig.length) - 1


def _check_signal(db: Database, msg: Message, sig: Signal, owner: dict[int, str]) -> None:
    def fail(text: str):
        raise DbcError(db.path, sig.line, f"signal {msg.name}.{sig.name}: {text}")

    if not 1 <= sig.length <= 32:
        # The generated code keeps raw values in int64_t; 32 bits covers every greenwave signal.
        fail(f"length {sig.length} is not 1..32 (the greenwave codec supports up to 32-bit signals)")
    if sig.start_bit < 0 or sig.start_bit >= max(msg.dlc, 8) * 8:
        fail(f"start bit {sig.start_bit} is not 0..{max(msg.dlc, 8) * 8 - 1}")
    for bit in sorted(sig.bits()):
        if bit < 0 or bit >= msg.dlc * 8:
            fail(f"bit {bit} lies outside the {msg.dlc}-byte payload")
        if bit in owner:
            fail(f"overlaps signal {owner[bit]} at bit {bit}")
        owner[bit] = sig.name
    if sig.factor == 0:
        fail("factor is 0")
    if sig.factor < 0:
        fail("negative factors are not supported")
    if sig.minimum > sig.maximum:
        fail(f"minimum {float(sig.minimum)} is above maximum {float(sig.maximum)}")
    lo, hi = _raw_limits(sig)
    if sig.minimum == 0 and sig.maximum == 0:  # DBC convention: [0|0] means "no range given"
        sig.raw_min, sig.raw_max = lo, hi
    else:
        sig.raw_min = math.ceil((sig.minimum - sig.offset) / sig.factor)
        sig.raw_max = math.floor((sig.maximum - sig.offset) / sig.factor)
        if sig.raw_min < lo or sig.raw_max > hi:
            fail(f"range [{float(sig.minimum)}, {float(sig.maximum)}] needs raw values "
                 f"{sig.raw_min}..{sig.raw_max}, beyond the {sig.length}-bit "
                 f"{'signed' if sig.signed else 'unsigned'} field ({lo}..{hi})")
        if sig.raw_min > sig.raw_max:
            fail("no raw value lies inside [minimum, maximum]")
    if sig.values:
        if not sig.is_integer or sig.signed:
            fail("value tables are only supported on unsigned signals with factor 1, offset 0")
        for value in sig.values:
            if not sig.raw_min <= value <= sig.raw_max:
                fail(f"value table entry {value} lies outside [{sig.raw_min}, {sig.raw_max}]")


def _check_e2e(db: Database, msg: Message) -> None:
    data_id = db.attr(msg, "GwE2eDataId")
    if not data_id:
        if any(s.name in (E2E_CRC, E2E_COUNTER) for s in msg.signals):
            raise DbcError(db.path, msg.line, f"message {msg.name} has E2E signals but no GwE2eDataId")
        return
    crc = next((s for s in msg.signals if s.name == E2E_CRC), None)
    counter = next((s for s in msg.signals if s.name == E2E_COUNTER), None)
    if crc is None or counter is None:
        raise DbcError(db.path, msg.line,
                       f"message {msg.name} has GwE2eDataId but lacks {E2E_CRC} or {E2E_COUNTER}")
    # E2E profile 1 layout (AUTOSAR E2E spec, profile 1: CRC in byte 0, counter low nibble of byte 1).
    if crc.big_endian or crc.start_bit != 0 or crc.length != 8 or crc.signed:
        raise DbcError(db.path, crc.line, f"{msg.name}.{E2E_CRC} must be 0|8@1+ (byte 0)")
    if counter.big_endian or counter.start_bit != 8 or counter.length != 4 or counter.signed:
        raise DbcError(db.path, counter.line, f"{msg.name}.{E2E_COUNTER} must be 8|4@1+ (byte 1, low nibble)")
    if msg.dlc != 8:
        raise DbcError(db.path, msg.line, f"E2E message {msg.name} must have DLC 8")
    cycle = db.attr(msg, "GenMsgCycleTime")
    if not cycle:
        raise DbcError(db.path, msg.line, f"E2E message {msg.name} needs a GenMsgCycleTime for its timeout")


# CAN FD data lengths (ISO 11898-1:2015, DLC 9..15 → 12..64 bytes).
FD_LENGTHS = (0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64)
CLASSIC_FORMAT = "StandardCAN"
FD_FORMAT = "StandardCAN_FD"


def _check_frame_format(db: Database, msg: Message) -> None:
    """VFrameFormat (Vector): StandardCAN, or StandardCAN_FD for a CAN FD frame (11-bit IDs only)."""
    fmt = db.attr(msg, "VFrameFormat") if "VFrameFormat" in db.attr_defs else CLASSIC_FORMAT
    if fmt not in (CLASSIC_FORMAT, FD_FORMAT):
        raise DbcError(db.path, msg.line, f"message {msg.name}: VFrameFormat {fmt} is not supported "
                                          f"({CLASSIC_FORMAT} or {FD_FORMAT}, 11-bit identifiers)")
    msg.is_fd = fmt == FD_FORMAT
    if not msg.is_fd and msg.dlc > 8:
        raise DbcError(db.path, msg.line, f"message {msg.name}: DLC {msg.dlc} needs VFrameFormat {FD_FORMAT} "
                                          f"(classic CAN carries 0..8 bytes)")
    if msg.dlc not in FD_LENGTHS:
        raise DbcError(db.path, msg.line, f"message {msg.name}: DLC {msg.dlc} is not a CAN FD data length "
                                          f"({', '.join(map(str, FD_LENGTHS[8:]))})")


def load(path: str) -> Database:
    with open(path, encoding="utf-8") as f:
        text = f.read()
    db = _Parser(path, text).parse()
    if not db.nodes:
        raise DbcError(path, 1, "no nodes (BU_) declared")
    if not db.messages:
        raise DbcError(path, 1, "no messages (BO_) declared")
    for required in ("GenMsgCycleTime", "GwE2eDataId", "GwE2eMaxDeltaCounter", "GwE2eTimeoutCycles", "GwIsoTp"):
        if required not in db.attr_defs:
            raise DbcError(path, 1, f"attribute {required} is not defined (BA_DEF_ BO_)")
    data_ids: dict[int, Message] = {}
    for msg in db.messages:
        owner: dict[int, str] = {}
        if not msg.signals:
            raise DbcError(path, msg.line, f"message {msg.name} has no signals")
        _check_frame_format(db, msg)
        for sig in msg.signals:
            _check_signal(db, msg, sig, owner)
        cycle = db.attr(msg, "GenMsgCycleTime")
        if not isinstance(cycle, int) or cycle < 0:
            raise DbcError(path, msg.line, f"message {msg.name}: GenMsgCycleTime must be a non-negative integer")
        _check_e2e(db, msg)
        data_id = db.attr(msg, "GwE2eDataId")
        if data_id:
            # Only an unmodified relay (same layout) may share a data ID, see V2vBeaconTx/Rx.
            other = data_ids.get(data_id)
            if other and [(s.name, s.start_bit, s.length, s.big_endian, s.signed, s.factor, s.offset)
                          for s in other.signals] != [(s.name, s.start_bit, s.length, s.big_endian, s.signed,
                                                       s.factor, s.offset) for s in msg.signals]:
                raise DbcError(path, msg.line, f"message {msg.name} reuses E2E data ID {data_id} of "
                                               f"{other.name} with a different layout")
            data_ids[data_id] = msg
    return db


__all__ = ["load", "DbcError", "E2E_CRC", "E2E_COUNTER", "Fraction"]
