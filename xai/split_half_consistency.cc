#include "xai/split_half_consistency.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "xai/sampling.h"
#include "xai/stats.h"

namespace utm::xai {

SplitHalfConsistency splitHalfConsistency(const AttributionMatrix& attribution,
                                          std::span<const int> group_of_row, int splits,
                                          std::uint64_t seed) {
  if (static_cast<int>(group_of_row.size()) != attribution.rows) {
    throw std::invalid_argument("splitHalfConsistency: " + std::to_string(group_of_row.size()) +
                                " group ids for " + std::to_string(attribution.rows) + " rows");
  }
  if (splits < 1) throw std::invalid_argument("splitHalfConsistency: splits < 1");
  if (attribution.cols < 2) throw std::invalid_argument("splitHalfConsistency: < 2 features");
  // Rows of each group, groups in ascending id order.
  std::map<int, std::vector<int>> rows_of;
  for (int i = 0; i < attribution.rows; ++i) rows_of[group_of_row[i]].push_back(i);
  if (rows_of.size() < 2) {
    throw std::invalid_argument("splitHalfConsistency: fewer than 2 distinct groups");
  }
  std::vector<const std::vector<int>*> groups;
  for (const auto& [id, rows] : rows_of) groups.push_back(&rows);
  SplitHalfConsistency out;
  out.groups = static_cast<int>(groups.size());
  const int half = out.groups / 2;
  for (int s = 0; s < splits; ++s) {
    // Odd multiplier of the golden ratio: decorrelated seeds per split.
    const std::uint64_t split_seed = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(s);
    const std::vector<int> perm = randomPermutation(out.groups, split_seed);
    std::vector<int> a, b;
    for (int p = 0; p < out.groups; ++p) {
      std::vector<int>& dst = p < half ? a : b;
      const std::vector<int>& rows = *groups[perm[p]];
      dst.insert(dst.end(), rows.begin(), rows.end());
    }
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    out.spearman.push_back(spearman(attribution.columnMeans(a), attribution.columnMeans(b)));
  }
  const MeanStd ms = meanStd(out.spearman);
  out.mean = ms.mean;
  out.std = ms.std;
  return out;
}

}  // namespace utm::xai
