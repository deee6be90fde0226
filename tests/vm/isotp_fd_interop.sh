#!/bin/sh
# Runs inside the VM: ISO 15765-2:2016 over CAN FD between greenwave's firmware ISO-TP
# (greenwave-isotp --fd) and the Linux kernel's can-isotp in CAN FD mode, on a real vcan with
# MTU 72, both directions: SF, SF with the escape (SF_DL > 7 in a 64-byte frame), FF with the
# 12-bit and the 32-bit FF_DL, TX_DL 64 and 16, with and without BRS, and a full plan table
# (15 030 bytes, 2 501 points). can-utils 2020.11 isotpsend / isotprecv (link-layer option
# -L 72:<tx_dl>:<flags>) carry at most 5 000 bytes (isotpsend silently sends the first 5 000
# of a longer input; isotprecv prints nothing for a PDU of 5 000 or more), so beyond that the kernel's socket is driven directly
# (isotp_kernel_socket.py). Overflow both ways: a PDU beyond greenwave's 32 768-byte receive
# buffer, and one beyond this kernel's can-isotp buffer (Linux 6.1: 66 000 bytes).
# candump records every frame; the checker compares each transfer's frames with the
# ISO 15765-2:2016 layout (SF / SF escape / FF with its FF_DL, CF count and SN, CAN_DL, BRS)
# and the receiver's flow control, and prints the table of transfers.
#   isotp_fd_interop.sh GREENWAVE_ISOTP OUT_DIR
set -eu
here=$(dirname "$0")
. "$here/can_receivers.sh"
tool=$1; out=$2
ksock="/usr/bin/python3 $here/isotp_kernel_socket.py"
ip link add vcan0 type vcan
ip link set vcan0 mtu 72
ip link set vcan0 up
[ "$(cat /sys/class/net/vcan0/mtu)" = 72 ] || { echo "isotp fd interop: vcan0 has no CAN FD MTU" >&2; exit 1; }
rm -f "$out"/*.hex "$out/plan.txt" "$out/candump.log"
same() { [ "$(tr -s ' \n' ' ' < "$1" | sed 's/ $//')" = "$(tr -s ' \n' ' ' < "$2" | sed 's/ $//')" ]; }

before=$(can_receivers vcan0)
candump -L vcan0 > "$out/candump.log" &
cd_pid=$!
wait_for_receiver vcan0 "$before"

# Every receiver announces BS 8, so both senders wait for FCs within a transfer. The kernel's
# can-isotp sender enters "wait for FC" only in the handler of its own CF echo and drops an FC
# that arrives before (net/can/isotp.c); greenwave-isotp subscribes to its rx ID alone and starts
# before the kernel's sender binds, so on this vcan the sender's echo handler gets each CF
# before greenwave does, and greenwave's FC cannot overtake it (docs/canfd.md "can-isotp drops
# an FC that overtakes its echo").
# One transfer per line: sender receiver bytes TX_DL BRS expectation. Each uses its own ID pair
# (data on 0x700 + 2k, FC on 0x701 + 2k) so the checker can tell the transfers apart in one
# candump. Expectation: ok (the receiver prints the payload), ovfl-greenwave (beyond our
# receiver's 32 768-byte buffer: greenwave answers FC overflow, the kernel's send fails with
# EMSGSIZE), ovfl-kernel (beyond this kernel's can-isotp buffer: it answers FC overflow and
# greenwave-isotp fails with N_BUFFER_OVFLW).
k=0
while read -r from to n txdl brs expect; do
  case "$from" in ''|\#*) continue ;; esac
  d=$(printf '%X' $((0x700 + 2 * k))); f=$(printf '%X' $((0x701 + 2 * k)))
  name="t$k-$from-$to-$n"
  [ -f "$out/p$n.hex" ] || /usr/bin/python3 -c "import sys; n = int(sys.argv[1]); print(' '.join(f'{(i * 7 + 3) % 256:02X}' for i in range(n)))" "$n" > "$out/p$n.hex"
  before=$(can_receivers vcan0)
  case "$to" in
    greenwave) "$tool" recv --fd --bus socketcan:vcan0 --tx 0x$f --rx 0x$d --block-size 8 --stmin 3 --timeout 120 \
                 > "$out/$name.hex" 2> "$out/$name.err" & ;;
    isotprecv) isotprecv -L 72:64:0 -s $f -d $d -b 8 -m 3 vcan0 > "$out/$name.hex" 2> "$out/$name.err" & ;;
    kernel)    $ksock recv vcan0 $f $d 72:64:0 8 3 > "$out/$name.hex" 2> "$out/$name.err" & ;;
  esac
  pid=$!
  wait_for_receiver vcan0 "$before"
  flags=0; [ "$brs" = brs ] && flags=1
  rc=0
  case "$from" in
    greenwave) if [ "$brs" = brs ]; then b=""; else b="--no-brs"; fi
               "$tool" send --fd $b --tx-dl "$txdl" --bus socketcan:vcan0 --tx 0x$d --rx 0x$f < "$out/p$n.hex" \
                 2> "$out/$name.send.err" || rc=$? ;;
    isotpsend) isotpsend -L 72:$txdl:$flags -s $d -d $f vcan0 < "$out/p$n.hex" 2> "$out/$name.send.err" || rc=$? ;;
    kernel)    $ksock send vcan0 $d $f 72:$txdl:$flags < "$out/p$n.hex" 2> "$out/$name.send.err" || rc=$? ;;
  esac
  fail() { cat "$out/$name.send.err" "$out/$name.err" >&2; echo "isotp fd interop: $name: $*" >&2; exit 1; }
  case "$expect" in
    ok)
      [ "$rc" -eq 0 ] || fail "sender exited $rc"
      wait "$pid" || fail "receiver failed"
      same "$out/$name.hex" "$out/p$n.hex" || fail "$n bytes differ" ;;
    ovfl-greenwave)
      [ "$rc" -ne 0 ] && grep -q EMSGSIZE "$out/$name.send.err" || fail "the kernel's send did not fail with EMSGSIZE"
      wait "$pid" 2>/dev/null && fail "greenwave-isotp recv reported a PDU"
      grep -q "reception failed: N_BUFFER_OVFLW" "$out/$name.err" || fail "greenwave-isotp recv did not report N_BUFFER_OVFLW"
      echo "isotp fd interop: $from -> $to, $n bytes: refused ($(cat "$out/$name.send.err"))" ;;
    ovfl-kernel)
      [ "$rc" -ne 0 ] && grep -q N_BUFFER_OVFLW "$out/$name.send.err" || fail "greenwave-isotp send did not end with N_BUFFER_OVFLW"
      kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true
      echo "isotp fd interop: $from -> $to, $n bytes: refused ($(cat "$out/$name.send.err"))" ;;
  esac
  echo "$k $from $to $n $txdl $brs $expect" >> "$out/plan.txt"
  k=$((k + 1))
done <<'PLAN'
# sender   receiver   bytes  TX_DL  BRS    expectation
isotpsend  greenwave  7      64     brs    ok
isotpsend  greenwave  62     64     brs    ok
isotpsend  greenwave  63     64     nobrs  ok
isotpsend  greenwave  4000   64     brs    ok
isotpsend  greenwave  4000   16     nobrs  ok
isotpsend  greenwave  4096   64     brs    ok
isotpsend  greenwave  5000   64     brs    ok
kernel     greenwave  15030  64     brs    ok
kernel     greenwave  40000  64     brs    ovfl-greenwave
greenwave  isotprecv  7      64     brs    ok
greenwave  isotprecv  62     64     brs    ok
greenwave  isotprecv  63     64     nobrs  ok
greenwave  isotprecv  4000   64     brs    ok
greenwave  isotprecv  4000   16     nobrs  ok
greenwave  isotprecv  4096   64     brs    ok
greenwave  isotprecv  4999   64     brs    ok
greenwave  kernel     15030  64     brs    ok
greenwave  kernel     66001  64     brs    ovfl-kernel
PLAN
sleep 1  # candump writes its last lines
kill "$cd_pid"; wait "$cd_pid" 2>/dev/null || true

/usr/bin/python3 - "$out" <<'PY'
import sys
out = sys.argv[1]
frames = {}  # can id -> [(flags, bytes)]
for line in open(f"{out}/candump.log"):
    f = line.split()
    if len(f) < 3:
        continue
    ident, sep, rest = f[2].partition("##")
    if not sep:  # a classic frame: keep it, it must not appear in a CAN FD transfer
        ident, _, rest = f[2].partition("#")
        frames.setdefault(int(ident, 16), []).append((None, bytes.fromhex(rest)))
        continue
    frames.setdefault(int(ident, 16), []).append((int(rest[0], 16), bytes.fromhex(rest[1:])))

def fd_len(n):  # the CAN FD data length a PDU of n bytes is padded to (ISO 15765-2:2016 §10.4.2.2)
    return n if n <= 8 else next(L for L in (12, 16, 20, 24, 32, 48, 64) if L >= n)

fails = []
rows = []
for line in open(f"{out}/plan.txt"):
    k, snd, rcv, n, txdl, brs, expect = line.split()
    k, n, txdl = int(k), int(n), int(txdl)
    data, fc = frames.get(0x700 + 2 * k, []), frames.get(0x701 + 2 * k, [])
    where = f"transfer {k} ({snd} -> {rcv}, {n} bytes, TX_DL {txdl})"
    if any(fl is None for fl, _ in data + fc):
        fails.append(f"{where}: a classic frame in a CAN FD transfer")
        continue
    if any(bool(fl & 1) != (brs == "brs") for fl, _ in data):
        fails.append(f"{where}: BRS flag not as configured on every data frame")
    if n <= 7:
        want = 1
        ok = len(data) == 1 and data[0][1][0] == n and len(data[0][1]) <= 8
        layout = f"SF, SF_DL {n}, CAN_DL {len(data[0][1]) if data else '-'}"
    elif n <= txdl - 2:
        want = 1
        ok = len(data) == 1 and data[0][1][:2] == bytes([0, n]) and len(data[0][1]) == fd_len(n + 2)
        layout = f"SF escape 00 {n:02X}, CAN_DL {len(data[0][1]) if data else '-'}"
    else:
        esc = n > 4095
        ff_data = txdl - 6 if esc else txdl - 2
        cf_data = txdl - 1
        want = 1 + (n - ff_data + cf_data - 1) // cf_data
        ff = data[0][1] if data else b"\0\0"
        if esc:
            ok = ff[:2] == b"\x10\x00" and int.from_bytes(ff[2:6], "big") == n
        else:
            ok = ff[0] >> 4 == 1 and ((ff[0] & 0xF) << 8 | ff[1]) == n
        ok = ok and len(ff) == txdl
        ok = ok and all(len(d) == txdl for _, d in data[1:-1])
        ok = ok and all(d[0] == 0x20 | (i % 16) for i, (_, d) in enumerate(data[1:], start=1))
        layout = f"FF ({'32' if esc else '12'}-bit FF_DL) + {len(data) - 1} CF, CAN_DL {txdl}"
        if expect != "ok":  # the receiver's buffer is too small: FF, then its FC overflow (FS 2)
            want = 1
            ok = ok and len(fc) == 1 and fc[0][1][0] == 0x32
            layout = f"FF (32-bit FF_DL), {'greenwave' if expect == 'ovfl-greenwave' else 'the kernel'} answers FC overflow (32)"
    if expect == "ok":
        if not fc and n > txdl - 2:
            fails.append(f"{where}: no flow control")
        if any(d[0] >> 4 != 3 for _, d in fc):
            fails.append(f"{where}: a non-FC frame on the FC ID")
    if len(data) != want or not ok:
        fails.append(f"{where}: {len(data)} frames (expected {want}), layout check {'ok' if ok else 'FAILED'}: {layout}")
    rows.append((k, snd, rcv, n, txdl, brs, expect, layout, f"{len(data)} + {len(fc)} FC"))
print("| # | sender | receiver | bytes | TX_DL | BRS | result | frames on vcan0 (candump) | data + FC frames |")
print("|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print("| " + " | ".join(str(x) for x in r) + " |")
for f in fails:
    print("FAIL: " + f)
if fails:
    sys.exit(1)
print(f"isotp fd interop: {len(rows)} transfers as planned, every frame CAN FD (##) on vcan0")
PY
