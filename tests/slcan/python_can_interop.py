#!/usr/bin/python3
"""greenwave's slcan: backend against python-can's slcan interface, over a pty pair.

python-can (can.Bus(interface="slcan"), Debian's python3-can with python3-serial) opens one pty,
greenwave's CLI the other, pty_relay.py joins them like a null-modem cable. Both ends are the PC
side of the Lawicel protocol (each sends C, S6, O and ignores the other's commands). Checked:
  1. python-can sends standard, extended and remote frames with DLC 0..8; greenwave-trace record
     --bus slcan:<pty> writes exactly those frames, in order;
  2. greenwave-trace replay --bus slcan:<pty> LOG sends the same frames; python-can receives
     exactly those, in order;
  3. greenwave opens with C, S6, O (S4 for ?bitrate=125000) and closes with C;
  4. the peer hanging up ends greenwave-trace record and monitor with exit 1 ("the bus was lost");
  5. greenwave-ecu --bus slcan:<pty> opens the port (C, S6, O), then stops on --host-timeout.
Usage: python_can_interop.py --trace greenwave-trace --ecu greenwave-ecu --src REPO --out DIR
"""

import argparse
import os
import subprocess
import sys
import time

import can

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pty_relay import Relay  # noqa: E402

PY, GW = 0, 1  # relay sides: python-can's pty, greenwave's pty


def frames():
    """(id, extended, rtr, dlc, data): every DLC, both ID kinds, edge IDs, remote frames."""
    out = []
    for dlc in range(9):
        out.append((0x100 + dlc, False, False, dlc, bytes((0x11 * (i + 1) + dlc) & 0xFF for i in range(dlc))))
        out.append((0x1ABCD000 + dlc, True, False, dlc, bytes((0xF0 - 7 * i) & 0xFF for i in range(dlc))))
    out += [(0x000, False, False, 1, b"\x00"), (0x7FF, False, False, 8, b"\xff" * 8),
            (0x00000000, True, False, 0, b""), (0x1FFFFFFF, True, False, 2, b"\xde\xad")]
    for dlc in (0, 3, 8):
        out.append((0x321, False, True, dlc, b""))
        out.append((0x18DAF110, True, True, dlc, b""))
    return out


def candump_frame(f):
    fid, ext, rtr, dlc, data = f
    s = ("%08X" if ext else "%03X") % fid + "#"
    if rtr:
        return s + "R" + ("%X" % dlc if dlc else "")
    return s + data.hex().upper()


def parse_candump(line):
    """'(ts) iface ID#DATA' -> (id, extended, rtr, dlc, data)."""
    frame = line.split()[2]
    ident, body = frame.split("#", 1)
    ext = len(ident) == 8
    if body.startswith("R"):
        return (int(ident, 16), ext, True, int(body[1:] or "0", 16), b"")
    data = bytes.fromhex(body)
    return (int(ident, 16), ext, False, len(data), data)


def from_message(m):
    return (m.arbitration_id, m.is_extended_id, m.is_remote_frame, m.dlc, b"" if m.is_remote_frame else bytes(m.data))


def fail(msg):
    print("FAIL " + msg)
    sys.exit(1)


