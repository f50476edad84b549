#include "strider/nn/checkpoint.h"

#include <cstring>

#include "strider/common/fileio.h"

namespace strider::nn {

namespace {

template <class U>
void append_le(std::string& out, U v) {
  for (std::size_t i = 0; i < sizeof(U); ++i) out += char((std::uint64_t(v) >> (8 * i)) & 0xff);
}
template <class U>
U read_le(const std::string& in, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i) v |= std::uint64_t(static_cast<unsigned char>(in[at + i])) << (8 * i);
  return U(v);
}

std::size_t dtype_size(const std::string& dtype) { return dtype == "f32" ? 4 : dtype == "f64" ? 8 : 0; }

std::string shape_text(const std::vector<std::int64_t>& s) {
  std::string t = "[";
  for (std::size_t i = 0; i < s.size(); ++i) t += (i ? "," : "") + std::to_string(s[i]);
  return t + "]";
}

}  // namespace

std::size_t NamedTensor::count() const {
  std::size_t n = 1;
  for (auto d : shape) n *= std::size_t(d);
  return n;
}

NamedTensor& Checkpoint::slot(const std::string& name) {
  for (auto& t : tensors_)
    if (t.name == name) return t;
  tensors_.push_back({name, "", {}, {}});
  return tensors_.back();
}

namespace {
template <class U>
void fill(NamedTensor& t, const char* dtype, const std::vector<std::int64_t>& shape, const U* data) {
  t.dtype = dtype;
  t.shape = shape;
  t.bytes.resize(t.count() * sizeof(U));
  std::memcpy(t.bytes.data(), data, t.bytes.size());
}
}  // namespace

void Checkpoint::put(const std::string& name, const std::vector<std::int64_t>& shape, const float* data) {
  fill(slot(name), "f32", shape, data);
}

void Checkpoint::put(const std::string& name, const std::vector<std::int64_t>& shape, const double* data) {
  fill(slot(name), "f64", shape, data);
}

bool Checkpoint::has(const std::string& name) const {
  for (const auto& t : tensors_)
    if (t.name == name) return true;
  return false;
}

const NamedTensor& Checkpoint::tensor(const std::string& name) const {
  for (const auto& t : tensors_)
    if (t.name == name) return t;
  throw CheckpointError(source_ + ": has no tensor '" + name + "' (was it written by another kind of model?)");
}

template <class T>
std::vector<T> Checkpoint::values(const std::string& name, const std::vector<std::int64_t>& shape) const {
  const NamedTensor& t = tensor(name);
  if (!shape.empty() && shape != t.shape)
    throw CheckpointError(source_ + ": tensor '" + name + "' has shape " + shape_text(t.shape) + ", expected " +
                          shape_text(shape) + " (the model configuration differs)");
  std::vector<T> out(t.count());
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (t.dtype == "f32") {
      float v;
      std::memcpy(&v, t.bytes.data() + 4 * i, 4);
      out[i] = T(v);
    } else {
      double v;
      std::memcpy(&v, t.bytes.data() + 8 * i, 8);
      out[i] = T(v);
    }
  }
  return out;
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
  meta[prefix] = {{"lr", o.lr}, {"beta1", o.beta1}, {"beta2", o.beta2}, {"eps", o.eps}, {"step", step}, {"parameters", names}};
}

