// Id lookups of the reader's resolvers: the index of each id in a model list, the sorted id list
// that an "is not defined" error prints, and the lookups both resolvers make (Lookups).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "state.hpp"

namespace neckdyn::deck {

using IdMap = std::unordered_map<int64_t, int32_t>;

template <typename T>
IdMap index_by_id(const std::vector<T>& items) {
  IdMap m;
  for (size_t i = 0; i < items.size(); ++i) m.emplace(items[i].id, static_cast<int32_t>(i));
  return m;
}

template <typename T>
std::vector<int64_t> ids_of(const std::vector<T>& items) {
  std::vector<int64_t> ids;
  for (const T& t : items) ids.push_back(t.id);
  return ids;
}

// The first ten ids in ascending order, then the count: "1, 2, 5" or "none".
inline std::string id_list(std::vector<int64_t> ids) {
  constexpr size_t kListedIds = 10;
  if (ids.empty()) return "none";
  std::sort(ids.begin(), ids.end());
  std::string s;
  for (size_t i = 0; i < std::min(ids.size(), kListedIds); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  if (ids.size() > kListedIds) s += fmt::format(", ... ({} in all)", ids.size());
  return s;
}

template <typename T>
std::string defined_list(const std::vector<T>& items) {
  return id_list(ids_of(items));
}

// A resolver's references: an id to its index in a model list, or a located "is not defined"
// error naming the kind and listing the defined ids of that kind.
class Lookups {
 protected:
  explicit Lookups(DeckState& s) : s_(s), m_(s.model) {}

  void error(const Ref& r, const std::string& message, const std::string& kind = "") {
    s_.diags.error(r.where, r.keyword, r.field, message, kind);
  }

  void missing(const Ref& r, const std::string& what, const std::string& defined = "") {
    const std::string plural = what.ends_with("s") ? what + "es" : what + "s";
    const std::string tail = defined.empty() ? "" : fmt::format(" (defined {}: {})", plural, defined);
    error(r, fmt::format("{} {} is not defined{}", what, r.id, tail), "undefined " + what);
  }

  template <typename T>
  int32_t find(const Ref& r, const IdMap& map, const std::vector<T>& items, const std::string& what) {
    const auto it = map.find(r.id);
    if (it != map.end()) return it->second;
    // The list is made once per kind: a deck with many undefined references to many entities
    // would otherwise sort every id list again for every reference.
    auto [list, added] = defined_lists_.try_emplace(what);
    if (added) list->second = defined_list(items);
    missing(r, what, list->second);
    return -1;
  }

  int32_t node(const Ref& r) {
    const auto it = m_.node_index.find(r.id);
    if (it != m_.node_index.end()) return it->second;
    missing(r, "node");
    return -1;
  }

  DeckState& s_;
  Model& m_;

 private:
  std::unordered_map<std::string, std::string> defined_lists_;  // "(defined parts: ...)" per kind
};

}  // namespace neckdyn::deck