def compare(what, want, got):
    if want == got:
        print("ok   %s: %d frames identical" % (what, len(want)))
        return
    for i, (w, g) in enumerate(zip(want, got)):
        if w != g:
            fail("%s: frame %d: expected %s, got %s" % (what, i, w, g))
    fail("%s: expected %d frames, got %d" % (what, len(want), len(got)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trace", required=True)
    ap.add_argument("--ecu", required=True)
    ap.add_argument("--src", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    want = frames()

    relay = Relay()
    bus = can.Bus(interface="slcan", channel=relay.paths[PY], bitrate=500000, sleep_after_open=0)
    try:
        # 1. python-can -> greenwave-trace record
        rec_log = os.path.join(a.out, "recorded.log")
        rec = subprocess.Popen([a.trace, "record", "--bus", "slcan:" + relay.paths[GW], "--count", str(len(want)),
                                "--seconds", "60", rec_log], stderr=subprocess.PIPE, text=True)
        if not relay.wait_for(GW, b"C\rS6\rO\r", 30):
            fail("greenwave-trace record did not open the port: it wrote %r" % relay.sent_by(GW))
        for fid, ext, rtr, dlc, data in want:
            bus.send(can.Message(arbitration_id=fid, is_extended_id=ext, is_remote_frame=rtr, dlc=dlc,
                                 data=None if rtr else data))
        _, err = rec.communicate(timeout=60)
        if rec.returncode != 0:
            fail("record exited %d: %s" % (rec.returncode, err))
        with open(rec_log) as f:
            got = [parse_candump(l) for l in f if l.strip()]
        compare("python-can -> greenwave-trace record", want, got)
        if not relay.sent_by(GW).endswith(b"C\r"):
            fail("record did not close with C: %r" % relay.sent_by(GW)[-16:])
        print("ok   record opened with C S6 O and closed with C")

        # 2. greenwave-trace replay -> python-can
        log = os.path.join(a.out, "replay.log")
        with open(log, "w") as f:
            for i, fr in enumerate(want):
                f.write("(1700000000.%06d) gw01 %s\n" % (i * 100, candump_frame(fr)))
        before = len(relay.sent_by(GW))
        rp = subprocess.Popen([a.trace, "replay", "--fast", "--bus", "slcan:" + relay.paths[GW] + "?bitrate=125000",
                               log], stderr=subprocess.PIPE, text=True)
        got = []
        deadline = time.monotonic() + 60
        while len(got) < len(want) and time.monotonic() < deadline:
            m = bus.recv(timeout=1)
            if m is not None:
                got.append(from_message(m))
        _, err = rp.communicate(timeout=60)
        if rp.returncode != 0:
            fail("replay exited %d: %s" % (rp.returncode, err))
        compare("greenwave-trace replay -> python-can", want, got)
        replay_bytes = relay.sent_by(GW)[before:]
        if not replay_bytes.startswith(b"C\rS4\rO\r") or not replay_bytes.endswith(b"C\r"):
            fail("replay's open/close sequence: %r ... %r" % (replay_bytes[:12], replay_bytes[-4:]))
        print("ok   replay opened with C S4 O (?bitrate=125000) and closed with C")

        # 5. greenwave-ecu opens slcan: and waits for its host
        before = len(relay.sent_by(GW))
        ecu = subprocess.run([a.ecu, "--scenario", os.path.join(a.src, "tests/bus_run/short.toml"), "--node", "1",
                              "--bus", "slcan:" + relay.paths[GW], "--clock", "lockstep", "--host-timeout", "1"],
                             capture_output=True, text=True, timeout=120)
        ecu_bytes = relay.sent_by(GW)[before:]
        if ecu.returncode != 3 or "host silent" not in ecu.stderr or ecu_bytes != b"C\rS6\rO\rC\r":
            fail("greenwave-ecu on slcan: exit %d, wrote %r: %s" % (ecu.returncode, ecu_bytes, ecu.stderr[-300:]))
        print("ok   greenwave-ecu opened slcan: (C S6 O), stopped on --host-timeout (exit 3), closed with C")
    finally:
        bus.shutdown()

    # 4. the peer hangs up while greenwave-trace records
    before = relay.sent_by(GW).count(b"O\r")
    rec = subprocess.Popen([a.trace, "record", "--bus", "slcan:" + relay.paths[GW], "--seconds", "60",
                            os.path.join(a.out, "lost.log")], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while relay.sent_by(GW).count(b"O\r") == before and time.monotonic() < deadline:
        time.sleep(0.02)
    relay.hang_up(GW)
    try:
        _, err = rec.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        rec.kill()
        fail("record kept running after the peer hung up")
    if rec.returncode != 1 or "then the bus was lost (closed)" not in err:
        fail("record after a hang-up: exit %d: %s" % (rec.returncode, err))
    print("ok   a hang-up ends record: exit 1, " + err.strip().splitlines()[-1])
    relay.stop()

    # 4b. the same for greenwave-trace monitor (a lost bus ends it, no busy loop on a dead port)
    relay = Relay()
    mon = subprocess.Popen([a.trace, "monitor", "--bus", "slcan:" + relay.paths[GW], "--seconds", "60"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if not relay.wait_for(GW, b"C\rS6\rO\r", 30):
        fail("monitor did not open the port: it wrote %r" % relay.sent_by(GW))
    relay.hang_up(GW)
    try:
        _, err = mon.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        mon.kill()
        fail("monitor kept running after the peer hung up")
    if mon.returncode != 1 or "the bus was lost (closed)" not in err:
        fail("monitor after a hang-up: exit %d: %s" % (mon.returncode, err))
    print("ok   a hang-up ends monitor: exit 1, " + err.strip().splitlines()[-1])
    relay.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
