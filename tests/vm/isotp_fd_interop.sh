#!/bin/sh
# Runs inside the VM: ISO 15765-2:2016 over CAN FD between greenwave's firmware ISO-TP
# (greenwave-isotp --fd) and the Linux kernel's can-isotp in CAN FD mode, on a real vcan with
# MTU 72, both directions. can-utils isotpsend / isotprecv with their link-layer option
# (-L 72:<tx_dl>:<flags>) carry up to 5 000 bytes; above that the kernel's socket is driven
# directly (isotp_kernel_socket.py), up to the 8 200 bytes this kernel's can-isotp buffers
# (Linux 6.1, MAX_MSG_LENGTH). A full plan table (15 030 bytes, 2 501 points) is beyond that:
# the kernel must refuse it both ways (EMSGSIZE on send, FC overflow on receive), and it goes
# greenwave to greenwave over the same vcan instead. candump records every frame; the checker
# compares each transfer's frames with the ISO 15765-2:2016 layout (SF / SF escape / FF with the
# 12- or 32-bit FF_DL, CF count, CAN_DL, BRS) and the receiver's flow control.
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
payload() { i=0; while [ $i -lt "$1" ]; do printf '%02X ' $(( (i * 7 + 3) % 256 )); i=$((i + 1)); done; echo; }
same() { [ "$(tr -s ' \n' ' ' < "$1" | sed 's/ $//')" = "$(tr -s ' \n' ' ' < "$2" | sed 's/ $//')" ]; }

before=$(can_receivers vcan0)
candump -L vcan0 > "$out/candump.log" &
cd_pid=$!
wait_for_receiver vcan0 "$before"

# One transfer per line: sender receiver bytes TX_DL BRS. Each uses its own ID pair (data on
# 0x700 + 2k, FC on 0x701 + 2k) so the checker can tell the transfers apart in one candump.
k=0
while read -r from to n txdl brs; do
  case "$from" in ''|\#*) continue ;; esac
  d=$(printf '%X' $((0x700 + 2 * k))); f=$(printf '%X' $((0x701 + 2 * k)))
  name="t$k-$from-$to-$n"
  [ -f "$out/p$n.hex" ] || payload "$n" > "$out/p$n.hex"
  before=$(can_receivers vcan0)
  case "$to" in
    greenwave) "$tool" recv --fd --bus socketcan:vcan0 --tx 0x$f --rx 0x$d --block-size 8 --stmin 3 \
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
  kernel_side=yes; [ "$from" = greenwave ] && [ "$to" = greenwave ] && kernel_side=no
  if [ "$n" -gt 8200 ] && [ "$kernel_side" = yes ]; then
    # Beyond this kernel's can-isotp buffer: the refusal must be the documented one.
    [ "$rc" -ne 0 ] || { echo "isotp fd interop: $name: $n bytes were not refused" >&2; exit 1; }
    if [ "$from" = kernel ]; then
      grep -q EMSGSIZE "$out/$name.send.err" || { cat "$out/$name.send.err" >&2; echo "isotp fd interop: $name: no EMSGSIZE" >&2; exit 1; }
      kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true
    else
      grep -q N_BUFFER_OVFLW "$out/$name.send.err" || { cat "$out/$name.send.err" >&2; echo "isotp fd interop: $name: no FC overflow" >&2; exit 1; }
      kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true
    fi
    echo "isotp fd interop: $from -> $to, $n bytes: refused ($(tr '\n' ' ' < "$out/$name.send.err"))"
  else
    [ "$rc" -eq 0 ] || { cat "$out/$name.send.err" >&2; echo "isotp fd interop: $name: sender exited $rc" >&2; exit 1; }
    wait "$pid" || { cat "$out/$name.err" >&2; echo "isotp fd interop: $name: receiver failed" >&2; exit 1; }
    same "$out/$name.hex" "$out/p$n.hex" || { echo "isotp fd interop: $name: $from -> $to, $n bytes differ" >&2; exit 1; }
  fi
  echo "$k $from $to $n $txdl $brs $rc" >> "$out/plan.txt"
  k=$((k + 1))
