#include "hal/slcan/slcan_host_port.hpp"

#include "hal/slcan/posix_byte_stream.hpp"
#include "hal/slcan/slcan_port.hpp"

namespace gw::hal {

namespace {

// Owns the stream and the port over it; the CanPort settings (filters) go to the port.
class SlcanHostPort final : public CanPort {
 public:
  SlcanHostPort(std::unique_ptr<PosixByteStream> stream, const SlcanConfig& config)
      : stream_(std::move(stream)), port_(*stream_, config) {}

  Status open() { return port_.open(); }
  Status send(const CanFrame& f) override { return port_.send(f); }
  Status receive(CanFrame& f, std::uint64_t timeout_us) override { return port_.receive(f, timeout_us); }
  CanErrorState error_state() const override { return port_.error_state(); }

 protected:
  Status apply_filters() override {
    CanFilter k[kMaxFilters];
    for (std::size_t i = 0; i < filter_count(); ++i) k[i] = filter(i);
    return port_.set_filters(k, filter_count());
  }

 private:
  std::unique_ptr<PosixByteStream> stream_;  // declared first: destroyed after the port's closing C
  SlcanPort port_;
};

}  // namespace

std::unique_ptr<CanPort> open_slcan_port(const std::string& path, std::uint32_t baud, std::uint8_t bitrate_code,
                                         std::string& error) {
  if (bitrate_code >= slcan::kBitrateCodes) {
    error = "slcan: " + path + ": no S" + std::to_string(bitrate_code) + " code (S0..S8)";
    return nullptr;
  }
  auto stream = PosixByteStream::open(path, baud, error);
  if (!stream) return nullptr;
  PosixByteStream& s = *stream;
  SlcanConfig config;
  config.role = SlcanRole::initiator;
  config.bitrate_code = bitrate_code;
  auto port = std::make_unique<SlcanHostPort>(std::move(stream), config);
  if (port->open() != Status::ok) {
    error = s.error()[0] != '\0' ? std::string(s.error()) : "slcan: " + path + ": cannot write the open sequence";
    return nullptr;
  }
  return port;
}

}  // namespace gw::hal
