// Writes the binary seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/seed-*):
// every DBC message as a valid frame, E2E and ISO-TP transfers, real trajectory tables.
// Run once by hand when a format changes (tests/fuzz/README.md); the output is committed.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;

void put(const std::filesystem::path& dir, const std::string& name, const Bytes& b) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / ("seed-" + name), std::ios::binary).write(reinterpret_cast<const char*>(b.data()),
                                                                static_cast<std::streamsize>(b.size()));
}
void u32(Bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// Frame-decoder record (fuzz_frame_decoder.cpp): flags, id, len, dt, data.
void decoder_record(Bytes& b, std::size_t index, std::uint8_t counter, std::uint8_t dt) {
  const auto& m = gw::dbc::kMessages[index];
  b.push_back(0x10U | (m.has_e2e ? 0x20U : 0U));
  u32(b, static_cast<std::uint32_t>(index));
  b.push_back(m.dlc);
  b.push_back(dt);
  for (std::uint8_t i = 0; i < m.dlc; ++i) b.push_back(i == 1 ? counter : 0);
}

// ISO-TP record (fuzz_isotp_receiver.cpp): ctl, dt (10 µs), 8 data bytes.
void isotp_record(Bytes& b, std::uint8_t len, std::uint16_t dt, std::initializer_list<std::uint8_t> d) {
  b.push_back(len);
  b.push_back(static_cast<std::uint8_t>(dt));
  b.push_back(static_cast<std::uint8_t>(dt >> 8));
  std::size_t n = 0;
  for (auto x : d) b.push_back(x), ++n;
  for (; n < 8; ++n) b.push_back(0xCC);
}
void isotp_transfer(Bytes& b, std::uint32_t total) {
  if (total <= 4095) {
    isotp_record(b, 8, 10, {static_cast<std::uint8_t>(0x10 | (total >> 8)), static_cast<std::uint8_t>(total), 1, 2, 3, 4, 5, 6});
  } else {
    isotp_record(b, 8, 10, {0x10, 0x00, static_cast<std::uint8_t>(total >> 24), static_cast<std::uint8_t>(total >> 16),
                            static_cast<std::uint8_t>(total >> 8), static_cast<std::uint8_t>(total), 1, 2});
  }
  std::uint32_t got = total <= 4095 ? 6 : 2;
  std::uint8_t sn = 1;
  while (got < total) {
    const std::uint32_t k = total - got < 7 ? total - got : 7;
    isotp_record(b, static_cast<std::uint8_t>(1 + k), 200, {static_cast<std::uint8_t>(0x20 | sn), 9, 9, 9, 9, 9, 9, 9});
    got += k;
    sn = static_cast<std::uint8_t>((sn + 1) & 0xF);
  }
  isotp_record(b, 0x10, 10, {});  // release
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus root>\n", argv[0]);
    return 2;
  }
  const std::filesystem::path root(argv[1]);
  using gw::dbc::kMessageCount;
  using gw::dbc::kMessages;

  // Frame decoder: each message alone (for both nodes), then a 3-cycle sequence of all.
  for (std::size_t i = 0; i < kMessageCount; ++i)
    for (std::uint8_t node : {0, 1}) {
      Bytes b{node};
      decoder_record(b, i, 0, 1);
      decoder_record(b, i, 1, 10);
      put(root / "frame_decoder", std::string(kMessages[i].name) + (node ? "-ecu" : "-host"), b);
    }
  for (std::uint8_t node : {0, 1}) {
    Bytes b{node};
    for (std::uint8_t c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < kMessageCount; ++i) decoder_record(b, i, c, i == 0 ? 10 : 0);
    put(root / "frame_decoder", std::string("all-cycles") + (node ? "-ecu" : "-host"), b);
  }

  // E2E: a clean sequence through the wrap, frames lost, a repetition, a timeout.
  {
    Bytes b{0x00, 0x11, 2, 5};
    for (int c = 0; c < 20; ++c) b.insert(b.end(), {0, static_cast<std::uint8_t>(c % 15), 10, 8, 1, 2, 3, 4, 5, 6});
    put(root / "e2e_receiver", "clean-wrap", b);
    Bytes l{0x00, 0x11, 2, 5};
    for (int c : {0, 1, 3, 3, 9, 10, 14, 0}) l.insert(l.end(), {0, static_cast<std::uint8_t>(c), 10, 8, 0, 0, 0, 0, 0, 0});
    l.insert(l.end(), {3, 0, 200, 0, 0, 0, 0, 0, 0, 0});
    l.insert(l.end(), {0, 1, 10, 8, 0, 0, 0, 0, 0, 0});
    l.insert(l.end(), {1, 2, 10, 8, 0, 0, 0, 0, 0, 0});
    put(root / "e2e_receiver", "lost-repeated-timeout", l);
  }

  // ISO-TP: a single frame, a 100-byte and a 4095-byte transfer, a 32-bit FF_DL transfer.
  {
    Bytes sf;
    isotp_record(sf, 4, 10, {0x03, 0xAA, 0xBB, 0xCC});
    isotp_record(sf, 0x10, 10, {});
    put(root / "isotp_receiver", "single", sf);
    for (std::uint32_t total : {100U, 4095U, 5000U}) {
      Bytes b;
      isotp_transfer(b, total);
      put(root / "isotp_receiver", "transfer-" + std::to_string(total), b);
    }
  }

  // Trajectory tables: a short and a full-length real-looking profile, as is and CRC-fixed.
  for (int points : {2, 50, gw::fw::kMaxTablePoints}) {
    std::vector<double> v(static_cast<std::size_t>(points)), t(v.size()), a(v.size());
    double tt = 0.0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      v[k] = 8.0 + 4.0 * std::sin(0.01 * static_cast<double>(k));
      a[k] = 0.04 * std::cos(0.01 * static_cast<double>(k));
      t[k] = tt;
      tt += 1.0 / v[k];
    }
    gw::fw::TrajectoryTable table;
    if (table.assign(12.5, 1.0, points, v.data(), t.data(), a.data(), 0) != gw::fw::TableError::ok) return 1;
    static std::uint8_t buf[gw::fw::kMaxSerializedTableBytes];
    std::size_t n = 0;
    if (table.serialize(buf, sizeof buf, &n) != gw::fw::TableError::ok) return 1;
    for (std::uint8_t fix : {0, 1}) {
      Bytes b{fix};
      b.insert(b.end(), buf, buf + n);
      put(root / "traj_table", std::to_string(points) + "-points" + (fix ? "-crcfix" : ""), b);
    }
  }
  return 0;
}
