#include "strider/common/tensor_file.h"

#include <algorithm>

#include <cstring>

#include "strider/common/fileio.h"

namespace strider {

namespace {

template <class U>
void append_le(std::string& out, U v) {
  for (std::size_t i = 0; i < sizeof(U); ++i) out += char((std::uint64_t(v) >> (8 * i)) & 0xff);
}
template <class U>
U read_le(const std::string& in, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i)
    v |= std::uint64_t(static_cast<unsigned char>(in[at + i])) << (8 * i);
  return U(v);
}

std::size_t dtype_size(const std::string& dtype) {
  return dtype == "f32" ? 4 : dtype == "f64" ? 8 : 0;
}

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

NamedTensor& TensorFile::slot(const std::string& name) {
  for (auto& t : tensors_)
    if (t.name == name) return t;
  tensors_.push_back({name, "", {}, {}});
  return tensors_.back();
}

namespace {
template <class U>
void fill(NamedTensor& t, const char* dtype, const std::vector<std::int64_t>& shape,
          const U* data) {
  t.dtype = dtype;
  t.shape = shape;
  t.bytes.resize(t.count() * sizeof(U));
  std::memcpy(t.bytes.data(), data, t.bytes.size());
}
}  // namespace

void TensorFile::put(const std::string& name, const std::vector<std::int64_t>& shape,
                     const float* data) {
  fill(slot(name), "f32", shape, data);
}

void TensorFile::put(const std::string& name, const std::vector<std::int64_t>& shape,
                     const double* data) {
  fill(slot(name), "f64", shape, data);
}

std::size_t TensorFile::erase_prefix(const std::string& prefix) {
  const auto before = tensors_.size();
  tensors_.erase(std::remove_if(tensors_.begin(), tensors_.end(),
                                [&](const NamedTensor& t) { return t.name.rfind(prefix, 0) == 0; }),
                 tensors_.end());
  return before - tensors_.size();
}

bool TensorFile::has(const std::string& name) const {
  for (const auto& t : tensors_)
    if (t.name == name) return true;
  return false;
}

const NamedTensor& TensorFile::tensor(const std::string& name) const {
  for (const auto& t : tensors_)
    if (t.name == name) return t;
  throw TensorFileError(source_ + ": has no tensor '" + name +
                        "' (was it written by another kind of model?)");
}

template <class T>
std::vector<T> TensorFile::values(const std::string& name,
                                  const std::vector<std::int64_t>& shape) const {
  const NamedTensor& t = tensor(name);
  if (!shape.empty() && shape != t.shape)
    throw TensorFileError(source_ + ": tensor '" + name + "' has shape " + shape_text(t.shape) +
                          ", expected " + shape_text(shape) + " (the model configuration differs)");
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

std::string TensorFile::serialize() const {
  nlohmann::ordered_json header;
  header["meta"] = meta;
  header["tensors"] = nlohmann::ordered_json::array();
  std::size_t offset = 0;
  for (const auto& t : tensors_) {
    header["tensors"].push_back({{"name", t.name},
                                 {"dtype", t.dtype},
                                 {"shape", t.shape},
                                 {"offset", offset},
                                 {"bytes", t.bytes.size()}});
    offset += t.bytes.size();
  }
  const std::string json = json_text(header);
  std::string out(kind_.magic, 8);
  append_le<std::uint32_t>(out, kind_.version);
  append_le<std::uint64_t>(out, json.size());
  out += json;
  out.reserve(out.size() + offset + 4);
  for (const auto& t : tensors_)
    out.append(reinterpret_cast<const char*>(t.bytes.data()), t.bytes.size());
  append_le<std::uint32_t>(out, crc32(out.data(), out.size()));
  return out;
}

void TensorFile::save(const std::string& path) const { write_file_atomic(path, serialize()); }

void TensorFile::load(const std::string& path) {
  std::string bytes;
  try {
    // The magic is checked on the first bytes, so a file of another kind is never read whole.
    bytes = read_text_file(path, kMaxInputBytes, [&](std::string_view head) {
      if (head.size() < 8 || std::memcmp(head.data(), kind_.magic, 8) != 0)
        throw TensorFileError(path + ": not a strider " + kind_.noun + " (wrong magic); " +
                              kind_.hint);
    });
  } catch (const TensorFileError&) {
    throw;
  } catch (const std::exception& e) {
    throw TensorFileError(path + ": " + e.what());
  }
  parse(bytes, path);
}

void TensorFile::parse(const std::string& bytes, const std::string& source) {
  auto fail = [&](const std::string& what) -> TensorFileError {
    return TensorFileError(source + ": " + what);
  };
  const std::string noun = kind_.noun;
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kind_.magic, 8) != 0)
    throw fail("not a strider " + noun + " (wrong magic); " + kind_.hint);
  if (bytes.size() < 24)
    throw fail("truncated " + noun + " (" + std::to_string(bytes.size()) + " bytes); re-create it");
  const auto version = read_le<std::uint32_t>(bytes, 8);
  if (version > kind_.version)
    throw fail(noun + " format " + std::to_string(version) +
               " is newer than this build reads (format " + std::to_string(kind_.version) +
               "); upgrade strider");
  if (version == 0) throw fail("invalid " + noun + " format 0");
  const std::size_t body = bytes.size() - 4;
  const auto stored_crc = read_le<std::uint32_t>(bytes, body);
  if (crc32(bytes.data(), body) != stored_crc)
    throw fail("CRC mismatch: the file is truncated or corrupted; re-create it or restore a copy");
  const auto header_len = read_le<std::uint64_t>(bytes, 12);
  if (header_len > body - 20) throw fail("header length exceeds the file; the file is corrupted");
  nlohmann::ordered_json header;
  try {
    header = parse_json<nlohmann::ordered_json>(std::string_view(bytes).substr(20, header_len));
  } catch (const std::exception& e) {
    throw fail(std::string("bad JSON header: ") + e.what());
  }
  source_ = source;
  tensors_.clear();
  const std::size_t data_start = 20 + std::size_t(header_len);
  const std::size_t data_size = body - data_start;
  try {
    meta = header.at("meta");
    std::uint64_t previous_end = 0;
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
      // The writer lays tensors out in header order without gaps; a range that starts before the
      // previous one ends would alias its bytes.
      if (offset < previous_end)
        throw fail("tensor '" + t.name + "' overlaps the previous tensor's bytes (offset " +
                   std::to_string(offset) + " < " + std::to_string(previous_end) +
                   "); the file is corrupted");
      previous_end = offset + size;
      t.bytes.assign(bytes.begin() + std::ptrdiff_t(data_start + offset),
                     bytes.begin() + std::ptrdiff_t(data_start + offset + size));
      tensors_.push_back(std::move(t));
    }
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("bad header: ") + e.what());
  }
}

template std::vector<float> TensorFile::values<float>(const std::string&,
                                                      const std::vector<std::int64_t>&) const;
template std::vector<double> TensorFile::values<double>(const std::string&,
                                                        const std::vector<std::int64_t>&) const;

}  // namespace strider
