#include "strider/nn/adam.h"

#include <cmath>
#include <stdexcept>

namespace strider::nn {

template <class T>
void Adam<T>::step(const std::vector<Parameter<T>*>& params, long long step) {
  if (step < 1) throw std::invalid_argument("Adam::step: step numbers start at 1");
  const double b1 = options_.beta1, b2 = options_.beta2;
  const double c1 = 1.0 - std::pow(b1, double(step)), c2 = 1.0 - std::pow(b2, double(step));
  for (Parameter<T>* p : params) {
    if (p->frozen) continue;
    Moments& s = moments_[p->name];
    if (s.m.empty()) {
      s.m.assign(p->size(), T(0));
      s.v.assign(p->size(), T(0));
    }
    if (s.m.size() != p->size())
      throw std::invalid_argument("Adam::step: parameter '" + p->name + "' changed size");
    for (std::size_t i = 0; i < p->size(); ++i) {
      const T g = p->grad[i];
      s.m[i] = T(b1) * s.m[i] + T(1 - b1) * g;
      s.v[i] = T(b2) * s.v[i] + T(1 - b2) * g * g;
      const T mhat = s.m[i] / T(c1), vhat = s.v[i] / T(c2);
      p->value[i] -= T(options_.lr) * mhat / (std::sqrt(vhat) + T(options_.eps));
    }
  }
}

template class Adam<float>;
template class Adam<double>;

}  // namespace strider::nn
