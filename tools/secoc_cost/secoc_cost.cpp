// secoc_cost: cost of SecOC per frame — signing a SpatLight PDU (Signer::sign, one AES-128 CMAC)
// and verifying it (Receiver::on_frame for the held PDU and its SpatAuth: one CMAC) — on this
// machine's host clock (CLOCK_MONOTONIC_RAW, median and p99 over batches), and, for the
// machine-independent figure, instructions under callgrind:
//   valgrind --tool=callgrind --collect-atstart=no
//     --toggle-collect='gw::fw::secoc::Receiver::on_frame*' secoc_cost N   → Ir / (2 N) per frame
// (tools/secoc_cost/secoc_instructions.sh runs both and prints the figures).
// Usage: secoc_cost [N]   (N frames, default 20000). Prints one line per figure.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "firmware/secoc/receiver.hpp"
#include "firmware/secoc/signer.hpp"

namespace {

std::uint64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC_RAW, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

double pct(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 20000;
  if (n <= 0) {
    std::fprintf(stderr, "usage: secoc_cost [N > 0]\n");
    return 2;
  }
  using namespace gw::fw::secoc;
  Provision p;
  p.enabled = true;
  for (int i = 0; i < 16; ++i) p.spat.bytes[i] = static_cast<std::uint8_t>(i);
  Receiver rx;
  rx.init(p);
  Signer lights;
  if (!lights.init(p.spat)) return 1;
  FreshnessCounter fv;
  gw::dbc::SpatLight0 m;
  m.green_duration = 40.0;
  m.red_duration = 30.0;
  m.stop_line_position = 300;
  constexpr long kBatch = 100;
  std::vector<double> sign_ns, verify_ns;
  std::uint64_t verified = 0;
  for (long b = 0; b < n; b += kBatch) {
    gw::hal::CanFrame pdu[kBatch], auth[kBatch];
    const long cnt = std::min(kBatch, n - b);
    for (long i = 0; i < cnt; ++i) {
      m.time_to_change = static_cast<double>((b + i) % 400) * 0.1;
      pdu[i].id = gw::dbc::SpatLight0::kId;
      pdu[i].len = 8;
      (void)gw::dbc::pack(m, pdu[i].data);
      (void)gw::fw::e2e_protect(gw::dbc::SpatLight0::kE2eDataId, static_cast<std::uint8_t>((b + i) % 15), pdu[i].data, 8);
    }
    const std::uint64_t t0 = now_ns();
    for (long i = 0; i < cnt; ++i)
      (void)lights.sign<gw::dbc::SpatAuth0>(pdu[i], gw::dbc::SpatLight0::kE2eDataId, fv,
                                            anchor(true, static_cast<std::uint32_t>(b + i)), gw::dbc::SpatAuth0::kId, auth[i]);
    const std::uint64_t t1 = now_ns();
    gw::hal::CanFrame out;
    for (long i = 0; i < cnt; ++i) {
      const auto at = anchor(true, static_cast<std::uint32_t>(b + i));
      (void)rx.on_frame(pdu[i], true, at, out);
      verified += rx.on_frame(auth[i], true, at, out) == RxVerdict::verified ? 1U : 0U;
    }
    const std::uint64_t t2 = now_ns();
    sign_ns.push_back(static_cast<double>(t1 - t0) / static_cast<double>(cnt));
    verify_ns.push_back(static_cast<double>(t2 - t1) / static_cast<double>(cnt));
  }
  std::printf("frames %ld, verified %llu\n", n, static_cast<unsigned long long>(verified));
  std::printf("sign   (1 CMAC) per frame: median %.0f ns, p99 %.0f ns (host clock, batches of %ld)\n",
              pct(sign_ns, 0.5), pct(sign_ns, 0.99), kBatch);
  std::printf("verify (1 CMAC) per frame: median %.0f ns, p99 %.0f ns\n", pct(verify_ns, 0.5), pct(verify_ns, 0.99));
  return verified == static_cast<std::uint64_t>(n) ? 0 : 1;
}
