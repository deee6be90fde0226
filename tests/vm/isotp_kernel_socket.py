#!/usr/bin/python3
"""The Linux kernel's can-isotp socket, driven directly (PF_CAN, SOCK_DGRAM, CAN_ISOTP), for PDUs
can-utils' isotpsend / isotprecv cannot carry (they buffer at most 5 000 bytes), with the same
I/O conventions: payload as space-separated hex on stdin (send) or stdout (recv).

  isotp_kernel_socket.py send IFACE TX_ID RX_ID MTU:TX_DL:TX_FLAGS < payload.hex
  isotp_kernel_socket.py recv IFACE TX_ID RX_ID MTU:TX_DL:TX_FLAGS [BS STMIN] > payload.hex

IDs in hex; MTU:TX_DL:TX_FLAGS as can-utils' -L (72:64:1 = CAN FD, TX_DL 64, BRS). send waits
until the kernel finished the transfer (CAN_ISOTP_WAIT_TX_DONE) so its errors reach us; an
OSError exits 1 with "isotp_kernel_socket: <op>: <errno name>: <message>".
Socket options and structures: include/uapi/linux/can/isotp.h."""
import errno
import socket
import struct
import sys

SOL_CAN_ISOTP = socket.SOL_CAN_BASE + socket.CAN_ISOTP  # 106
CAN_ISOTP_OPTS = 1       # struct can_isotp_options
CAN_ISOTP_RECV_FC = 2    # struct can_isotp_fc_options
CAN_ISOTP_LL_OPTS = 5    # struct can_isotp_ll_options
CAN_ISOTP_WAIT_TX_DONE = 0x400


def main():
    if len(sys.argv) < 6 or sys.argv[1] not in ("send", "recv"):
        sys.exit(__doc__)
    op, iface, tx, rx, ll = sys.argv[1:6]
    mtu, tx_dl, tx_flags = (int(x) for x in ll.split(":"))
    s = socket.socket(socket.PF_CAN, socket.SOCK_DGRAM, socket.CAN_ISOTP)
    try:
        # can_isotp_options: flags, frame_txtime, ext_address, txpad_content, rxpad_content, rx_ext_address
        s.setsockopt(SOL_CAN_ISOTP, CAN_ISOTP_OPTS,
                     struct.pack("=IIBBBB", CAN_ISOTP_WAIT_TX_DONE if op == "send" else 0, 0, 0, 0xCC, 0xCC, 0))
        s.setsockopt(SOL_CAN_ISOTP, CAN_ISOTP_LL_OPTS, struct.pack("=BBB", mtu, tx_dl, tx_flags))
        if op == "recv" and len(sys.argv) >= 8:
            s.setsockopt(SOL_CAN_ISOTP, CAN_ISOTP_RECV_FC, struct.pack("=BBB", int(sys.argv[6]), int(sys.argv[7]), 0))
        s.bind((iface, int(rx, 16), int(tx, 16)))
        if op == "send":
            data = bytes(int(t, 16) for t in sys.stdin.read().split())
            n = s.send(data)
            if n != len(data):
                sys.exit(f"isotp_kernel_socket: send: wrote {n} of {len(data)} bytes")
        else:
            pdu = s.recv(1 << 17)
            print(" ".join(f"{b:02X}" for b in pdu))
    except OSError as e:
        print(f"isotp_kernel_socket: {op}: {errno.errorcode.get(e.errno, e.errno)}: {e.strerror}", file=sys.stderr)
        return 1
    finally:
        s.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
