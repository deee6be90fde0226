#include "sim_host/trace/pcapng_writer.hpp"

#include <cerrno>
#include <cstring>

#include "sim_host/trace/pcap_writer.hpp"

namespace gw::sim::trace {

namespace {

// Block types and option codes (draft-ietf-opsawg-pcapng §4.1, §4.2, §4.3).
constexpr std::uint32_t kSectionHeader = 0x0A0D0D0A;
constexpr std::uint32_t kInterfaceDescription = 0x00000001;
constexpr std::uint32_t kEnhancedPacket = 0x00000006;
constexpr std::uint32_t kByteOrderMagic = 0x1A2B3C4D;
constexpr std::uint16_t kOptEnd = 0, kShbUserAppl = 4, kIfName = 2;
constexpr std::uint32_t kSnapLen = 72;  // CANFD_MTU, as the classic pcap's snaplen
constexpr char kUserAppl[] = "greenwave-trace";

std::uint32_t padded(std::size_t n) { return static_cast<std::uint32_t>((n + 3) & ~std::size_t{3}); }

}  // namespace

void PcapngWriter::put(const void* p, std::size_t n) {
  if (file_ != nullptr && std::fwrite(p, 1, n, file_) != n) failed_ = true;
}
void PcapngWriter::put32(std::uint32_t v) {
  const std::uint8_t b[4] = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
                             static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24)};
  put(b, 4);
}
void PcapngWriter::put16(std::uint16_t v) {
  const std::uint8_t b[2] = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8)};
  put(b, 2);
}

PcapngWriter::PcapngWriter(const std::string& path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    error_ = "pcapng: cannot open " + path + ": " + std::strerror(errno);
    return;
  }
  static const std::uint8_t zeros[4] = {};
  const std::size_t appl = sizeof kUserAppl - 1;
  const std::uint32_t total = 28 + 4 + padded(appl) + 4;  // fixed part, shb_userappl, opt_endofopt
  put32(kSectionHeader);
  put32(total);
  put32(kByteOrderMagic);
  put16(1);  // version 1.0
  put16(0);
  put32(0xFFFFFFFFU);  // section length -1: not given
  put32(0xFFFFFFFFU);
  put16(kShbUserAppl);
  put16(static_cast<std::uint16_t>(appl));
  put(kUserAppl, appl);
  put(zeros, padded(appl) - appl);
  put16(kOptEnd);
  put16(0);
  put32(total);
}

PcapngWriter::~PcapngWriter() { close(); }

std::uint32_t PcapngWriter::interface_of(std::string_view channel) {
  if (last_ < interfaces_.size() && interfaces_[last_] == channel) return last_;
  for (std::uint32_t i = 0; i < interfaces_.size(); ++i)
    if (interfaces_[i] == channel) return last_ = i;
  static const std::uint8_t zeros[4] = {};
  const std::uint32_t total = 20 + 4 + padded(channel.size()) + 4;  // fixed part, if_name, opt_endofopt
  put32(kInterfaceDescription);
  put32(total);
  put16(static_cast<std::uint16_t>(kLinktypeCanSocketcan));
  put16(0);
  put32(kSnapLen);
  put16(kIfName);
  put16(static_cast<std::uint16_t>(channel.size()));
  put(channel.data(), channel.size());
  put(zeros, padded(channel.size()) - channel.size());
  put16(kOptEnd);
  put16(0);
  put32(total);
  interfaces_.emplace_back(channel);
  return last_ = static_cast<std::uint32_t>(interfaces_.size() - 1);
}

bool PcapngWriter::write(std::uint64_t timestamp_us, std::string_view channel, const hal::CanFrame& f) {
  if (file_ == nullptr) return false;
  const std::uint32_t ifc = interface_of(channel);
  const std::vector<std::uint8_t> p = socketcan_packet(f);  // 16 or 72 bytes: already 32-bit aligned
  const auto len = static_cast<std::uint32_t>(p.size());
  // The whole block in one buffer, one fwrite: a capture has millions of them.
  std::uint8_t block[32 + 72];
  std::size_t n = 0;
  auto le32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) block[n++] = static_cast<std::uint8_t>(v >> (8 * i));
  };
  le32(kEnhancedPacket);
  le32(32 + len);
  le32(ifc);
  le32(static_cast<std::uint32_t>(timestamp_us >> 32));  // units of if_tsresol: µs, the default
  le32(static_cast<std::uint32_t>(timestamp_us));
  le32(len);
  le32(len);
  std::memcpy(block + n, p.data(), p.size());
  n += p.size();
  le32(32 + len);
  put(block, n);
  return !failed_;
}

bool PcapngWriter::close() {
  if (file_ == nullptr) return !failed_;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  return closed && !failed_;
}

}  // namespace gw::sim::trace
