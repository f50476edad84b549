#pragma once
// The classifier's descriptor and head arithmetic, shared by its inference (runtime/classify.cpp)
// and its training (offline/classifier_train.cpp). Private to libsynth.
#include <string>
#include <vector>

#include "strider/motion/features.h"
#include "strider/nn/modules.h"
#include "strider/synth/classify.h"

namespace strider::synth::classify_parts {

// Descriptors of a batch of normalised windows: per window, mean then std over the real hidden
// frames of each hidden unit. `mask` is batch x frames (input rate).
std::vector<std::vector<double>> descriptors(nn::Autoencoder<float>& encoder,
                                             const nn::Tensor<float>& x,
                                             const std::vector<float>& mask);

// Softmax probabilities of one head for a standardised descriptor.
std::vector<double> head(const std::vector<double>& w, const std::vector<double>& bias,
                         const std::vector<double>& d);

// A descriptor standardised by the classifier's descriptor mean and std.
std::vector<double> standardised(const Classifier& c, std::vector<double> d);

// The index of `s` in `v`, or -1.
int index_of(const std::vector<std::string>& v, const std::string& s);

// The index of the largest probability.
int argmax(const std::vector<double>& p);

// The window set's position channels replaced by `posture` (normalised, channels entries).
void paste_posture(nn::Tensor<float>& x, const std::vector<double>& posture,
                   const motion::FeatureLayout& layout);

}  // namespace strider::synth::classify_parts
