#include "sim_host/host_sim/host_secoc.hpp"

#include <stdexcept>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_profile.hpp"

namespace gw::sim {

HostSecOc::HostSecOc(const gw::fw::secoc::Key& spat_key, std::size_t channels)
    : signer_(std::make_unique<gw::fw::secoc::Signer>()),
      spat_fv_(channels, std::vector<gw::fw::secoc::FreshnessCounter>(dbc::kSpatLightCount)),
      beacon_auth_(channels, std::vector<Pending>(16)) {
  if (!signer_->init(spat_key)) throw std::runtime_error("SecOC: mbedTLS refused the SPaT key (AES-128 CMAC setup)");
}

bool HostSecOc::spat_auth(std::size_t k, std::size_t light, const hal::CanFrame& spat, std::uint32_t anchor,
                          hal::CanFrame& out) {
  if (k >= spat_fv_.size() || light >= dbc::kSpatLightCount) return false;
  const auto& info = dbc::kMessages[dbc::kSpatLightIndices[light]];
  return signer_->sign<dbc::SpatAuth0>(spat, info.e2e_data_id, spat_fv_[k][light], anchor, dbc::kSpatAuthIds[light], out);
}

void HostSecOc::on_beacon_auth(std::size_t k, const hal::CanFrame& auth_tx) {
  dbc::V2vAuthTx m;
  if (k >= beacon_auth_.size() || dbc::unpack(auth_tx.data, auth_tx.len, m) != dbc::Status::ok) return;
  auto& p = beacon_auth_[k][m.link];
  p.valid = true;
  p.frame = auth_tx;
  p.frame.id = dbc::V2vAuthRx::kId;
}

bool HostSecOc::beacon_auth(std::size_t from_k, const hal::CanFrame& beacon_rx, hal::CanFrame& out) {
  if (from_k >= beacon_auth_.size() || beacon_rx.len <= gw::fw::kE2eCounterByte) return false;
  auto& p = beacon_auth_[from_k][beacon_rx.data[gw::fw::kE2eCounterByte] & 0x0FU];
  if (!p.valid) return false;
  p.valid = false;
  out = p.frame;
  return true;
}

}  // namespace gw::sim