done <<'PLAN'
# sender   receiver   bytes  TX_DL  BRS
isotpsend  greenwave  7      64     brs
isotpsend  greenwave  62     64     brs
isotpsend  greenwave  63     64     nobrs
isotpsend  greenwave  4000   64     brs
isotpsend  greenwave  4000   16     nobrs
isotpsend  greenwave  4096   64     brs
isotpsend  greenwave  5000   64     brs
kernel     greenwave  8200   64     brs
kernel     greenwave  15030  64     brs
greenwave  isotprecv  7      64     brs
greenwave  isotprecv  62     64     brs
greenwave  isotprecv  63     64     nobrs
greenwave  isotprecv  4000   64     brs
greenwave  isotprecv  4000   16     nobrs
greenwave  isotprecv  4096   64     brs
greenwave  isotprecv  5000   64     brs
greenwave  kernel     8200   64     brs
greenwave  kernel     15030  64     brs
greenwave  greenwave  15030  64     brs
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
    k, snd, rcv, n, txdl, brs, rc = line.split()
    k, n, txdl, rc = int(k), int(n), int(txdl), int(rc)
    data, fc = frames.get(0x700 + 2 * k, []), frames.get(0x701 + 2 * k, [])
    where = f"transfer {k} ({snd} -> {rcv}, {n} bytes, TX_DL {txdl})"
    if any(fl is None for fl, _ in data + fc):
        fails.append(f"{where}: a classic frame in a CAN FD transfer")
        continue
    if any(bool(fl & 1) != (brs == "brs") for fl, _ in data):
        fails.append(f"{where}: BRS flag not as configured on every data frame")
    refused = rc != 0
    if refused and snd == "kernel":
        if data:
            fails.append(f"{where}: the kernel refused the PDU but sent {len(data)} frame(s)")
        rows.append((k, snd, rcv, n, txdl, brs, "refused by the kernel (EMSGSIZE), no frame", "-"))
        continue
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
        ff = data[0][1] if data else b""
        if esc:
            ok = ff[:2] == b"\x10\x00" and int.from_bytes(ff[2:6], "big") == n
        else:
            ok = ff[0] >> 4 == 1 and ((ff[0] & 0xF) << 8 | ff[1]) == n
        ok = ok and len(ff) == txdl
        ok = ok and all(len(d) == txdl for _, d in data[1:-1])
        ok = ok and all(d[0] == 0x20 | (i % 16) for i, (_, d) in enumerate(data[1:], start=1))
        layout = f"FF ({'32' if esc else '12'}-bit FF_DL) + {len(data) - 1} CF, CAN_DL {txdl}"
        if refused:  # greenwave -> kernel beyond its buffer: FF, then the kernel's FC overflow
            want = 1
            ok = ok and len(fc) == 1 and fc[0][1][0] == 0x32
            layout = "FF (32-bit FF_DL), kernel answers FC overflow (32)"
    if not refused:
        if not fc and n > txdl - 2:
            fails.append(f"{where}: no flow control")
        if any(d[0] >> 4 != 3 for _, d in fc):
            fails.append(f"{where}: a non-FC frame on the FC ID")
    if len(data) != want or not ok:
        fails.append(f"{where}: {len(data)} frames (expected {want}), layout check {'ok' if ok else 'FAILED'}: {layout}")
    rows.append((k, snd, rcv, n, txdl, brs, layout, f"{len(data)} + {len(fc)} FC"))
print("| # | sender | receiver | bytes | TX_DL | BRS | frames on vcan0 (candump) | data + FC frames |")
print("|---|---|---|---|---|---|---|---|")
for r in rows:
    print("| " + " | ".join(str(x) for x in r) + " |")
for f in fails:
    print("FAIL: " + f)
if fails:
    sys.exit(1)
print(f"isotp fd interop: {len(rows)} transfers as planned, every frame CAN FD (##) on vcan0")
PY
