#include "strider/nn/checkpoint.h"

namespace strider::nn {

Checkpoint Checkpoint::load(const std::string& path) {
  Checkpoint ck;
  ck.TensorFile::load(path);
  return ck;
}

Checkpoint Checkpoint::parse(const std::string& bytes, const std::string& source) {
  Checkpoint ck;
  ck.TensorFile::parse(bytes, source);
  return ck;
}

template <class T>
void Checkpoint::put_parameters(const std::vector<Parameter<T>*>& params) {
  for (const auto* p : params) {
    std::vector<std::int64_t> shape(p->shape.begin(), p->shape.end());
    put(p->name, shape, p->value.data());
  }
}

template <class T>
void Checkpoint::get_parameters(const std::vector<Parameter<T>*>& params) const {
  for (auto* p : params) {
    std::vector<std::int64_t> shape(p->shape.begin(), p->shape.end());
    p->value = values<T>(p->name, shape);
  }
}

template <class T>
void Checkpoint::put_optimizer(const std::string& prefix, const Adam<T>& adam, long long step) {
  const AdamOptions& o = adam.options();
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (const auto& [name, m] : adam.moments()) {
    const std::vector<std::int64_t> shape = {std::int64_t(m.m.size())};
    put(prefix + ".m." + name, shape, m.m.data());
    put(prefix + ".v." + name, shape, m.v.data());
    names.push_back(name);
  }
  meta[prefix] = {{"lr", o.lr},   {"beta1", o.beta1}, {"beta2", o.beta2},
                  {"eps", o.eps}, {"step", step},     {"parameters", names}};
}

template <class T>
long long Checkpoint::get_optimizer(const std::string& prefix, Adam<T>& adam) const {
  if (!meta.contains(prefix))
    throw CheckpointError(source_ + ": has no optimizer state '" + prefix + "'");
  try {
    const auto& m = meta.at(prefix);
    adam.options() = AdamOptions{m.at("lr").get<double>(), m.at("beta1").get<double>(),
                                 m.at("beta2").get<double>(), m.at("eps").get<double>()};
    adam.moments().clear();
    for (const auto& name : m.at("parameters")) {
      const auto n = name.get<std::string>();
      auto& slot = adam.moments()[n];
      slot.m = values<T>(prefix + ".m." + n);
      slot.v = values<T>(prefix + ".v." + n);
    }
    return m.at("step").get<long long>();
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointError(source_ + ": bad optimizer state: " + e.what());
  }
}

template void Checkpoint::put_parameters<float>(const std::vector<Parameter<float>*>&);
template void Checkpoint::put_parameters<double>(const std::vector<Parameter<double>*>&);
template void Checkpoint::get_parameters<float>(const std::vector<Parameter<float>*>&) const;
template void Checkpoint::get_parameters<double>(const std::vector<Parameter<double>*>&) const;
template void Checkpoint::put_optimizer<float>(const std::string&, const Adam<float>&, long long);
template void Checkpoint::put_optimizer<double>(const std::string&, const Adam<double>&, long long);
template long long Checkpoint::get_optimizer<float>(const std::string&, Adam<float>&) const;
template long long Checkpoint::get_optimizer<double>(const std::string&, Adam<double>&) const;

}  // namespace strider::nn
