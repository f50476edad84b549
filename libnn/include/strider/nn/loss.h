#pragma once
// Losses: each returns its value and writes (=, not +=) or accumulates (+=) its gradient as
// stated. Values are returned in double whatever T is.
#include <type_traits>
#include <vector>

#include "strider/nn/tensor.h"

namespace strider::nn {

// Keeps T deduced from the tensors alone, so that {} and nullptr can be passed.
template <class T>
using Same = std::type_identity_t<T>;

// Masked mean squared error over channels and the frames whose mask is nonzero:
//   L = sum_{b,c,t} m[b,t] (y - target)^2 / (C * sum_{b,t} m[b,t]).
// mask has batch x frames entries, or is empty for all frames. Writes dL/dy into *dy when not
// null (resized to y's shape). An all-zero mask gives L = 0 and a zero gradient.
// With `weight` >= 0, it replaces sum_{b,t} m[b,t] in the denominator: for one process's part of
// a batch split over processes, pass the whole batch's mask sum, and the parts' losses and
// gradients add up to the whole batch's.
template <class T>
double masked_mse(const Tensor<T>& y, const Tensor<T>& target, const std::vector<Same<T>>& mask,
                  Tensor<Same<T>>* dy, double weight = -1);

// L1 weight penalty l1 * sum over the parameters of mean |p|. Accumulates its gradient
// (l1 * sign(p) / size) into the non-frozen parameters' grad.
template <class T>
double l1_penalty(const std::vector<Parameter<T>*>& params, double l1);

// Gram matrix of each sample: G[b] = H[b] H[b]^T / frames  (channels x channels), batch x C x C.
template <class T>
void gram(const Tensor<T>& h, std::vector<T>& g);

// Style loss alpha * sum_b sum_{i,j} (G[b]_ij - target_ij)^2, target one C x C matrix (for
// every sample). Accumulates dL/dH into *dh (h's shape) when not null.
template <class T>
double gram_loss(const Tensor<T>& h, const std::vector<T>& target, double alpha,
                 Tensor<Same<T>>* dh);

// Content loss beta * sum (h - target)^2. Accumulates dL/dh into *dh when not null.
template <class T>
double squared_distance(const Tensor<T>& h, const Tensor<T>& target, double beta,
                        Tensor<Same<T>>* dh);

}  // namespace strider::nn
