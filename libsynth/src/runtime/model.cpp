#include "strider/synth/model.h"

#include "strider/motion/profile.h"
#include "strider/nn/checkpoint.h"
#include "strider/synth/train_config.h"

namespace strider::synth {

using namespace strider::nn;

motion::Normalisation checkpoint_stats(const nn::Checkpoint& ck, int channels,
                                       const std::string& path) {
  if (ck.meta.value("channels", channels) != channels)
    throw std::runtime_error(path + ": its channels differ from the clip set's");
  motion::Normalisation stats;
  stats.mean = ck.values<double>("stats.mean", {channels});
  stats.std = ck.values<double>("stats.std", {channels});
  return stats;
}

std::unique_ptr<Model> load_model(const std::string& path, const std::string& profiles_dir) {
  const auto ck = Checkpoint::load(path);
  check_model_header(ck, path);
  try {
    const int format = ck.meta.value("model_format", 1);
    if (format > kModelFormat)
      throw TensorFileError(path + ": model format " + std::to_string(format) +
                            " is newer than this build reads (" + std::to_string(kModelFormat) +
                            "); use a newer strider");
    TrainConfig config;
    train_settings().read(config, ck.meta.at("config"), path + " (training config)");
    const int channels = ck.meta.at("channels").get<int>();
    auto model = std::make_unique<Model>(autoencoder_config(config, channels, true));
    model->source = path;
    model->meta = ck.meta;
    model->config = {config.validation_share, config.seed, config.threads};
    model->channels = channels;
    model->fps = ck.meta.at("fps").get<double>();
    model->window = ck.meta.at("window").get<int>();
    ck.get_parameters(model->autoencoder.parameters());
    model->autoencoder.set_frozen(true);
    if (ck.has("reg.conv1.weight")) {
      RegressorConfig rc;
      rc.hidden = model->hidden();
      rc.dropout = 0;
      // The regressor's last activation is ReLU as in the seed unless the model holds PReLU slopes.
      rc.activation = ck.has("reg.act.slope") ? Activation::PReLU : Activation::ReLU;
      model->regressor.emplace(rc);
      ck.get_parameters(model->regressor->parameters());
      for (auto* p : model->regressor->parameters()) p->frozen = true;
    }
    model->stats = checkpoint_stats(ck, channels, path);
    if (ck.meta.contains("profile_definition") && ck.meta["profile_definition"].is_object())
      model->profile =
          motion::profile_from_json(ck.meta["profile_definition"], path + " (profile)");
    else
      model->profile =
          motion::resolve_profile(ck.meta.at("profile").get<std::string>(), profiles_dir);
    if (model->profile.channels() != channels)
      throw std::runtime_error(path + ": the profile '" + model->profile.name +
                               "' does not give the model's " + std::to_string(channels) +
                               " channels");
    model->skeleton = ck.meta.value("skeleton", "");
    model->canonical_leg_length_m = ck.meta.value("canonical_leg_length_m", 0.0);
    const int H = model->hidden();
    if (ck.meta.contains("styles"))
      for (const auto& [style, windows] : ck.meta["styles"].items())
        model->styles[style] = ck.values<float>("style." + style, {H, H});
    if (ck.meta.contains("style_kinds"))
      for (const auto& [style, kinds] : ck.meta["style_kinds"].items())
        for (const auto& [kind, windows] : kinds.items())
          model->style_kinds[style][kind] =
              ck.values<float>("style_kind." + style + "." + kind, {H, H});
    if (ck.has("gait")) model->gait = motion::get_gait(ck);
    model->classifier = get_classifier(ck, H, channels);
    return model;
  } catch (const nlohmann::json::exception& e) {
    throw TensorFileError(path + ": bad model header: " + e.what());
  }
}

motion::SkeletonProfile profile_for_take(const Model& model, const motion::BvhDocument& doc,
                                         const std::string& source, const std::string& name_or_file,
                                         const std::string& profiles_dir) {
  return motion::profile_for_doc(
      doc, source, {name_or_file, profiles_dir, &model.profile, model.canonical_leg_length_m});
}

}  // namespace strider::synth
