#pragma once
// Checkpoint files: named tensors with a JSON header, checked by a CRC.
//
// Format 1, little-endian:
//   8 bytes  magic "STRIDRNN"
//   u32      format version (1)
//   u64      header length H
//   H bytes  JSON: {"meta": {...}, "tensors": [{"name", "dtype" ("f32"|"f64"), "shape", "offset",
//            "bytes"}, ...]}; offsets count from the start of the data block
//   data     the tensors' bytes, in header order
//   u32      CRC-32 of every byte before it
// Files are written to a temporary file and renamed. Every failure to load is a
// CheckpointError whose message starts with the file name and says what to do.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/nn/adam.h"
#include "strider/nn/tensor.h"

namespace strider::nn {

inline constexpr char kCheckpointMagic[8] = {'S', 'T', 'R', 'I', 'D', 'R', 'N', 'N'};
inline constexpr std::uint32_t kCheckpointVersion = 1;

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct NamedTensor {
  std::string name;
  std::string dtype;  // "f32" or "f64"
  std::vector<std::int64_t> shape;
  std::vector<unsigned char> bytes;
  std::size_t count() const;
};

class Checkpoint {
 public:
  nlohmann::ordered_json meta = nlohmann::ordered_json::object();  // free-form: config, training state

  // Adds (or replaces) a tensor; the data size must match the shape.
  void put(const std::string& name, const std::vector<std::int64_t>& shape, const float* data);
  void put(const std::string& name, const std::vector<std::int64_t>& shape, const double* data);
  bool has(const std::string& name) const;
  const NamedTensor& tensor(const std::string& name) const;
  const std::vector<NamedTensor>& tensors() const { return tensors_; }
  // The tensor's values converted to T. Throws CheckpointError if missing or, when `shape` is
  // not empty, of another shape.
  template <class T>
  std::vector<T> values(const std::string& name, const std::vector<std::int64_t>& shape = {}) const;

  void save(const std::string& path) const;
  static Checkpoint load(const std::string& path);
  // Parses the bytes of a checkpoint file; `source` names it in errors.
  static Checkpoint parse(const std::string& bytes, const std::string& source);
  std::string serialize() const;

  // Stores every parameter's value under its name (shape from Parameter::shape).
  template <class T>
  void put_parameters(const std::vector<Parameter<T>*>& params);
  // Loads every parameter's value; throws if one is missing or has another shape.
  template <class T>
  void get_parameters(const std::vector<Parameter<T>*>& params) const;

  // Stores Adam's options and moments ("<prefix>.m.<name>", "<prefix>.v.<name>", and
  // meta[prefix] with the options and `step`, the number of the last step taken).
  template <class T>
  void put_optimizer(const std::string& prefix, const Adam<T>& adam, long long step);
  // Restores them into `adam` and returns the stored step, so training resumes with step + 1.
  template <class T>
  long long get_optimizer(const std::string& prefix, Adam<T>& adam) const;

 private:
  std::string source_ = "<checkpoint>";
  std::vector<NamedTensor> tensors_;
  NamedTensor& slot(const std::string& name);
};

}  // namespace strider::nn
