// Families of tests/dbc/families/families.dbc through their generated templates: constants
// per member (consecutive, non-consecutive and ID-0 families), the member number of an ID,
// the family trait, and pack/unpack of a member through the shared codecs.
#include <cstdio>
#include <string_view>
#include <type_traits>

#include "can_dbc/greenwave_dbc.hpp"

namespace dbc = gw::dbc;

static_assert(dbc::Lamp1::kId == 0x310U && dbc::Lamp2::kId == 0x305U);
static_assert(dbc::Lamp1::kCycleTimeMs == 50U && dbc::Lamp2::kCycleTimeMs == 100U);
static_assert(dbc::Lamp1::kE2eDataId == 0x1068U && dbc::Lamp1::kE2eTimeoutMs == 250U);
static_assert(dbc::Lamp2::kIndex == 4 && dbc::kMessages[dbc::Lamp2::kIndex].id == dbc::Lamp2::kId);
static_assert(dbc::lamp_number(0x305U) == 2 && dbc::lamp_number(0x301U) == -1);
static_assert(dbc::zero_number(0U) == 0 && dbc::zero_number(1U) == 1 && dbc::zero_number(2U) == -1);
static_assert(dbc::LampFamily<dbc::Lamp2>::kMember && dbc::LampFamily<dbc::Lamp2>::kNumber == 2);
static_assert(!dbc::LampFamily<dbc::Zero1>::kMember && !dbc::LampFamily<dbc::Odd0>::kMember);
static_assert(dbc::Lamp2::kBrightnessMax == 100.0 && dbc::Zero1::kGainMin == -10.0);
static_assert(dbc::kLampCount == 3 && dbc::kZeroCount == 2);

int main() {
  int failures = 0;
  auto check = [&failures](bool ok, const char* what) {
    if (!ok) {
      std::printf("FAIL %s\n", what);
      ++failures;
    }
  };
  dbc::Lamp2 m{};
  m.state = dbc::State::blink;
  m.brightness = 150.0;
  m = dbc::saturated(m);
  check(m.brightness == 100.0, "saturated clamps into the DBC range");
  std::uint8_t data[8] = {};
  check(dbc::pack(m, data) == dbc::Status::ok, "pack Lamp2");
  dbc::Lamp2 back{};
  check(dbc::unpack(data, dbc::Lamp2::kDlc, back) == dbc::Status::ok, "unpack Lamp2");
  check(back.state == dbc::State::blink && back.brightness == 100.0, "Lamp2 round trip");
  int number = -1;
  const dbc::Status s = dbc::unpack_visit(dbc::Lamp2::kId, data, 8, [&number](const auto& v) {
    using M = std::remove_cvref_t<decltype(v)>;
    if constexpr (dbc::LampFamily<M>::kMember) {
      number = static_cast<int>(dbc::LampFamily<M>::kNumber);
      (void)dbc::to_lamp0(v);
    }
  });
  check(s == dbc::Status::ok && number == 2, "unpack_visit gives Lamp2 as member 2");
  double values[4] = {};
  check(dbc::unpack_physical(dbc::Lamp1::kId, data, 8, values, 4) == dbc::Status::ok && values[3] == 100.0,
        "unpack_physical through the family codecs");
  check(std::string_view(dbc::Lamp1::kName) == "Lamp1" && std::string_view(dbc::kMessages[3].name) == "Lamp1",
        "member names");
  dbc::Zero1 z{};
  z.gain = -20.0;
  check(dbc::pack(z, data) == dbc::Status::out_of_range, "pack refuses an out-of-range ZeroN field");
  std::printf("%s\n", failures == 0 ? "ok" : "failed");
  return failures == 0 ? 0 : 1;
}
