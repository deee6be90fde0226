#!/usr/bin/python3
"""greenwave-trace replay / record / export --pcap carry CAN FD frames: a candump log with
64-byte and shorter CAN FD frames (BRS, ESI, both, neither), classic and extended frames is
replayed onto a ubus channel while `record` listens on it; the recording equals the input
frame for frame, and the pcap export of it reads back in tshark as CAN FD with the same bytes.

Usage: fd_record_replay_test.py GREENWAVE_TRACE WORKDIR
"""

import os
import shutil
import subprocess
import sys
import time
import unittest

TRACE, WORK = sys.argv[1:3]
del sys.argv[1:3]

FRAMES = [
    "602##1" + "".join(f"{(7 * i + 3) & 0xFF:02X}" for i in range(64)),  # 64 bytes, BRS
    "602##0" + "10" * 12,                                                 # 12 bytes, no flags
    "603##3" + "300000CCCCCCCCCC",                                          # 8 bytes, BRS + ESI
    "600##2" + "00" * 48,                                                 # 48 bytes, ESI
    "100#0011223344556677",                                               # classic
    "1ABCDEF0#DEADBEEF",                                                  # extended classic
    "1ABCDEF1##1" + "5A" * 20,                                            # extended CAN FD
]


def normalised(frame):
    """The frame with CANFD_FDF (0x04) cleared from a CAN FD flags digit: the writer sets it,
    as candump of can-utils ≥ 2023 does, the reader accepts it either way."""
    if "##" not in frame:
        return frame
    head, rest = frame.split("##")
    return f"{head}##{int(rest[0], 16) & ~4:X}{rest[1:]}"


def frames_of(log):
    with open(log) as f:
        return [normalised(line.split()[2]) for line in f if line.strip()]


class FdRecordReplay(unittest.TestCase):
    def test_fd_frames_survive_replay_record_and_pcap(self):
        shutil.rmtree(WORK, ignore_errors=True)
        os.makedirs(os.path.join(WORK, "ubus"))
        env = dict(os.environ, GREENWAVE_UBUS_DIR=os.path.join(WORK, "ubus"))
        src = os.path.join(WORK, "in.log")
        with open(src, "w") as f:
            for i, fr in enumerate(FRAMES):
                f.write(f"(1700000000.{i * 1000:06d}) fd0 {fr}\n")
        rec_log = os.path.join(WORK, "rec.log")
        rec = subprocess.Popen([TRACE, "record", "--bus", "ubus:fd0", "--count", str(len(FRAMES)), "--seconds", "30",
                                rec_log], env=env, stderr=subprocess.PIPE)
        time.sleep(1.0)  # the recorder joins the channel first
        rp = subprocess.run([TRACE, "replay", "--bus", "ubus:fd0", src], env=env, capture_output=True, text=True)
        self.assertEqual(rp.returncode, 0, rp.stderr)
        self.assertIn(f"replayed {len(FRAMES)} frame(s)", rp.stderr)
        _, err = rec.communicate(timeout=40)
        self.assertEqual(rec.returncode, 0, err)
        self.assertEqual(frames_of(rec_log), FRAMES)
        with open(rec_log) as f:
            self.assertIn(" 602##5", f.read())  # BRS with FDF, as the kernel and candump report it
        pcap = os.path.join(WORK, "rec.pcap")
        ex = subprocess.run([TRACE, "export", "--pcap", pcap, rec_log], capture_output=True, text=True)
        self.assertEqual(ex.returncode, 0, ex.stderr)
        if shutil.which("tshark") is None:
            self.fail("tshark is not installed (tools/bootstrap installs it)")
        ts = subprocess.run(["tshark", "-r", pcap, "-T", "fields", "-e", "can.id", "-e", "canfd.flags.brs",
                             "-e", "canfd.flags.esi", "-e", "data.data"], capture_output=True, text=True)
        self.assertEqual(ts.returncode, 0, ts.stderr)
        rows = [line.split("\t") for line in ts.stdout.splitlines()]
        self.assertEqual(len(rows), len(FRAMES), ts.stdout)
        first = rows[0]
        self.assertEqual(int(first[0], 0), 0x602, first)
        self.assertIn(first[1], ("1", "True"), first)  # BRS
        self.assertEqual(first[3].replace(":", "").upper(), FRAMES[0][6:], first)


if __name__ == "__main__":
    unittest.main(verbosity=2)
