#!/usr/bin/python3
"""greenwave-trace on a real bus log: one short lockstep bus run (tests/bus_run/short.toml,
5 ECUs in process), then, on its full channel logs:
  - stats: every periodic message at its GenMsgCycleTime in bus time, nothing missing;
  - decode equals python3-canmatrix on every frame of a channel (all messages, every signal,
    VAL_ names), in text, CSV and JSON lines, from a file, stdin and .gz;
  - export --asc equals can-utils log2asc byte for byte; the export of all channel logs is one
    timeline (tshark reads the pcapng with each channel's interface; python-can the ASC);
  - the generated Wireshark dissector (tshark -X lua_script:... -V) equals decode on >= 1000 frames;
  - e2e finds exactly the faults planted in a copy (CRC, repeat, drop) and none in the original;
  - malformed lines are reported with their line numbers, the rest decodes the same.
Usage: trace_tools_test.py GREENWAVE GREENWAVE_TRACE LUA DBC SCENARIO WORKDIR
"""
import gzip
import json
import os
import re
import shutil
import subprocess
import sys
import time
import unittest
from decimal import Decimal

GREENWAVE, TRACE, LUA, DBC, SCENARIO, WORK = sys.argv[1:7]
del sys.argv[1:7]
RUN = os.path.join(WORK, "run")
LOG = os.path.join(RUN, "can", "gw02.log")  # a follower: every message kind, V2V relayed


def trace(*args, stdin=None, check_rc=None):
    p = subprocess.run([TRACE, *args], input=stdin, capture_output=True)
    if check_rc is not None and p.returncode != check_rc:
        raise AssertionError(f"greenwave-trace {' '.join(args)}: rc {p.returncode}\n{p.stderr.decode()[-2000:]}")
    return p


def setUpModule():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    p = subprocess.run([GREENWAVE, "run", "--scenario", SCENARIO, "--out", RUN, "--bus", "inproc", "--no-plots"],
                       capture_output=True)
    if p.returncode != 0:
        raise RuntimeError(f"bus run failed: {p.stderr.decode()[-2000:]}")


def candump_frames(path):
    rx = re.compile(r"^\((\d+)\.(\d{6})\) (\S+) ([0-9A-F]{3}|[0-9A-F]{8})#([0-9A-F]*)$")
    out = []
    with open(path) as f:
        for line in f:
            m = rx.match(line.strip())
            assert m, line
            out.append((int(m[1]) * 1000000 + int(m[2]), m[3], int(m[4], 16), bytes.fromhex(m[5])))
    return out


