#include "sim_host/trace/pcap_writer.hpp"

#include <cerrno>
#include <cstring>

namespace gw::sim::trace {
namespace {

void put_le32(std::FILE* f, std::uint32_t v) {
  const std::uint8_t b[4] = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
                             static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24)};
  std::fwrite(b, 1, 4, f);
}
void put_le16(std::FILE* f, std::uint16_t v) {
  const std::uint8_t b[2] = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8)};
  std::fwrite(b, 1, 2, f);
}

}  // namespace

std::vector<std::uint8_t> socketcan_packet(const hal::CanFrame& f) {
  std::vector<std::uint8_t> p(f.fd ? 72 : 16, 0);
  const std::uint32_t id = f.id | (f.extended ? 0x80000000U : 0U) | (f.rtr ? 0x40000000U : 0U);
  p[0] = static_cast<std::uint8_t>(id >> 24);  // big-endian, as the linktype page requires
  p[1] = static_cast<std::uint8_t>(id >> 16);
  p[2] = static_cast<std::uint8_t>(id >> 8);
  p[3] = static_cast<std::uint8_t>(id);
  p[4] = f.len;
  p[5] = f.fd ? static_cast<std::uint8_t>(f.fd_flags | 0x04) : 0;
  if (!f.rtr) std::memcpy(p.data() + 8, f.data, f.len);
  return p;
}

PcapWriter::PcapWriter(const std::string& path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    error_ = "pcap: cannot open " + path + ": " + std::strerror(errno);
    return;
  }
  put_le32(file_, 0xA1B2C3D4);  // magic, microsecond timestamps, written little-endian
  put_le16(file_, 2);
  put_le16(file_, 4);
  put_le32(file_, 0);   // thiszone
  put_le32(file_, 0);   // sigfigs
  put_le32(file_, 72);  // snaplen: CANFD_MTU
  put_le32(file_, kLinktypeCanSocketcan);
}

PcapWriter::~PcapWriter() { close(); }

bool PcapWriter::write(std::uint64_t timestamp_us, const hal::CanFrame& f) {
  if (file_ == nullptr) return false;
  const std::vector<std::uint8_t> p = socketcan_packet(f);
  put_le32(file_, static_cast<std::uint32_t>(timestamp_us / 1'000'000ULL));
  put_le32(file_, static_cast<std::uint32_t>(timestamp_us % 1'000'000ULL));
  put_le32(file_, static_cast<std::uint32_t>(p.size()));
  put_le32(file_, static_cast<std::uint32_t>(p.size()));
  return std::fwrite(p.data(), 1, p.size(), file_) == p.size();
}

bool PcapWriter::close() {
  if (file_ == nullptr) return true;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  return ok;
}

}  // namespace gw::sim::trace