template <class T>
long long Checkpoint::get_optimizer(const std::string& prefix, Adam<T>& adam) const {
  if (!meta.contains(prefix)) throw CheckpointError(source_ + ": has no optimizer state '" + prefix + "'");
  try {
    const auto& m = meta.at(prefix);
    adam.options() = AdamOptions{m.at("lr").get<double>(), m.at("beta1").get<double>(), m.at("beta2").get<double>(),
                                 m.at("eps").get<double>()};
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

std::string Checkpoint::serialize() const {
  nlohmann::ordered_json header;
  header["meta"] = meta;
  header["tensors"] = nlohmann::ordered_json::array();
  std::size_t offset = 0;
  for (const auto& t : tensors_) {
    header["tensors"].push_back({{"name", t.name}, {"dtype", t.dtype}, {"shape", t.shape},
                                 {"offset", offset}, {"bytes", t.bytes.size()}});
    offset += t.bytes.size();
  }
  const std::string json = header.dump();
  std::string out(kCheckpointMagic, 8);
  append_le<std::uint32_t>(out, kCheckpointVersion);
  append_le<std::uint64_t>(out, json.size());
  out += json;
  out.reserve(out.size() + offset + 4);
  for (const auto& t : tensors_) out.append(reinterpret_cast<const char*>(t.bytes.data()), t.bytes.size());
  append_le<std::uint32_t>(out, crc32(out.data(), out.size()));
  return out;
}

void Checkpoint::save(const std::string& path) const { write_file_atomic(path, serialize()); }

Checkpoint Checkpoint::load(const std::string& path) {
  std::string bytes;
  try {
    bytes = read_text_file(path);
  } catch (const std::exception& e) {
    throw CheckpointError(path + ": " + e.what());
  }
  return parse(bytes, path);
}

Checkpoint Checkpoint::parse(const std::string& bytes, const std::string& source) {
  auto fail = [&](const std::string& what) -> CheckpointError { return CheckpointError(source + ": " + what); };
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kCheckpointMagic, 8) != 0)
    throw fail("not a strider checkpoint (wrong magic); pass a .ckpt written by motion-train");
  if (bytes.size() < 24) throw fail("truncated checkpoint (" + std::to_string(bytes.size()) + " bytes); re-create it");
  const auto version = read_le<std::uint32_t>(bytes, 8);
  if (version > kCheckpointVersion)
    throw fail("checkpoint format " + std::to_string(version) + " is newer than this build reads (format " +
               std::to_string(kCheckpointVersion) + "); upgrade strider");
  if (version == 0) throw fail("invalid checkpoint format 0");
  const std::size_t body = bytes.size() - 4;
  const auto stored_crc = read_le<std::uint32_t>(bytes, body);
  if (crc32(bytes.data(), body) != stored_crc)
    throw fail("CRC mismatch: the file is truncated or corrupted; re-create it or restore a copy");
  const auto header_len = read_le<std::uint64_t>(bytes, 12);
  if (header_len > body - 20) throw fail("header length exceeds the file; the file is corrupted");
  nlohmann::ordered_json header;
  try {
    header = nlohmann::ordered_json::parse(bytes.begin() + 20, bytes.begin() + 20 + std::ptrdiff_t(header_len));
  } catch (const std::exception& e) {
    throw fail(std::string("bad JSON header: ") + e.what());
  }
  Checkpoint ck;
  ck.source_ = source;
  const std::size_t data_start = 20 + std::size_t(header_len);
  const std::size_t data_size = body - data_start;
  try {
    ck.meta = header.at("meta");
    for (const auto& entry : header.at("tensors")) {
      NamedTensor t;
      t.name = entry.at("name").get<std::string>();
      t.dtype = entry.at("dtype").get<std::string>();
      t.shape = entry.at("shape").get<std::vector<std::int64_t>>();
      const auto offset = entry.at("offset").get<std::uint64_t>();
      const auto size = entry.at("bytes").get<std::uint64_t>();
      const std::size_t width = dtype_size(t.dtype);
      if (width == 0) throw fail("tensor '" + t.name + "' has unknown dtype '" + t.dtype + "'");
      std::uint64_t count = 1;
      for (auto d : t.shape) {
        if (d < 0 || (d > 0 && count > (std::uint64_t(1) << 40) / std::uint64_t(d)))
          throw fail("tensor '" + t.name + "' has a bad shape " + shape_text(t.shape));
        count *= std::uint64_t(d);
      }
      if (count * width != size || offset > data_size || size > data_size - offset)
        throw fail("tensor '" + t.name + "' does not fit its shape or the file");
      t.bytes.assign(bytes.begin() + std::ptrdiff_t(data_start + offset),
                     bytes.begin() + std::ptrdiff_t(data_start + offset + size));
      ck.tensors_.push_back(std::move(t));
    }
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("bad header: ") + e.what());
  }
  return ck;
}

template std::vector<float> Checkpoint::values<float>(const std::string&, const std::vector<std::int64_t>&) const;
template std::vector<double> Checkpoint::values<double>(const std::string&, const std::vector<std::int64_t>&) const;
template void Checkpoint::put_parameters<float>(const std::vector<Parameter<float>*>&);
template void Checkpoint::put_parameters<double>(const std::vector<Parameter<double>*>&);
template void Checkpoint::get_parameters<float>(const std::vector<Parameter<float>*>&) const;
template void Checkpoint::get_parameters<double>(const std::vector<Parameter<double>*>&) const;
template void Checkpoint::put_optimizer<float>(const std::string&, const Adam<float>&, long long);
template void Checkpoint::put_optimizer<double>(const std::string&, const Adam<double>&, long long);
template long long Checkpoint::get_optimizer<float>(const std::string&, Adam<float>&) const;
template long long Checkpoint::get_optimizer<double>(const std::string&, Adam<double>&) const;

}  // namespace strider::nn
