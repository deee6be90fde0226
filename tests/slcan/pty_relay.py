#!/usr/bin/python3
"""A null-modem cable between two pseudo-terminals, for the SLCAN interop tests.

Each side gets a pty of its own (os.openpty); the program under test opens the slave's path,
and this relay copies every byte written on one side to the other, through the masters. The
relay keeps its own descriptor of each slave open (and raw, so nothing is echoed or mapped
before the program under test sets its termios), so a master never sees a hang-up while a
program opens or closes its slave. It also keeps a copy of each side's bytes for the checks.

As a program (used inside the VM, where there is no socat):
  pty_relay.py PATHS_FILE     writes the two slave paths to PATHS_FILE, one per line, then
                              relays until SIGTERM or SIGINT.
"""

import os
import select
import signal
import sys
import threading
import time
import tty


class Relay:
    def __init__(self):
        self.masters, self.slaves, self.paths = [], [], []
        for _ in range(2):
            m, s = os.openpty()
            tty.setraw(s)
            self.masters.append(m)
            self.slaves.append(s)
            self.paths.append(os.ttyname(s))
        self.sent = [bytearray(), bytearray()]  # what side 0 / side 1 wrote
        self.lock = threading.Lock()
        self.wake_r, self.wake_w = os.pipe()
        self.to_hang, self.hung = set(), threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        open_sides = {0, 1}
        while open_sides:
            fds = [self.masters[i] for i in open_sides] + [self.wake_r]
            ready, _, _ = select.select(fds, [], [])
            if self.wake_r in ready:
                if b"x" in os.read(self.wake_r, 64):
                    return
                with self.lock:
                    for i in self.to_hang:
                        os.close(self.masters[i])
                        os.close(self.slaves[i])
                        self.masters[i] = self.slaves[i] = -1
                        open_sides.discard(i)
                    self.to_hang.clear()
                self.hung.set()
                continue
            for i in list(open_sides):
                if self.masters[i] not in ready:
                    continue
                try:
                    data = os.read(self.masters[i], 4096)
                except OSError:
                    data = b""
                if not data:
                    open_sides.discard(i)
                    continue
                with self.lock:
                    self.sent[i] += data
                try:
                    os.write(self.masters[1 - i], data)
                except OSError:
                    pass

    def sent_by(self, side):
        with self.lock:
            return bytes(self.sent[side])

    def wait_for(self, side, needle, timeout_s):
        """True once side has written `needle` (bytes) since start, within timeout_s."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if needle in self.sent_by(side):
                return True
            time.sleep(0.02)
        return False

    def hang_up(self, side):
        """Closes side's master (in the relay's thread): its program sees the peer gone."""
        self.hung.clear()
        with self.lock:
            self.to_hang.add(side)
        os.write(self.wake_w, b"h")
        self.hung.wait(5)

    def stop(self):
        os.write(self.wake_w, b"x")
        self.thread.join(5)
        for fd in self.masters + self.slaves + [self.wake_r, self.wake_w]:
            if fd >= 0:
                try:
                    os.close(fd)
                except OSError:
                    pass


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    relay = Relay()
    done = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: done.set())
    signal.signal(signal.SIGINT, lambda *_: done.set())
    tmp = sys.argv[1] + ".tmp"
    with open(tmp, "w") as f:
        f.write(relay.paths[0] + "\n" + relay.paths[1] + "\n")
    os.rename(tmp, sys.argv[1])
    while not done.wait(0.5):
        pass
    relay.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
