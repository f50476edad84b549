#pragma once
// Tensor files: named tensors with a JSON header, checked by a CRC. Checkpoints (libnn) and
// clip sets (libmotion) are both this container, each with its own magic.
//
// Format 1, little-endian:
//   8 bytes  magic (e.g. "STRIDRNN" for checkpoints, "STRIDRCL" for clip sets)
//   u32      format version (1)
//   u64      header length H
//   H bytes  JSON: {"meta": {...}, "tensors": [{"name", "dtype" ("f32"|"f64"), "shape", "offset",
//            "bytes"}, ...]}; offsets count from the start of the data block
//   data     the tensors' bytes, in header order
//   u32      CRC-32 of every byte before it
// Files are written to a temporary file and renamed. Every failure to load is a
// TensorFileError whose message starts with the file name and says what to do.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace strider {

class TensorFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What distinguishes one kind of tensor file from another, and how errors speak of it.
struct TensorFileKind {
  char magic[8];
  std::uint32_t version;  // the newest format this build reads and writes
  const char* noun;       // "checkpoint", "clip set"
  const char* hint;       // what to pass instead, for a wrong magic
};

struct NamedTensor {
  std::string name;
  std::string dtype;  // "f32" or "f64"
  std::vector<std::int64_t> shape;
  std::vector<unsigned char> bytes;
  std::size_t count() const;
};

class TensorFile {
 public:
  explicit TensorFile(const TensorFileKind& kind) : kind_(kind) {}
  nlohmann::ordered_json meta = nlohmann::ordered_json::object();  // free-form

  // Adds (or replaces) a tensor; the data size must match the shape.
  void put(const std::string& name, const std::vector<std::int64_t>& shape, const float* data);
  void put(const std::string& name, const std::vector<std::int64_t>& shape, const double* data);
  bool has(const std::string& name) const;
  // Removes every tensor whose name starts with `prefix`; returns how many.
  std::size_t erase_prefix(const std::string& prefix);
  const NamedTensor& tensor(const std::string& name) const;
  const std::vector<NamedTensor>& tensors() const { return tensors_; }
  // The tensor's values converted to T. Throws TensorFileError if missing or, when `shape` is
  // not empty, of another shape.
  template <class T>
  std::vector<T> values(const std::string& name, const std::vector<std::int64_t>& shape = {}) const;
  // The name used in error messages: the file loaded, or "<noun>" for one built in memory.
  const std::string& source() const { return source_; }

  std::string serialize() const;
  void save(const std::string& path) const;
  // Parses the bytes of a file of this kind; `source` names it in errors.
  void parse(const std::string& bytes, const std::string& source);
  void load(const std::string& path);

 protected:
  TensorFileKind kind_;
  std::string source_;
  std::vector<NamedTensor> tensors_;
  NamedTensor& slot(const std::string& name);
};

}  // namespace strider
