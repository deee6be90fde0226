#include "firmware/secoc/receiver.hpp"

#include "firmware/e2e/e2e_profile.hpp"

namespace gw::fw::secoc {

namespace {

std::uint16_t data_id_of(std::uint32_t id) {
  const int i = dbc::find_message_index(id);
  return i < 0 ? std::uint16_t{0} : dbc::kMessages[static_cast<std::size_t>(i)].e2e_data_id;
}

}  // namespace

void Receiver::init(const Provision& prov) {
  enabled_ = prov.enabled;
  has_beacon_key_ = false;
  for (Slot& s : spat_) s = Slot{};
  beacon_ = Slot{};
  spat_debounce_ = beacon_debounce_ = 0;
  spat_alarm_latched_ = beacon_alarm_latched_ = false;
  c_ = RxCounters{};
  if (!enabled_) return;
  (void)spat_cmac_.set_key(prov.spat);
  if (prov.has_predecessor) has_beacon_key_ = beacon_cmac_.set_key(prov.predecessor);
}

void Receiver::fail(bool spat) {
  std::uint8_t& d = spat ? spat_debounce_ : beacon_debounce_;
  bool& latched = spat ? spat_alarm_latched_ : beacon_alarm_latched_;
  d = static_cast<std::uint8_t>(d + kDebounceFailStep > kDebounceMax ? kDebounceMax : d + kDebounceFailStep);
  if (d >= kDebounceAlarmLevel && !latched) {
    latched = true;
    inc(spat ? c_.spat_alarms : c_.beacon_alarms);
  }
}

void Receiver::pass(bool spat) {
  std::uint8_t& d = spat ? spat_debounce_ : beacon_debounce_;
  if (d > 0) --d;
  if (d == 0) (spat ? spat_alarm_latched_ : beacon_alarm_latched_) = false;
}

RxVerdict Receiver::on_frame(const hal::CanFrame& f, bool anchor_valid, std::uint32_t anchor,
                             hal::CanFrame& verified) {
  if (!enabled_ || f.extended || f.rtr) return RxVerdict::pass;
  const int light = dbc::spat_light_number(f.id);
  const int light_auth = dbc::spat_auth_number(f.id);
  const bool beacon = f.id == dbc::V2vBeaconRx::kId;
  const bool beacon_auth = f.id == dbc::V2vAuthRx::kId;
  if (light < 0 && light_auth < 0 && !beacon && !beacon_auth) return RxVerdict::pass;
  if (light >= 0 || beacon) {
    // Not the DBC's classic 8 bytes: the decoder drops it and says why (wrong DLC / format).
    if (f.fd || f.len != kHeldBytes) return RxVerdict::pass;
    Slot& s = beacon ? beacon_ : spat_[static_cast<std::size_t>(light)];
    s.id = f.id;
    hold(s, f);
    return RxVerdict::held;
  }
  if (f.len != dbc::V2vAuthRx::kDlc || f.fd) {
    inc(c_.malformed);
    fail(!beacon_auth);
    return RxVerdict::rejected;
  }
  Slot& s = beacon_auth ? beacon_ : spat_[static_cast<std::size_t>(light_auth)];
  return on_auth(s, !beacon_auth, f, anchor_valid, anchor, verified);
}

void Receiver::hold(Slot& s, const hal::CanFrame& f) {
  const std::uint8_t link = f.data[kE2eCounterByte] & 0x0FU;
  std::size_t at = kHeldPerPdu;
  for (std::size_t i = 0; i < kHeldPerPdu; ++i) {
    if (s.held[i].valid && (s.held[i].data[kE2eCounterByte] & 0x0FU) == link) at = i;  // same link: newest wins
  }
  for (std::size_t i = 0; at == kHeldPerPdu && i < kHeldPerPdu; ++i) {
    if (!s.held[i].valid) at = i;
  }
  if (at == kHeldPerPdu) {
    at = s.next;
    s.next = static_cast<std::uint8_t>((s.next + 1U) % kHeldPerPdu);
  }
  if (s.held[at].valid) inc(c_.unpaired);  // it never got its MAC
  s.held[at].valid = true;
  s.held[at].len = f.len;
  for (std::size_t b = 0; b < kHeldBytes; ++b) s.held[at].data[b] = f.data[b];
}

RxVerdict Receiver::on_auth(Slot& s, bool spat, const hal::CanFrame& f, bool anchor_valid, std::uint32_t anchor,
                            hal::CanFrame& verified) {
  dbc::V2vAuthRx m;  // every cryptographic PDU has this layout (DBC)
  if (dbc::unpack(f.data, f.len, m) != dbc::Status::ok) {
    inc(c_.malformed);
    fail(spat);
    return RxVerdict::rejected;
  }
  Held* h = nullptr;
  for (Held& e : s.held) {
    if (e.valid && (e.data[kE2eCounterByte] & 0x0FU) == m.link) h = &e;
  }
  if (h == nullptr) {
    // No PDU this MAC links to: the held ones stay for their own.
    inc(c_.unpaired);
    return RxVerdict::rejected;
  }
  h->valid = false;
  if (!anchor_valid) {
    inc(c_.no_reference);
    return RxVerdict::rejected;
  }
  Cmac& cmac = spat ? spat_cmac_ : beacon_cmac_;
  const std::uint32_t fv = reconstruct_freshness(m.freshness, anchor);
  bool ok = false;
  const std::uint32_t mac = (spat || has_beacon_key_)
                                ? truncated_mac(cmac, data_id_of(s.id), h->data, h->len, fv, ok)
                                : 0U;
  if (!ok || mac != m.mac) {
    inc(spat ? c_.mac_fail_spat : c_.mac_fail_beacon);
    fail(spat);
    return RxVerdict::rejected;
  }
  // Authentic; now fresh? Strictly newer than the last accepted (replay of an accepted PDU)
  // and not older than the window (replay after the receiver lost its state, e.g. a restart).
  const bool stale = anchor > fv && anchor - fv > kFreshnessWindowTicks;
  if ((s.have_fv && fv <= s.last_fv) || stale) {
    inc(spat ? c_.replay_spat : c_.replay_beacon);
    fail(spat);
    return RxVerdict::rejected;
  }
  s.have_fv = true;
  s.last_fv = fv;
  inc(spat ? c_.verified_spat : c_.verified_beacon);
  pass(spat);
  hal::CanFrame v;
  v.id = s.id;
  v.len = h->len;
  for (std::size_t b = 0; b < kHeldBytes; ++b) v.data[b] = h->data[b];
  verified = v;
  return RxVerdict::verified;
}

}  // namespace gw::fw::secoc
