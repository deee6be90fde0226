// libFuzzer target: the SLCAN line parser and port (hal/slcan). The first byte sets the chunk
// size the rest is fed in; the rest is what a peer sends. Checked, with no heap allocation
// inside the firmware code:
//   * LineParser: every line counted once under its kind or error; every frame line is a valid
//     classic frame whose formatted line parses back to the same frame;
//   * SlcanPort as a device: it answers with replies only (its output parses to nothing else),
//     each received frame is valid, and every frame line ends in exactly one of received,
//     filtered, dropped_closed or rx_overruns;
//   * SlcanPort as an initiator over the same bytes: writes nothing but its C, S6, O (it answers
//     no line), and ends Status::closed (the input runs out: the peer has closed).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>

#include "hal/can_status.hpp"
#include "hal/slcan/slcan_codec.hpp"
#include "hal/slcan/slcan_port.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using namespace gw::hal;

bool same(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.len == b.len && a.extended == b.extended && a.rtr == b.rtr && a.fd == b.fd &&
         std::memcmp(a.data, b.data, a.len) == 0;
}

struct Checker final : slcan::LineSink {
  std::uint32_t lines = 0, frames = 0, non_replies = 0;
  void on_line(const slcan::Line& l) override {
    ++lines;
    if (l.kind != slcan::LineKind::reply) ++non_replies;
    if (l.kind == slcan::LineKind::bad && l.error == slcan::LineError::none) gw::fuzz::fail("a bad line without an error");
    if (l.kind != slcan::LineKind::frame) return;
    ++frames;
    if (l.frame.fd || validate_frame(l.frame) != FrameError::none) gw::fuzz::fail("parsed an invalid frame");
    std::uint8_t out[slcan::kMaxLineBytes];
    const std::size_t n = slcan::format_frame(l.frame, out);
    if (n == 0) gw::fuzz::fail("a parsed frame cannot be formatted");
    const slcan::Line again = slcan::parse_line(out, n - 1);
    if (again.kind != slcan::LineKind::frame || !same(again.frame, l.frame))
      gw::fuzz::fail("format(parse(line)) does not parse to the same frame");
  }
};

// The peer's bytes in chunks, then "closed"; what the port writes kept in a fixed buffer.
class FuzzStream final : public ByteStream {
 public:
  FuzzStream(const std::uint8_t* data, std::size_t n, std::size_t chunk) : data_(data), n_(n), chunk_(chunk) {}
  long read(std::uint8_t* buf, std::size_t n, std::uint64_t) override {
    if (pos_ == n_) return -1;
    std::size_t k = n < chunk_ ? n : chunk_;
    if (k > n_ - pos_) k = n_ - pos_;
    std::memcpy(buf, data_ + pos_, k);
    pos_ += k;
    return static_cast<long>(k);
  }
  bool write(const std::uint8_t* buf, std::size_t n) override {
    if (n > sizeof out_ - out_len_) {
      overflow_ = true;
      return true;
    }
    std::memcpy(out_ + out_len_, buf, n);
    out_len_ += n;
    return true;
  }
  const std::uint8_t* out() const { return out_; }
  std::size_t out_len() const { return out_len_; }
  bool overflow() const { return overflow_; }

 private:
  const std::uint8_t* data_;
  std::size_t n_, chunk_, pos_ = 0;
  std::uint8_t out_[1 << 16] = {};
  std::size_t out_len_ = 0;
  bool overflow_ = false;
};

void drain_port(SlcanPort& p) {
  CanFrame f;
  for (int guard = 0; guard < 1 << 20; ++guard) {
    const Status s = p.receive(f, 0);
    if (s == Status::closed) return;
    if (s == Status::ok && (f.fd || validate_frame(f) != FrameError::none)) gw::fuzz::fail("received an invalid frame");
  }
  gw::fuzz::fail("receive() never reported the end of the input");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  const std::uint8_t* in = data + 1;
  const std::size_t n = size - 1;

  {
    gw::fuzz::FirmwareNoAlloc no_heap;
    slcan::LineParser parser;
    Checker c;
    for (std::size_t i = 0; i < n; i += chunk) parser.feed(in + i, chunk < n - i ? chunk : n - i, c);
    const slcan::LineCounts& k = parser.counts();
    if (k.lines != c.lines || k.frames != c.frames) gw::fuzz::fail("the counts differ from the lines delivered");
    if (k.frames + k.commands + k.replies + k.garbage + k.truncated + k.overlong + k.dlc_too_large +
            k.id_out_of_range + k.invalid_commands !=
        k.lines)
      gw::fuzz::fail("a line counted under no kind or error, or under two");
  }

  alignas(FuzzStream) static std::uint8_t raw[sizeof(FuzzStream)];  // 64 KiB: static, not on the stack
  {
    FuzzStream* s = new (raw) FuzzStream(in, n, chunk);
    {
      gw::fuzz::FirmwareNoAlloc no_heap;
      SlcanConfig cfg;
      cfg.role = SlcanRole::device;
      cfg.open_at_start = (data[0] & 0x80) != 0;
      SlcanPort dev(*s, cfg);
      if ((data[0] & 0x40) != 0) {
        const CanFilter half{0x400, 0x400};
        (void)dev.set_filters(&half, 1);
      }
      drain_port(dev);
      const SlcanStats st = dev.stats();
      const std::uint32_t frame_lines = st.frames_received + st.filtered + st.dropped_closed + st.rx_overruns;
      slcan::LineParser reparse;
      Checker out;
      reparse.feed(s->out(), s->out_len(), out);
      if (!s->overflow() && out.non_replies != 0) gw::fuzz::fail("a device wrote something other than a reply");
      slcan::LineParser count_in;
      Checker in_lines;
      count_in.feed(in, n, in_lines);
      if (frame_lines != in_lines.frames) gw::fuzz::fail("a frame line not accounted for exactly once");
      if (st.peer_closed != 1) gw::fuzz::fail("the end of the input was not counted as the peer closing");
    }
    s->~FuzzStream();
  }
  {
    FuzzStream* s = new (raw) FuzzStream(in, n, chunk);
    {
      gw::fuzz::FirmwareNoAlloc no_heap;
      SlcanPort host(*s, SlcanConfig{});
      if (host.open() != Status::ok) gw::fuzz::fail("the initiator could not open");
      drain_port(host);
      (void)host.close();
      const char want[] = "C\rS6\rO\r";
      if (s->out_len() != sizeof want - 1 || std::memcmp(s->out(), want, sizeof want - 1) != 0)
        gw::fuzz::fail("an initiator wrote something other than its open sequence");
    }
    s->~FuzzStream();
  }
  return 0;
}
