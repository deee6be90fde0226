// libFuzzer target: the trajectory-table decoder (firmware/traj_cache/trajectory_table), the
// wire form a leader sends its follower by ISO-TP. Any bytes are either refused with a
// TableError or give a table that serialises back to exactly the same bytes and answers
// reference_at() with finite values; the firmware allocates nothing.
//
// Input: the serialised table itself. A CRC fixer variant (first byte odd) recomputes the
// trailing CRC-32 so that the checks behind it (point values) are reached too.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/traj_cache/crc32.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {
std::uint8_t g_in[gw::fw::kMaxSerializedTableBytes + 64];
std::uint8_t g_out[gw::fw::kMaxSerializedTableBytes + 64];
gw::fw::TrajectoryTable g_table;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gw;
  if (size < 1) return 0;
  const bool fix_crc = data[0] & 1U;
  const std::size_t n = size - 1 < sizeof g_in ? size - 1 : sizeof g_in;
  std::memcpy(g_in, data + 1, n);
  if (fix_crc && n >= 4) {
    const std::uint32_t c = fw::crc32(g_in, n - 4);
    for (int i = 0; i < 4; ++i) g_in[n - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(c >> (8 * i));
  }
  fw::TableError e;
  std::size_t written = 0;
  fw::TableError e2 = fw::TableError::ok;
  {
    fuzz::FirmwareNoAlloc guard;
    e = g_table.deserialize(g_in, n);
    if (e == fw::TableError::ok) e2 = g_table.serialize(g_out, sizeof g_out, &written);
  }
  if (e != fw::TableError::ok) return 0;
  if (e2 != fw::TableError::ok) fuzz::fail("an accepted table does not serialise again");
  if (written != n || std::memcmp(g_in, g_out, n) != 0) fuzz::fail("an accepted table serialises to other bytes");
  const double s0 = g_table.s0_m(), len = g_table.ds_m() * (g_table.count() - 1);
  for (double x : {s0 - 1.0, s0, s0 + 0.37 * len, s0 + len, s0 + len + 5.0}) {
    fw::Reference ref;
    {
      fuzz::FirmwareNoAlloc guard;
      ref = g_table.reference_at(x);
    }
    if (!ref.valid || !std::isfinite(ref.v_mps) || !std::isfinite(ref.t_s) || !std::isfinite(ref.a_mps2))
      fuzz::fail("reference_at gave no finite reference on an accepted table");
  }
  return 0;
}
