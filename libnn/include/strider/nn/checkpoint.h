#pragma once
// Checkpoints: a tensor file (strider/common/tensor_file.h, format 1) with the magic
// "STRIDRNN", holding named parameters, optimizer state and a free-form JSON meta.
#include <string>
#include <vector>

#include "strider/common/tensor_file.h"
#include "strider/nn/adam.h"
#include "strider/nn/tensor.h"

namespace strider::nn {

inline constexpr TensorFileKind kCheckpointKind{{'S', 'T', 'R', 'I', 'D', 'R', 'N', 'N'},
                                                1,
                                                "checkpoint",
                                                "pass a .ckpt written by motion-train"};
using CheckpointError = TensorFileError;
using strider::NamedTensor;

class Checkpoint : public TensorFile {
 public:
  Checkpoint() : TensorFile(kCheckpointKind) { source_ = "<checkpoint>"; }
  static Checkpoint load(const std::string& path);
  // Parses the bytes of a checkpoint file; `source` names it in errors.
  static Checkpoint parse(const std::string& bytes, const std::string& source);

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
};

}  // namespace strider::nn
