// Id lookups of the reader's resolvers: the index of each id in a model list, and the sorted
// id list that an "is not defined" error prints.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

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

}  // namespace neckdyn::deck