class BusLogTest(unittest.TestCase):
    def test_clock_is_simulated_and_stats_match_the_dbc(self):
        with open(os.path.join(RUN, "can", "clock.json")) as f:
            clock = json.load(f)
        self.assertEqual(clock["timestamps"], "simulated")
        self.assertAlmostEqual(clock["period_s"], 0.01)
        # The run phase: SpaT is sent on the run's tick numbers, which restart at release,
        # and EcuStatus every tick during the Hold ticks of planning.
        out = trace("stats", "--from", str(clock["release_offset_s"] + 0.001), LOG, check_rc=0).stdout.decode()
        rows = {}
        for line in out.splitlines():
            m = re.match(r"^\s+([0-9A-F]{3})\s+(\w+)\s+(\d+)\s+([\d.]+)\s+(\d+|event)\s+([\d.]+)\s+([\d.]+)\s+(\d+)\s+(\d+)"
                         r"\s+(\d+)\s+(\d+)", line)
            if m:
                rows[m[2]] = m
        # The host's and the ECU's periodic messages: mean period = cycle, jitter and max
        # deviation within a few in-tick microseconds (docs/trace_inspection.md), none missing.
        for name in ("VehicleState", "Radar", "SimSync", "SpeedCommand", "EcuTickDone", "SpatLight0", "EcuStatus"):
            self.assertIn(name, rows, out)
            r = rows[name]
            cycle = float(r[5])
            self.assertAlmostEqual(float(r[4]), cycle, delta=0.01, msg=out)
            self.assertLess(float(r[7]), 0.05, msg=out)  # max deviation < 50 µs
            self.assertEqual((r[8], r[9], r[10], r[11]), ("0", "0", "0", "0"), msg=out)  # missing, late, early, dup
        load = re.search(r"bus load ([\d.]+) % worst case, ([\d.]+) % exact", out)
        self.assertTrue(0 < float(load[2]) <= float(load[1]) < 100, out)

    def test_stats_counts_early_and_duplicate_frames(self):
        # Over the whole log: EcuStatus goes out every tick (10 ms) during the Hold ticks of
        # planning, the same bytes 10x its 100 ms cycle: early (re-sent), none a duplicate.
        out = trace("stats", LOG, check_rc=0).stdout.decode()
        row = re.search(r"^\s+500\s+EcuStatus\s+\d+\s+([\d.]+)\s+100\s+[\d.]+\s+[\d.]+\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)",
                        out, re.M)
        self.assertTrue(row, out)
        self.assertLess(float(row[1]), 90.0, out)
        with open(os.path.join(RUN, "can", "clock.json")) as f:
            hold = json.load(f)["hold_ticks"]
        self.assertGreaterEqual(int(row[4]), hold - 10, out)
        self.assertEqual(row[5], "0", out)
        speed = re.search(r"^\s+200\s+SpeedCommand\s.*?(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(-|\d+\.\d+)\s", out, re.M)
        self.assertTrue(speed, out)
        self.assertEqual(speed.group(4), "0", out)  # no duplicate
        # A SpeedCommand sent twice (the same line again, 1 µs later): one duplicate, at its time.
        with open(LOG) as f:
            lines = f.read().splitlines()
        sc = [i for i, l in enumerate(lines) if " 200#" in l][500]
        t = int(lines[sc][1:lines[sc].index(".")]) * 1000000 + int(lines[sc][lines[sc].index(".") + 1:lines[sc].index(")")]) + 1
        dup = "(%d.%06d)%s" % (t // 1000000, t % 1000000, lines[sc][lines[sc].index(")") + 1:])
        path = os.path.join(WORK, "dup.log")
        with open(path, "w") as f:
            f.write("\n".join(lines[:sc + 1] + [dup] + lines[sc + 1:]) + "\n")
        out = trace("stats", path, check_rc=0).stdout.decode()
        speed = re.search(r"^\s+200\s+SpeedCommand\s.*?(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(-|\d+\.\d+)\s+(-|\d+\.\d+)\s+"
                          r"(-|\d+\.\d+)\s+(-|\d+\.\d+)$", out, re.M)
        self.assertTrue(speed, out)
        self.assertEqual(speed.group(4), "1", out)
        self.assertEqual(speed.group(8), "%d.%06d" % (t // 1000000, t % 1000000), out)

    def test_export_of_every_channel_is_one_timeline(self):
        logs = sorted(os.path.join(RUN, "can", f) for f in os.listdir(os.path.join(RUN, "can")) if f.endswith(".log"))
        self.assertEqual(len(logs), 5)
        frames = {os.path.basename(l)[:-4]: len(candump_frames(l)) for l in logs}
        pcap = os.path.join(WORK, "all.pcap")
        trace("export", "--pcap", pcap, *logs, check_rc=0)
        p = subprocess.run(["tshark", "-r", pcap, "-T", "fields", "-e", "frame.interface_name", "-e", "frame.time_epoch"],
                           capture_output=True, env=dict(os.environ, HOME=WORK))
        self.assertEqual(p.returncode, 0, p.stderr.decode()[-2000:])
        rows = [l.split("\t") for l in p.stdout.decode().splitlines()]
        self.assertEqual(len(rows), sum(frames.values()))
        self.assertEqual({n: sum(1 for r in rows if r[0] == n) for n in frames}, frames)
        times = [Decimal(r[1]) for r in rows]
        self.assertTrue(all(a <= b for a, b in zip(times, times[1:])), "time runs back")
        # ASC: python-can reads the channels (0-based) and times in order.
        import can
        asc = os.path.join(WORK, "all.asc")
        trace("export", "--asc", asc, *logs, check_rc=0)
        msgs = list(can.ASCReader(asc, relative_timestamp=True))
        self.assertEqual(len(msgs), sum(frames.values()))
        self.assertTrue(all(a.timestamp <= b.timestamp for a, b in zip(msgs, msgs[1:])))
        with open(asc) as f:
            names = re.findall(r"^// CAN channel (\d+): (\S+)$", f.read(), re.M)
        self.assertEqual(sorted(n for _, n in names), sorted(frames))
        number = {n: int(k) - 1 for k, n in names}
        self.assertEqual({n: sum(1 for m in msgs if m.channel == number[n]) for n in frames}, frames)

    def test_decode_equals_canmatrix_on_every_frame(self):
        import canmatrix
        import canmatrix.formats
        db = canmatrix.formats.loadp_flat(DBC)
        frames = candump_frames(LOG)
        out = trace("decode", "--format", "jsonl", LOG, check_rc=0).stdout.decode().splitlines()
        self.assertEqual(len(out), len(frames))
        values = 0
        ids = set()
        for (ts, iface, fid, data), line in zip(frames, out):
            j = json.loads(line, parse_float=Decimal, parse_int=Decimal)
            self.assertEqual(int(j["id"], 16), fid)
            self.assertEqual(Decimal(j["t"]), Decimal(ts) / 1000000)
            ref = db.frame_by_id(canmatrix.ArbitrationId(fid))
            self.assertIsNotNone(ref, hex(fid))
            self.assertEqual(j["message"], ref.name)
            if ref.is_fd and len(data) < ref.size:  # a classic plan transfer on a CAN FD ISO-TP message
                data = bytes(data) + bytes(ref.size - len(data))
            dec = ref.decode(data)
            self.assertEqual(list(j["signals"]), list(dec), ref.name)
            for name, d in dec.items():
                self.assertEqual(Decimal(j["signals"][name]), Decimal(d.phys_value), f"{ref.name}.{name} {data.hex()}")
                if isinstance(d.named_value, str):
                    self.assertEqual(j["names"][name], d.named_value)
                values += 1
            ids.add(fid)
        self.assertGreaterEqual(len(ids), 10)  # every kind of message on the channel
        print(f"\ndecode = canmatrix: {len(frames)} frames, {len(ids)} messages, {values} signal values", file=sys.stderr)

    def test_text_csv_stdin_gz_agree(self):
        text = trace("decode", LOG, check_rc=0).stdout
        with open(LOG, "rb") as f:
            raw = f.read()
        self.assertEqual(trace("decode", "-", stdin=raw, check_rc=0).stdout, text)
        gz = os.path.join(WORK, "gw02.log.gz")
        with gzip.open(gz, "wb") as f:
            f.write(raw)
        self.assertEqual(trace("decode", gz, check_rc=0).stdout, text)
        csv = trace("decode", "--format", "csv", "--message", "VehicleState", "--signal", "Speed", "--signal", "Pos*",
                    LOG, check_rc=0).stdout.decode().splitlines()
        self.assertEqual(csv[0], "timestamp,channel,id,message,VehicleState.Speed,VehicleState.Position,data")
        speeds = [l for l in text.decode().splitlines() if " VehicleState " in l]
        self.assertEqual(len(csv) - 1, len(speeds))
        m = re.search(r"Speed=(\S+) m/s Accel=\S+ m/s2 Position=(\S+) m", speeds[-1])
        self.assertEqual(csv[-1].split(",")[4:6], [m[1], m[2]])
        # Value-table names in the text form, node and time filters.
        spat = trace("decode", "--message", "SpatLight*", "--signal", "Phase", LOG, check_rc=0).stdout.decode()
        self.assertRegex(spat.splitlines()[0], r" SpatLight0 Phase=\d \((Red|Green|Yellow|Dark)\)$")
        ecu = trace("decode", "--node", "ECU", "--from", "1.0", "--to", "1.5", LOG, check_rc=0).stdout.decode().splitlines()
        self.assertTrue(ecu)
        for l in ecu:
            t = float(l[1:l.index(")")])
            self.assertTrue(1.0 <= t <= 1.5, l)
            self.assertRegex(l, r" (SpeedCommand|V2vBeaconTx|EcuStatus|EcuTickDone|IsoTpPlan\w+) ")
        self.assertEqual(trace("decode", "--channel", "gw9*", LOG, check_rc=0).stdout, b"")

    def test_malformed_lines_are_numbered_and_skipped(self):
        with open(LOG) as f:
            lines = f.read().splitlines()
        bad = list(lines[:100])
        bad[9] = bad[9].replace("#", "#Z")          # line 10: bad hex
        bad[19] = bad[19] + "00"                    # line 20: too long for classic CAN
        bad[29] = "garbage"                         # line 30
        bad.append(lines[100][:12])                 # line 101: truncated last line, no '\n'
        path = os.path.join(WORK, "bad.log")
        with open(path, "w") as f:
            f.write("\n".join(bad))
        p = trace("decode", path, check_rc=1)
        err = p.stderr.decode()
        for n in (10, 20, 30, 101):
            self.assertIn(f"bad.log:{n}: ", err)
        self.assertIn("4 malformed line(s) skipped", err)
        good = os.path.join(WORK, "good.log")
        with open(good, "w") as f:
            f.write("\n".join(l for i, l in enumerate(lines[:100]) if i not in (9, 19, 29)) + "\n")
        self.assertEqual(p.stdout, trace("decode", good, check_rc=0).stdout)

    def test_export_asc_equals_log2asc(self):
        ours = trace("export", "--asc", "-", LOG, check_rc=0).stdout
        ref = subprocess.run(["log2asc", "-I", LOG, "gw02"], capture_output=True, check=True).stdout
        self.assertGreater(len(ours), 1000)
        # log2asc 2020.11 starts over (banner and time base) at every frame while the first
        # frame's seconds are 0 (it tests start_tv.tv_sec for 0), and lockstep logs start at
        # 0.000000: there, only the frame columns can be compared, line by line.
        ref_frames = [l[12:] for l in ref.splitlines() if not re.match(rb"^(date |base hex|no internal)", l)]
        our_frames = [l[12:] for l in ours.splitlines()[3:]]
        self.assertEqual(len(our_frames), len(ref_frames))
        bad = next((i for i, (a, b) in enumerate(zip(our_frames, ref_frames)) if a != b), None)
        self.assertIsNone(bad, bad is not None and (our_frames[bad], ref_frames[bad]))
        # On the same frames at capture-time timestamps (a foreign log), equal as a whole.
        shifted = os.path.join(WORK, "gw02_epoch.log")
        with open(shifted, "w") as f:
            for ts, iface, fid, data in candump_frames(LOG):
                t = ts + 1700000000123456
                f.write("(%d.%06d) %s %03X#%s\n" % (t // 1000000, t % 1000000, iface, fid, data.hex().upper()))
        ours = trace("export", "--asc", "-", shifted, check_rc=0).stdout
        ref = subprocess.run(["log2asc", "-I", shifted, "gw02"], capture_output=True, check=True).stdout
        self.assertEqual(len(ours), len(ref))
        self.assertTrue(ours == ref, "export --asc differs from log2asc on the epoch-shifted log")
        # And back: import gives the same frames and times.
        asc = os.path.join(WORK, "gw02.asc")
        with open(asc, "wb") as f:
            f.write(ours)
        back = trace("import", asc, "--prefix", "gw0", check_rc=0).stdout.decode().splitlines()
        with open(LOG) as f:
            orig = f.read().splitlines()
        t0 = candump_frames(LOG)[0][0]
        self.assertEqual(len(back), len(orig))
        for a, (ts, iface, fid, data) in zip(back, candump_frames(LOG)):
            rel = ts - t0
            want = "(%d.%06d) gw00 " % (rel // 1000000, rel % 1000000)
            self.assertTrue(a.startswith(want), (a, want))
        self.assertEqual([l.split(" ")[2] for l in back], [l.split(" ")[2] for l in orig])

    def test_wireshark_dissector_equals_decode(self):
        if shutil.which("tshark") is None:
            self.fail("tshark is not installed (tools/bootstrap installs it)")
        pcap = os.path.join(WORK, "gw02.pcap")
        trace("export", "--pcap", pcap, LOG, check_rc=0)
        n = 1500
        p = subprocess.run(["tshark", "-r", pcap, "-c", str(n), "-X", f"lua_script:{LUA}", "-V"], capture_output=True,
                           env=dict(os.environ, HOME=WORK))
        self.assertEqual(p.returncode, 0, p.stderr.decode()[-2000:])
        # Per frame: the dissector's "greenwave <Msg> (0x...)" subtree and its "Name [unit]: value" lines.
        ws = []
        for block in p.stdout.decode().split("\nFrame ")[0:]:
            m = re.search(r"^greenwave (\w+) \(0x[0-9A-F]+\)\n((?:    .*\n?)*)", block, re.M)
            if not m:
                continue
            sig = {}
            for l in m[2].splitlines():
                mm = re.match(r"^    (\w+)(?: \[[^\]]*\])?: (\S+)(?: \((\w+)\))?", l)
                if mm:
                    sig[mm[1]] = (mm[3], mm[2]) if mm[3] else mm[2]
            ws.append((m[1], sig))
        dec = [json.loads(l) for l in trace("decode", "--format", "jsonl", LOG, check_rc=0).stdout.decode().splitlines()[:n]]
        self.assertEqual(len(ws), n)
        compared = 0
        for (name, sig), d in zip(ws, dec):
            self.assertEqual(name, d["message"])
            self.assertEqual(list(sig), list(d["signals"]))
            for k, v in d["signals"].items():
                if isinstance(sig[k], tuple):  # value table: "Green (1)" in Wireshark's form
                    self.assertEqual(sig[k], (str(v), d["names"][k]))
                else:
                    self.assertAlmostEqual(float(sig[k]), float(v), delta=1e-9 * max(1.0, abs(float(v))))
                compared += 1
        print(f"\ntshark dissector = decode: {len(ws)} frames, {compared} values", file=sys.stderr)

    def test_e2e_finds_every_planted_fault(self):
        p = trace("e2e", LOG, check_rc=0)
        self.assertIn("no E2E fault", p.stdout.decode())
        with open(LOG) as f:
            lines = f.read().splitlines()
        vs = [i for i, l in enumerate(lines) if " 100#" in l]  # VehicleState frames (E2E protected)
        crc_i, rep_i, drop_i = vs[100], vs[200], vs[300]
        out = []
        for i, l in enumerate(lines):
            if i == drop_i:
                continue  # dropped: the next frame is OKSOMELOST (max delta counter 2)
            if i == crc_i:
                head, data = l.split("#")
                l = head + "#" + ("%02X" % (int(data[:2], 16) ^ 0x5A)) + data[2:]
            out.append(l)
            if i == rep_i:
                out.append(l)  # repeated
        path = os.path.join(WORK, "faulty.log")
        with open(path, "w") as f:
            f.write("\n".join(out) + "\n")
        p = trace("e2e", path, check_rc=1)
        txt = p.stdout.decode()
        ts = lambda i: lines[i][1:lines[i].index(")")]
        self.assertRegex(txt, re.escape(ts(crc_i)) + r" gw02 VehicleState +WRONGCRC")
        self.assertRegex(txt, re.escape(ts(rep_i)) + r" gw02 VehicleState +REPEATED")
        self.assertRegex(txt, re.escape(ts(vs[301])) + r" gw02 VehicleState +OKSOMELOST .*1 frame\(s\) lost")
        # The frame with the bad CRC is not usable, so the next one also finds one frame lost.
        self.assertRegex(txt, re.escape(ts(vs[101])) + r" gw02 VehicleState +OKSOMELOST .*1 frame\(s\) lost")
        self.assertIn("2 OKSOMELOST, 1 REPEATED, 1 WRONGCRC", txt)

    def test_isotp_reassembles_the_plan_tables(self):
        out = trace("isotp", LOG, check_rc=0).stdout.decode()
        # gw02 receives its predecessor's table (host -> ECU) and sends its own on (ECU -> host).
        self.assertRegex(out, r"gw02 IsoTpPlanRx HOST -> ECU .* complete\n +trajectory table v1, .* CRC-32 ok")
        self.assertRegex(out, r"gw02 IsoTpPlanTx ECU -> HOST .* complete\n +trajectory table v1, .* CRC-32 ok")
        self.assertIn("2 transfer(s) complete, 0 incomplete", out)
        # One consecutive frame lost: a sequence error, exit 1.
        with open(LOG) as f:
            lines = f.read().splitlines()
        cf = [i for i, l in enumerate(lines) if " 600#2" in l]
        path = os.path.join(WORK, "isotp_cut.log")
        with open(path, "w") as f:
            f.write("\n".join(l for i, l in enumerate(lines) if i != cf[40]) + "\n")
        out = trace("isotp", path, check_rc=1).stdout.decode()
        self.assertRegex(out, r"IsoTpPlanRx .* SEQUENCE ERROR")

    def test_plot_draws_every_channel(self):
        png = os.path.join(WORK, "speed.png")
        logs = sorted(os.path.join(RUN, "can", f) for f in os.listdir(os.path.join(RUN, "can")) if f.endswith(".log"))
        p = trace("plot", "--signal", "Speed", "--message", "VehicleState", "-o", png, *logs, check_rc=0)
        self.assertIn("plot: 1 signal(s)", p.stderr.decode())
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertEqual(trace("plot", "--signal", "Speed", "-o", os.path.join(WORK, "x.pdf"), LOG).returncode, 2)

    def test_monitor_under_tmux(self):
        if shutil.which("tmux") is None:
            self.fail("tmux is not installed (tools/bootstrap installs it)")
        ubus = os.path.join(WORK, "ubus")
        os.makedirs(ubus, exist_ok=True)
        env = dict(os.environ, GREENWAVE_UBUS_DIR=ubus)
        session = f"gwmon{os.getpid()}"
        subprocess.run(["tmux", "new-session", "-d", "-s", session, "-x", "200", "-y", "40",
                        f"GREENWAVE_UBUS_DIR={ubus} {TRACE} monitor --bus ubus:mon1 --refresh-ms 200 --seconds 30"],
                       check=True, env=env)
        try:
            time.sleep(1.0)
            # Replay 4 s of the run phase at its own pace (bus time = real time here).
            with open(os.path.join(RUN, "can", "clock.json")) as f:
                t0 = int(json.load(f)["release_offset_s"] * 1e6)
            part = os.path.join(WORK, "part.log")
            with open(LOG) as f, open(part, "w") as out:
                for line in f:
                    t = int(line[1:line.index(".")]) * 1000000 + int(line[line.index(".") + 1:line.index(")")])
                    if t0 <= t < t0 + 4000000:
                        out.write(line)
            replay = subprocess.Popen([TRACE, "replay", "--bus", "ubus:mon1", part], env=env, stderr=subprocess.PIPE)
            time.sleep(2.5)
            screen = subprocess.run(["tmux", "capture-pane", "-p", "-t", session], capture_output=True, check=True).stdout.decode()
            replay.wait(timeout=30)
        finally:
            subprocess.run(["tmux", "kill-session", "-t", session])
        self.assertIn("greenwave-trace monitor", screen)
        rows = {m[2]: m for m in re.finditer(r"^mon1 +([0-9A-F]{3}) +(\w+) +([\d.]+) +(\S+) +(.*)$", screen, re.M)}
        for name in ("VehicleState", "SpeedCommand", "SimSync"):
            self.assertIn(name, rows, screen)
            self.assertTrue(50 <= float(rows[name][3]) <= 150, screen)  # 100 Hz on a shared machine
        self.assertTrue(rows["VehicleState"][4].startswith("OK/0"), screen)
        self.assertRegex(rows["VehicleState"][5], r"Speed=[\d.]+ Accel=\S+ Position=\S+")
        self.assertRegex(rows["SpeedCommand"][5], r"Mode=(DpTracking|Cacc|Acc) ")


if __name__ == "__main__":
    unittest.main(verbosity=2)
