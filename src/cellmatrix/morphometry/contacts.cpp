#include "cellmatrix/morphometry/contacts.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace cellmatrix::morphometry {

std::vector<ContactPair> contact_pairs(const Lattice& lattice) {
  // Half of the Moore neighbourhood, so every unordered site pair is seen once; the padded
  // halo holds the periodic images, or kOutsideLattice beyond a wall.
  const std::array<SiteIndex, 4> forward{
      lattice.padded_offset({1, 0}), lattice.padded_offset({1, 1}), lattice.padded_offset({0, 1}),
      lattice.padded_offset({-1, 1})};
  std::map<std::pair<CellId, CellId>, std::int64_t> pairs;
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const SiteIndex site = lattice.index(x, y);
      const CellId a = lattice.at(site);
      if (a == kMediumCell) continue;
      for (const SiteIndex offset : forward) {
        const CellId b = lattice.at(site + offset);
        if (b == kMediumCell || b == kOutsideLattice || b == a) continue;
        ++pairs[{std::min(a, b), std::max(a, b)}];
      }
    }
  }
  std::vector<ContactPair> out;
  for (const auto& [cells, count] : pairs) out.push_back({cells.first, cells.second, count});
  return out;
}

std::vector<int> contact_counts(std::span<const ContactPair> pairs, CellId cell_count) {
  std::vector<int> counts(cell_count, 0);
  for (const ContactPair& p : pairs) {
    ++counts.at(p.first);
    ++counts.at(p.second);
  }
  return counts;
}

std::vector<ContactEvent> contact_events(std::span<const ContactFrame> frames) {
  if (frames.empty()) return {};
  const std::int64_t interval = frames.size() > 1 ? frames[1].mcs - frames[0].mcs : 1;
  for (std::size_t f = 1; f < frames.size(); ++f) {
    if (frames[f].mcs - frames[f - 1].mcs != interval || interval <= 0) {
      throw std::invalid_argument("contact_events: frames must be sampled at a constant interval");
    }
  }
  std::map<std::pair<CellId, CellId>, ContactEvent> open;
  std::vector<ContactEvent> done;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    std::set<std::pair<CellId, CellId>> now;
    for (const ContactPair& p : frames[f].pairs) {
      const std::pair key{p.first, p.second};
      now.insert(key);
      auto [it, fresh] = open.try_emplace(key, ContactEvent{p.first, p.second, frames[f].mcs});
      it->second.last_mcs = frames[f].mcs;
      if (fresh) it->second.open_at_start = f == 0;
    }
    for (auto it = open.begin(); it != open.end();) {
      if (now.count(it->first)) {
        ++it;
        continue;
      }
      done.push_back(it->second);
      it = open.erase(it);
    }
  }
  for (auto& [key, event] : open) {
    event.open_at_end = true;
    done.push_back(event);
  }
  for (ContactEvent& e : done) e.duration_mcs = e.last_mcs - e.first_mcs + interval;
  std::sort(done.begin(), done.end(), [](const ContactEvent& a, const ContactEvent& b) {
    return std::tie(a.first, a.second, a.first_mcs) < std::tie(b.first, b.second, b.first_mcs);
  });
  return done;
}

}  // namespace cellmatrix::morphometry
