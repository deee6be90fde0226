// A node number (int, 1-based) into a node signal of the DBC: clamped to the signal's DBC
// limits [lo, hi], so no limit is retyped where a node number is sent.
#pragma once

#include <cstdint>

namespace gw::fw {

template <class T>
constexpr std::uint8_t clamp_node(int node, T lo, T hi) {
  return static_cast<std::uint8_t>(node < static_cast<int>(lo) ? lo : (node > static_cast<int>(hi) ? hi : node));
}

// The NodeId signal of `Msg`: [Msg::kNodeIdMin, Msg::kNodeIdMax].
template <class Msg>
constexpr std::uint8_t node_id(int node) {
  return clamp_node(node, Msg::kNodeIdMin, Msg::kNodeIdMax);
}

}  // namespace gw::fw
