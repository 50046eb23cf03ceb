// Summary statistics of a sample (the tools' timing and error reports).
#pragma once

#include <optional>
#include <vector>

namespace pointing {

/// Nearest-rank quantile of `values`: the smallest value v with at least a fraction `q` of the
/// sample <= v, i.e. the ceil(q n)-th smallest (1-based; the smallest for q = 0). This is
/// numpy.quantile(values, q, method="inverted_cdf"). nullopt for an empty sample.
/// @throws std::invalid_argument unless 0 <= q <= 1.
std::optional<double> Quantile(std::vector<double> values, double q);

/// Median of `values`: the middle value, or the mean of the two middle values for an even count
/// (numpy.median). nullopt for an empty sample.
std::optional<double> Median(std::vector<double> values);

}  // namespace pointing
