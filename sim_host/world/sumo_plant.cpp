#include "sim_host/world/sumo_plant.hpp"

namespace gw::sim {

namespace sumo_detail {
std::unique_ptr<Plant> make_libsumo_plant(const Scenario& s, const SumoPlantOptions& o);
std::unique_ptr<Plant> make_libtraci_plant(const Scenario& s, const SumoPlantOptions& o);
}  // namespace sumo_detail

std::unique_ptr<Plant> make_sumo_plant(const Scenario& s, const SumoPlantOptions& o) {
  return o.link == SumoPlantOptions::Link::libsumo ? sumo_detail::make_libsumo_plant(s, o)
                                                   : sumo_detail::make_libtraci_plant(s, o);
}

}  // namespace gw::sim

#if defined(__SANITIZE_ADDRESS__)
// LeakSanitizer (sanitizer builds only): SUMO's XML reader (Xerces-C) and its ICU converter
// keep allocations for the process lifetime that LSan cannot reach from a root; only these two
// libraries' allocations are exempt.
extern "C" const char* __lsan_default_suppressions() { return "leak:libxerces-c\nleak:libicuuc\n"; }
#endif
