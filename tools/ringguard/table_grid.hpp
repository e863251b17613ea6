// The ring-table grid as the CLI takes it (`ringguard tables --grid`, `ringguard validate
// --table-grid`): "film_nodes,supply_nodes,gas_intervals,squeeze_intervals", e.g. the default
// RingTableGrid (offline/ring_tables.hpp). The other grid fields keep their defaults.
#pragma once

#include <string>

#include "ringguard/offline/ring_tables.hpp"

namespace ringguard::cli {

/// The four counts as the option spells them.
inline std::string table_grid_text(const offline::RingTableGrid& g) {
  return std::to_string(g.film_nodes) + "," + std::to_string(g.supply_nodes) + "," +
         std::to_string(g.gas_intervals) + "," + std::to_string(g.squeeze_intervals);
}

/// What the option accepts, for error messages.
inline std::string table_grid_accepted() {
  return "film_nodes,supply_nodes,gas_intervals,squeeze_intervals, whole numbers, e.g. " +
         table_grid_text(offline::RingTableGrid{}) +
         " (the default); film 2 … 400, supply 2 … 200 nodes, gas and squeeze 1 … 100 intervals";
}

/// Parses the option into g (only the four counts change); false on any malformed or
/// out-of-range part.
inline bool parse_table_grid(const std::string& text, offline::RingTableGrid& g) {
  int v[4] = {0, 0, 0, 0};
  std::size_t pos = 0;
  for (int k = 0; k < 4; ++k) {
    const std::size_t end = text.find(',', pos);
    const std::string part = text.substr(pos, end == std::string::npos ? end : end - pos);
    if (part.empty() || part.size() > 4 ||
        part.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    v[k] = std::stoi(part);
    if ((k == 3) != (end == std::string::npos)) return false;
    pos = end + 1;
  }
  if (v[0] < 2 || v[0] > 400 || v[1] < 2 || v[1] > 200 || v[2] < 1 || v[2] > 100 || v[3] < 1 ||
      v[3] > 100) {
    return false;
  }
  g.film_nodes = v[0];
  g.supply_nodes = v[1];
  g.gas_intervals = v[2];
  g.squeeze_intervals = v[3];
  return true;
}

}  // namespace ringguard::cli
