// Animated WebP through libwebp's WebPAnimEncoder, lossless, so figure colours stay exact.
#include <webp/encode.h>
#include <webp/mux.h>

#include <cmath>
#include <stdexcept>

#include "encode.h"

namespace strider::render {

namespace {

WebPAnimEncoder* encoder(void* p) { return static_cast<WebPAnimEncoder*>(p); }

std::uint32_t argb(Rgb c) {
  const auto b = [](double v) { return std::uint32_t(std::lround(v * 255)) & 0xFF; };
  return 0xFF000000u | b(c.r) << 16 | b(c.g) << 8 | b(c.b);
}

}  // namespace

WebpEncoder::WebpEncoder(int width, int height, Rgb background) : width_(width), height_(height) {
  WebPAnimEncoderOptions options;
  if (!WebPAnimEncoderOptionsInit(&options))
    throw std::runtime_error("libwebp's animation encoder does not match its headers");
  options.anim_params.loop_count = 0;  // forever
  options.anim_params.bgcolor = argb(background);
  options.minimize_size = 0;
  options.allow_mixed = 0;
  encoder_ = WebPAnimEncoderNew(width, height, &options);
  if (!encoder_) throw std::runtime_error("libwebp cannot start an animation (out of memory?)");
}

WebpEncoder::~WebpEncoder() { WebPAnimEncoderDelete(encoder(encoder_)); }

void WebpEncoder::add(const std::uint8_t* rgb, int timestamp_ms) {
  WebPConfig config;
  // Level 1 of 9: a 10 s, three-take preview takes 2.2 MB, against 4.4 MB at level 0 (no faster)
  // and 1.9 MB at level 2 (1.5 times the CPU time).
  if (!WebPConfigInit(&config) || !WebPConfigLosslessPreset(&config, 1))
    throw std::runtime_error("libwebp cannot set up lossless encoding");
  WebPPicture picture;
  if (!WebPPictureInit(&picture)) throw std::runtime_error("libwebp cannot make a picture");
  picture.use_argb = 1;
  picture.width = width_;
  picture.height = height_;
  if (!WebPPictureImportRGB(&picture, rgb, 3 * width_)) {
    WebPPictureFree(&picture);
    throw std::runtime_error("libwebp cannot take a frame (out of memory?)");
  }
  const int ok = WebPAnimEncoderAdd(encoder(encoder_), &picture, timestamp_ms, &config);
  WebPPictureFree(&picture);
  if (!ok)
    throw std::runtime_error(std::string("libwebp cannot encode a frame: ") +
                             WebPAnimEncoderGetError(encoder(encoder_)));
}

std::string WebpEncoder::finish(int end_ms) {
  if (!WebPAnimEncoderAdd(encoder(encoder_), nullptr, end_ms, nullptr))
    throw std::runtime_error(std::string("libwebp cannot end the animation: ") +
                             WebPAnimEncoderGetError(encoder(encoder_)));
  WebPData data;
  WebPDataInit(&data);
  if (!WebPAnimEncoderAssemble(encoder(encoder_), &data))
    throw std::runtime_error(std::string("libwebp cannot assemble the animation: ") +
                             WebPAnimEncoderGetError(encoder(encoder_)));
  std::string bytes(reinterpret_cast<const char*>(data.bytes), data.size);
  WebPDataClear(&data);
  return bytes;
}

}  // namespace strider::render
