#pragma once
// Central-difference gradient checks in double.
#include <cmath>
#include <functional>
#include <vector>

#include "strider/nn/rng.h"
#include "strider/nn/tensor.h"

namespace strider::nn::test {

// ||analytic - numeric|| / (||analytic|| + ||numeric||) over all entries of `values`, the
// numeric gradient of loss() by central differences with step h.
inline double gradient_error(std::vector<double>& values, const std::vector<double>& analytic,
                             const std::function<double()>& loss, double h = 1e-6) {
  double diff = 0, na = 0, nn = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double keep = values[i];
    values[i] = keep + h;
    const double up = loss();
    values[i] = keep - h;
    const double down = loss();
    values[i] = keep;
    const double numeric = (up - down) / (2 * h);
    diff += (numeric - analytic[i]) * (numeric - analytic[i]);
    na += analytic[i] * analytic[i];
    nn += numeric * numeric;
  }
  const double denom = std::sqrt(na) + std::sqrt(nn);
  return denom == 0 ? 0 : std::sqrt(diff) / denom;
}

inline Tensor<double> random_tensor(int b, int c, int f, Rng& rng) {
  Tensor<double> t(b, c, f);
  for (auto& v : t.data) v = rng.normal();
  return t;
}

// sum(y * r): a loss whose gradient with respect to y is r.
inline double dot(const Tensor<double>& y, const Tensor<double>& r) {
  double s = 0;
  for (std::size_t i = 0; i < y.size(); ++i) s += y.data[i] * r.data[i];
  return s;
}

}  // namespace strider::nn::test
