#include "sim_host/trace/candump_reader.hpp"

namespace gw::sim::trace {

bool CandumpReader::next(CandumpRecord& rec) {
  while (std::getline(in_, text_)) {
    ++line_;
    std::string_view v = text_;
    while (!v.empty() && (v.back() == '\r' || v.back() == ' ')) v.remove_suffix(1);
    if (v.empty() || v[0] == '#') continue;
    std::string error;
    if (parse_candump_line(v, rec, error)) return true;
    ++malformed_;
    if (errors_.size() < kMaxKeptErrors) errors_.push_back({line_, error});
  }
  return false;
}

}  // namespace gw::sim::trace
