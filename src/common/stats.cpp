#include "common/stats.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "common/check.h"

namespace pointing {

std::optional<double> Quantile(std::vector<double> values, double q) {
  POINTING_CHECK(q >= 0.0 && q <= 1.0, "quantile q must be in [0, 1]");
  if (values.empty()) return std::nullopt;
  const std::size_t n = values.size();
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
  const std::size_t index = std::clamp<std::size_t>(rank, 1, n) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(index),
                   values.end());
  return values[index];
}

std::optional<double> Median(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  const std::size_t mid = values.size() / 2;
  const auto upper = values.begin() + static_cast<std::ptrdiff_t>(mid);
  std::nth_element(values.begin(), upper, values.end());
  if (values.size() % 2 == 1) return *upper;
  return 0.5 * (*upper + *std::max_element(values.begin(), upper));
}

}  // namespace pointing
