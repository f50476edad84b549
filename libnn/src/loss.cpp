#include "strider/nn/loss.h"

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

namespace strider::nn {

namespace {
template <class T>
using RowMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}

template <class T>
double masked_mse(const Tensor<T>& y, const Tensor<T>& target, const std::vector<Same<T>>& mask,
                  Tensor<Same<T>>* dy, double weight) {
  if (!y.same_shape(target)) throw std::invalid_argument("masked_mse: shapes differ");
  const bool masked = !mask.empty();
  if (masked && mask.size() != std::size_t(y.batch) * y.frames)
    throw std::invalid_argument("masked_mse: mask must have batch x frames entries");
  if (weight < 0) {
    weight = 0;
    for (int b = 0; b < y.batch; ++b)
      for (int t = 0; t < y.frames; ++t)
        weight += masked ? double(mask[std::size_t(b) * y.frames + t]) : 1.0;
  }
  const double denom = weight * y.channels;
  if (dy) dy->reshape(y.batch, y.channels, y.frames);
  double sum = 0;
  const T scale = denom > 0 ? T(2.0 / denom) : T(0);
  for (int b = 0; b < y.batch; ++b)
    for (int c = 0; c < y.channels; ++c) {
      const std::size_t base = (std::size_t(b) * y.channels + c) * y.frames;
      for (int t = 0; t < y.frames; ++t) {
        const T m = masked ? mask[std::size_t(b) * y.frames + t] : T(1);
        const T d = y.data[base + t] - target.data[base + t];
        sum += double(m) * double(d) * double(d);
        if (dy) dy->data[base + t] = scale * m * d;
      }
    }
  return denom > 0 ? sum / denom : 0.0;
}

template <class T>
double l1_penalty(const std::vector<Parameter<T>*>& params, double l1) {
  double total = 0;
  for (Parameter<T>* p : params) {
    if (p->size() == 0) continue;
    double s = 0;
    for (T v : p->value) s += std::fabs(double(v));
    total += s / double(p->size());
    if (p->frozen) continue;
    const T g = T(l1 / double(p->size()));
    for (std::size_t i = 0; i < p->size(); ++i) {
      const T v = p->value[i];
      p->grad[i] += v > T(0) ? g : (v < T(0) ? -g : T(0));
    }
  }
  return l1 * total;
}

template <class T>
void gram(const Tensor<T>& h, std::vector<T>& g) {
  const int C = h.channels, F = h.frames;
  g.resize(std::size_t(h.batch) * C * C);
  for (int b = 0; b < h.batch; ++b) {
    Eigen::Map<const RowMat<T>> H(h.sample(b), C, F);
    Eigen::Map<RowMat<T>> G(g.data() + std::size_t(b) * C * C, C, C);
    G.noalias() = H * H.transpose();
    G /= T(F);
  }
}

template <class T>
double gram_loss(const Tensor<T>& h, const std::vector<T>& target, double alpha,
                 Tensor<Same<T>>* dh) {
  const int C = h.channels, F = h.frames;
  if (target.size() != std::size_t(C) * C)
    throw std::invalid_argument("gram_loss: target must be C x C");
  std::vector<T> g;
  gram(h, g);
  double loss = 0;
  RowMat<T> diff(C, C);
  const Eigen::Map<const RowMat<T>> S(target.data(), C, C);
  for (int b = 0; b < h.batch; ++b) {
    const Eigen::Map<const RowMat<T>> G(g.data() + std::size_t(b) * C * C, C, C);
    diff = G - S;
    loss += alpha * double(diff.squaredNorm());
    if (dh) {
      // dL/dG = 2 alpha (G - S) and G = H H^T / F give dL/dH = (dL/dG + dL/dG^T) H / F
      // (S need not be symmetric).
      Eigen::Map<RowMat<T>> dH(dh->sample(b), C, F);
      const Eigen::Map<const RowMat<T>> H(h.sample(b), C, F);
      RowMat<T> sym = diff + diff.transpose();
      dH.noalias() += T(2.0 * alpha / F) * (sym * H);
    }
  }
  return loss;
}

template <class T>
double squared_distance(const Tensor<T>& h, const Tensor<T>& target, double beta,
                        Tensor<Same<T>>* dh) {
  if (!h.same_shape(target)) throw std::invalid_argument("squared_distance: shapes differ");
  double sum = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const T d = h.data[i] - target.data[i];
    sum += double(d) * double(d);
    if (dh) dh->data[i] += T(2 * beta) * d;
  }
  return beta * sum;
}

#define STRIDER_LOSS_INSTANTIATE(T)                                                          \
  template double masked_mse<T>(const Tensor<T>&, const Tensor<T>&, const std::vector<T>&,   \
                                Tensor<T>*, double);                                         \
  template double l1_penalty<T>(const std::vector<Parameter<T>*>&, double);                  \
  template void gram<T>(const Tensor<T>&, std::vector<T>&);                                  \
  template double gram_loss<T>(const Tensor<T>&, const std::vector<T>&, double, Tensor<T>*); \
  template double squared_distance<T>(const Tensor<T>&, const Tensor<T>&, double, Tensor<T>*);
STRIDER_LOSS_INSTANTIATE(float)
STRIDER_LOSS_INSTANTIATE(double)

}  // namespace strider::nn
