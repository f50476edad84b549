#include "strider/motion/edit.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "strider/common/random.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {

quat rotation_from_row(const BvhJoint& j, const double* row) {
  return local_transform(j, row).rotation;
}

}  // namespace

double source_frame_time(const BvhDocument& doc) {
  const double rate = 1.0 / doc.frame_time;
  const double whole = std::round(rate);
  return (whole >= 1 && std::fabs(rate - whole) <= 1e-4 * whole) ? 1.0 / whole : doc.frame_time;
}

namespace {
std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}
}  // namespace

BvhDocument resample(const BvhDocument& doc, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument("frame rate must be positive");
  if (fps > kMaxFps)
    throw std::invalid_argument("frame rate " + short_number(fps) + " is above the " +
                                std::to_string(int(kMaxFps)) + " fps limit");
  if (doc.frame_count == 0)
    throw std::invalid_argument("cannot resample a document without frames");
  const double dt = source_frame_time(doc);
  const double duration = (doc.frame_count - 1) * dt;
  const double frames = std::floor(duration * fps + 1e-6) + 1;
  if (!(frames * std::max(doc.channel_count, 1) <= double(kMaxResampleValues)))
    throw std::invalid_argument("resampling to " + short_number(fps) + " fps would make " +
                                std::to_string((long long)std::min(frames, 9e18)) +
                                " frames, more than the limit of " +
                                std::to_string(kMaxResampleValues) + " motion values");
  BvhDocument out = doc;
  const long long count = static_cast<long long>(frames);
  out.frame_count = static_cast<int>(count);
  out.frame_time = 1.0 / fps;
  out.motion.assign(static_cast<std::size_t>(count) * doc.channel_count, 0.0);

  std::vector<std::vector<int>> rot(doc.joints.size());
  for (std::size_t j = 0; j < doc.joints.size(); ++j) rot[j] = rotation_channels(doc.joints[j]);

  for (int m = 0; m < out.frame_count; ++m) {
    const double s = (m / fps) / dt;
    int i = static_cast<int>(std::floor(s + 1e-6));
    double a = s - i;
    if (i >= doc.frame_count - 1) {
      i = doc.frame_count - 1;
      a = 0;
    }
    if (std::fabs(a) < 1e-6) a = 0;
    double* dst = out.frame(m);
    const double* r0 = doc.frame(i);
    if (a == 0) {
      std::copy(r0, r0 + doc.channel_count, dst);
      continue;
    }
    const double* r1 = doc.frame(i + 1);
    for (int c = 0; c < doc.channel_count; ++c) dst[c] = r0[c] + (r1[c] - r0[c]) * a;
    for (std::size_t j = 0; j < doc.joints.size(); ++j) {
      const BvhJoint& joint = doc.joints[j];
      if (rot[j].size() != 3) continue;  // fewer axes cannot hold a general rotation: keep lerp
      const quat q = slerp(rotation_from_row(joint, r0), rotation_from_row(joint, r1), a);
      // Angles near the preceding source frame's: a source curve that wraps (179 -> -179)
      // keeps its own spelling instead of being interpolated through 0.
      set_local_rotation(joint, dst, q, r0);
    }
  }
  return out;
}

BvhDocument at_frame_rate(const BvhDocument& doc, double fps) {
  return std::abs(doc.frame_rate() - fps) < 1e-6 * fps ? doc : resample(doc, fps);
}

std::vector<std::string> counterpart_names(const std::string& name) {
  std::vector<std::string> out;
  static const std::pair<const char*, const char*> words[] = {
      {"Left", "Right"}, {"left", "right"}, {"LEFT", "RIGHT"}};
  for (const auto& [l, r] : words) {
    for (int side = 0; side < 2; ++side) {
      const std::string from = side ? r : l, to = side ? l : r;
      const auto pos = name.find(from);
      if (pos != std::string::npos)
        out.push_back(name.substr(0, pos) + to + name.substr(pos + from.size()));
    }
  }
  auto swap_letter = [](char c) {
    switch (c) {
      case 'L':
        return 'R';
      case 'R':
        return 'L';
      case 'l':
        return 'r';
      case 'r':
        return 'l';
      default:
        return '\0';
    }
  };
  // A swapped first or last letter ("LHip", "lhand", "Hand_L", "HandR"); mirror_pairs only
  // accepts a candidate that names an existing joint which names this one back.
  const std::size_t n = name.size();
  if (n >= 2) {
    if (const char s = swap_letter(name[0])) out.push_back(s + name.substr(1));
    if (const char t = swap_letter(name[n - 1])) out.push_back(name.substr(0, n - 1) + t);
  }
  return out;
}

std::vector<int> mirror_pairs(const BvhDocument& doc) {
  const int n = static_cast<int>(doc.joints.size());
  std::vector<int> pair(n);
  for (int j = 0; j < n; ++j) pair[j] = j;
  for (int j = 0; j < n; ++j) {
    if (doc.joints[j].end_site) continue;
    for (const auto& candidate : counterpart_names(doc.joints[j].name)) {
      const int k = doc.find_joint(candidate);
      if (k >= 0 && k != j) {
        pair[j] = k;
        break;
      }
    }
  }
  // Make the relation symmetric: a pairing counts only when both sides agree.
  for (int j = 0; j < n; ++j)
    if (pair[pair[j]] != j) pair[j] = j;
  // End Sites: the k-th End Site of a joint pairs with the k-th End Site of its counterpart.
  std::vector<std::vector<int>> sites(n);
  for (int j = 0; j < n; ++j)
    if (doc.joints[j].end_site) sites[doc.joints[j].parent].push_back(j);
  for (int j = 0; j < n; ++j) {
    const int other = pair[j];
    if (other == j || sites[j].size() != sites[other].size()) continue;
    for (std::size_t k = 0; k < sites[j].size(); ++k) pair[sites[j][k]] = sites[other][k];
  }
  return pair;
}

BvhDocument mirror(const BvhDocument& doc) {
  const auto pair = mirror_pairs(doc);
  BvhDocument out = doc;
  const std::size_t n = doc.joints.size();
  for (std::size_t j = 0; j < n; ++j) {
    const vec3 o = doc.joints[pair[j]].offset;
    out.joints[j].offset = {-o.x, o.y, o.z};
  }
  // Reflection S = diag(-1, 1, 1): S R_x(a) S = R_x(a), S R_y(b) S = R_y(-b), S R_z(c) S = R_z(-c),
  // and S t = (-x, y, z). So with identical channel layouts a value maps by a sign alone.
  auto mirrored_sign = [](Channel c) {
    return (c == Channel::Xposition || c == Channel::Yrotation || c == Channel::Zrotation) ? -1.0
                                                                                           : 1.0;
  };
  for (int f = 0; f < doc.frame_count; ++f) {
    const double* src = doc.frame(f);
    double* dst = out.frame(f);
    for (std::size_t j = 0; j < n; ++j) {
      const BvhJoint& to = doc.joints[j];
      const BvhJoint& from = doc.joints[pair[j]];
      if (to.channels.empty()) continue;
      if (to.channels == from.channels) {
        for (std::size_t c = 0; c < to.channels.size(); ++c)
          dst[to.first_channel + c] = mirrored_sign(to.channels[c]) * src[from.first_channel + c];
        continue;
      }
      // Different layouts: go through the transform and write it in `to`'s layout.
      const Transform t = local_transform(from, src);
      const vec3 p{-t.translation.x, t.translation.y, t.translation.z};
      const quat q{t.rotation.w, t.rotation.x, -t.rotation.y, -t.rotation.z};
      set_local_rotation(to, dst, q, f > 0 ? out.frame(f - 1) : nullptr);
      set_local_translation(to, dst, p);
    }
  }
  return out;
}

BvhDocument trim(const BvhDocument& doc, int begin, int end) {
  if (begin < 0 || end > doc.frame_count || begin >= end)
    throw std::invalid_argument("frame range " + std::to_string(begin) + ":" + std::to_string(end) +
                                " is empty or outside 0:" + std::to_string(doc.frame_count));
  BvhDocument out = doc;
  out.frame_count = end - begin;
  const auto c = static_cast<std::size_t>(doc.channel_count);
  out.motion.assign(doc.motion.begin() + static_cast<std::ptrdiff_t>(begin * c),
                    doc.motion.begin() + static_cast<std::ptrdiff_t>(end * c));
  return out;
}

FrameRange parse_frame_range(const std::string& text, int frame_count) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
    throw std::invalid_argument("frame range '" + text + "' is not of the form A:B");
  auto parse_side = [&](std::string_view s, int fallback) {
    if (s.empty()) return fallback;
    long long v = 0;
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size() || v < -1000000000LL || v > 1000000000LL)
      throw std::invalid_argument("frame range '" + text + "': '" + std::string(s) +
                                  "' is not an integer in [-1000000000, 1000000000]");
    if (v < 0) v += frame_count;
    return static_cast<int>(v);
  };
  const std::string_view all(text);
  FrameRange r{parse_side(all.substr(0, colon), 0), parse_side(all.substr(colon + 1), frame_count)};
  if (r.begin < 0 || r.end > frame_count || r.begin >= r.end)
    throw std::invalid_argument("frame range '" + text +
                                "' is empty or outside 0:" + std::to_string(frame_count));
  return r;
}

namespace {
// scale_joint_lengths, with `what` ("scaling by 2") opening the message of a length too large.
void scale_nodes(BvhDocument& doc, const std::vector<double>& factors, const std::string& what) {
  if (factors.size() != doc.joints.size())
    throw std::invalid_argument("scale_joint_lengths: " + std::to_string(factors.size()) +
                                " factors for " + std::to_string(doc.joints.size()) + " nodes");
  for (double f : factors)
    if (!std::isfinite(f) || f <= 0)
      throw std::invalid_argument("the scale factor must be finite and positive");
  double largest = 0;
  for (std::size_t k = 0; k < doc.joints.size(); ++k) {
    const vec3& o = doc.joints[k].offset;
    largest = std::max({largest, factors[k] * std::abs(o.x), factors[k] * std::abs(o.y),
                        factors[k] * std::abs(o.z)});
  }
  for (int f = 0; f < doc.frame_count; ++f) {
    const double* row = doc.frame(f);
    for (std::size_t k = 0; k < doc.joints.size(); ++k) {
      const BvhJoint& j = doc.joints[k];
      for (std::size_t c = 0; c < j.channels.size(); ++c)
        if (is_position(j.channels[c]))
          largest = std::max(largest, factors[k] * std::abs(row[j.first_channel + c]));
    }
  }
  if (!(largest <= kMaxCoordinate))
    throw std::invalid_argument(what + " makes a length of " + short_number(largest) +
                                ", more than the " + short_number(kMaxCoordinate) +
                                " file units a take may hold");
  for (std::size_t k = 0; k < doc.joints.size(); ++k)
    doc.joints[k].offset = doc.joints[k].offset * factors[k];
  for (int f = 0; f < doc.frame_count; ++f) {
    double* row = doc.frame(f);
    for (std::size_t k = 0; k < doc.joints.size(); ++k) {
      const BvhJoint& j = doc.joints[k];
      for (std::size_t c = 0; c < j.channels.size(); ++c)
        if (is_position(j.channels[c])) row[j.first_channel + c] *= factors[k];
    }
  }
}
}  // namespace

void scale_lengths(BvhDocument& doc, double factor) {
  if (!std::isfinite(factor) || factor <= 0)
    throw std::invalid_argument("the scale factor must be finite and positive");
  scale_nodes(doc, std::vector<double>(doc.joints.size(), factor),
              "scaling by " + short_number(factor));
}

void scale_joint_lengths(BvhDocument& doc, const std::vector<double>& factors) {
  scale_nodes(doc, factors, "scaling the bones");
}

BvhDocument smooth_rotations(const BvhDocument& doc, double sigma_frames, double outlier_factor) {
  if (!std::isfinite(sigma_frames) || sigma_frames < 0 || sigma_frames > 1000 ||
      !std::isfinite(outlier_factor) || outlier_factor <= 0)
    throw std::invalid_argument(
        "smooth_rotations needs a sigma in [0, 1000] frames and a positive outlier factor");
  BvhDocument out = doc;
  const int N = doc.frame_count;
  if (sigma_frames == 0 || N < 2) return out;
  const int reach = int(std::ceil(4 * sigma_frames));
  std::vector<double> kernel(std::size_t(reach) + 1);
  for (int d = 0; d <= reach; ++d)
    kernel[std::size_t(d)] = std::exp(-0.5 * d * d / (sigma_frames * sigma_frames));
  const auto frames = static_cast<std::size_t>(N);
  std::vector<quat> q(frames), smooth(frames);
  std::vector<double> deviation(frames), sorted;
  std::vector<bool> inlier(frames);
  // The normalised, kernel-weighted quaternion mean around each frame over the inliers (the
  // frame itself when no inlier is in reach).
  auto average = [&](std::vector<quat>& into) {
    for (int t = 0; t < N; ++t) {
      quat sum{0, 0, 0, 0};
      for (int u = std::max(0, t - reach); u <= std::min(N - 1, t + reach); ++u) {
        if (!inlier[std::size_t(u)]) continue;
        const double g = kernel[std::size_t(std::abs(u - t))];
        const quat& x = q[std::size_t(u)];
        sum = {sum.w + g * x.w, sum.x + g * x.x, sum.y + g * x.y, sum.z + g * x.z};
      }
      into[std::size_t(t)] = dot(sum, sum) > 1e-24 ? normalize(sum) : q[std::size_t(t)];
    }
  };
  for (std::size_t j = 0; j < doc.joints.size(); ++j) {
    const BvhJoint& joint = doc.joints[j];
    if (rotation_channels(joint).size() != 3) continue;
    for (int t = 0; t < N; ++t) {
      q[std::size_t(t)] = rotation_from_row(joint, doc.frame(t));
      if (t > 0 && dot(q[std::size_t(t)], q[std::size_t(t) - 1]) < 0)
        q[std::size_t(t)] = {-q[std::size_t(t)].w, -q[std::size_t(t)].x, -q[std::size_t(t)].y,
                             -q[std::size_t(t)].z};
    }
    std::fill(inlier.begin(), inlier.end(), true);
    average(smooth);
    for (int t = 0; t < N; ++t)
      deviation[std::size_t(t)] = angle_of(conjugate(smooth[std::size_t(t)]) * q[std::size_t(t)]);
    sorted = deviation;
    std::nth_element(sorted.begin(), sorted.begin() + N / 2, sorted.end());
    const double limit = std::max(outlier_factor * sorted[std::size_t(N / 2)], deg_to_rad(1));
    for (int t = 0; t < N; ++t) inlier[std::size_t(t)] = deviation[std::size_t(t)] <= limit;
    average(smooth);
    for (int t = 0; t < N; ++t)
      set_local_rotation(joint, out.frame(t), smooth[std::size_t(t)], doc.frame(t));
  }
  return out;
}

void check_corruption(const Corruption& c) {
  if (!std::isfinite(c.noise_degrees) || c.noise_degrees < 0 || c.noise_degrees > 1e6 ||
      !std::isfinite(c.spike_degrees) || c.spike_degrees < 0 || c.spike_degrees > 1e6 ||
      !(c.spike_share >= 0 && c.spike_share <= 1))
    throw std::invalid_argument(
        "corruption needs finite noise and spike degrees in [0, 1e6] and a spike share in [0, 1]");
}

BvhDocument corrupt(const BvhDocument& doc, const Corruption& c) {
  check_corruption(c);
  BvhDocument out = doc;
  SplitMix64 rng(c.seed);  // a stream fixed by its definition on every machine
  std::vector<int>
      rotating;  // the joints corrupted: with rotation channels, the root only if asked
  for (std::size_t j = 0; j < doc.joints.size(); ++j)
    if (!rotation_channels(doc.joints[j]).empty() && (c.root || doc.joints[j].parent >= 0))
      rotating.push_back(int(j));
  for (int f = 0; f < out.frame_count; ++f)
    for (int j : rotating)
      for (int ch : rotation_channels(out.joints[std::size_t(j)]))
        out.frame(f)[out.joints[std::size_t(j)].first_channel + ch] +=
            c.noise_degrees * rng.normal();
  if (rotating.empty() || out.frame_count == 0) return out;
  const int spikes = std::min(out.frame_count, int(std::lround(c.spike_share * out.frame_count)));
  std::vector<int> frames(std::size_t(out.frame_count));
  for (int f = 0; f < out.frame_count; ++f) frames[std::size_t(f)] = f;
  for (int i = 0; i < spikes; ++i) {  // a partial Fisher-Yates shuffle: distinct frames
    std::swap(frames[std::size_t(i)],
              frames[std::size_t(i) + rng.below(std::uint64_t(out.frame_count - i))]);
    const BvhJoint& joint = out.joints[std::size_t(rotating[rng.below(rotating.size())])];
    for (int ch : rotation_channels(joint)) {
      const double sign = rng.below(2) ? 1.0 : -1.0;
      out.frame(frames[std::size_t(i)])[joint.first_channel + ch] += sign * c.spike_degrees;
    }
  }
  return out;
}

quat up_axis_rotation(SignedAxis from, SignedAxis to) {
  if (from == to) return {};
  if (from.axis == to.axis) {
    const int other = from.axis == 0 ? 1 : 0;
    return quat_from_axis(other, kPi);
  }
  const vec3 a = cross(direction(from), direction(to));
  const double h = std::sqrt(0.5);
  return {h, a.x * h, a.y * h, a.z * h};
}

BvhDocument change_up_axis(const BvhDocument& doc, SignedAxis from, SignedAxis to) {
  BvhDocument out = doc;
  if (from == to) return out;
  const quat r = up_axis_rotation(from, to);
  const quat ri = conjugate(r);
  // The turn as a signed permutation: axis a goes to axis perm[a] with sign sgn[a].
  std::array<int, 3> perm{};
  std::array<double, 3> sgn{};
  for (int a = 0; a < 3; ++a) {
    vec3 e;
    at(e, a) = 1;
    const vec3 t = rotate(r, e);
    for (int b = 0; b < 3; ++b)
      if (std::fabs(at(t, b)) > 0.5) {
        perm[std::size_t(a)] = b;
        sgn[std::size_t(a)] = at(t, b) > 0 ? 1 : -1;
      }
  }
  auto turn = [&](vec3 v) {
    vec3 o;
    for (int a = 0; a < 3; ++a) at(o, perm[std::size_t(a)]) = sgn[std::size_t(a)] * at(v, a);
    return o;
  };
  for (auto& j : out.joints) j.offset = turn(j.offset);
  std::vector<std::vector<int>> rot(doc.joints.size());
  for (std::size_t k = 0; k < doc.joints.size(); ++k) {
    const BvhJoint& j = doc.joints[k];
    rot[k] = rotation_channels(j);
    std::array<bool, 3> pos_axes{};
    int positions = 0;
    for (Channel c : j.channels)
      if (is_position(c)) {
        pos_axes[std::size_t(axis_of(c))] = true;
        ++positions;
      }
    for (int a = 0; a < 3; ++a)
      if (pos_axes[std::size_t(a)] && !pos_axes[std::size_t(perm[std::size_t(a)])])
        throw std::invalid_argument("joint '" + j.name +
                                    "': its position channels cannot hold the turned values");
    if (!rot[k].empty() && rot[k].size() != 3)
      throw std::invalid_argument("joint '" + j.name + "' has " + std::to_string(rot[k].size()) +
                                  " rotation channels; turning it needs 3");
  }
  for (int f = 0; f < doc.frame_count; ++f) {
    const double* src = doc.frame(f);
    double* dst = out.frame(f);
    for (std::size_t k = 0; k < doc.joints.size(); ++k) {
      const BvhJoint& j = doc.joints[k];
      if (j.channels.empty()) continue;
      const Transform t = local_transform(j, src);
      set_local_translation(out.joints[k], dst, turn(t.translation));
      if (rot[k].size() == 3)
        set_local_rotation(out.joints[k], dst, r * t.rotation * ri, f > 0 ? out.frame(f - 1) : src);
    }
  }
  return out;
}

BvhDocument convert_up_and_units(const BvhDocument& doc, const std::string& source,
                                 std::optional<SignedAxis> up,
                                 std::optional<double> metres_per_unit) {
  if (metres_per_unit && !(*metres_per_unit > 0 && std::isfinite(*metres_per_unit)))
    throw std::invalid_argument("metres per unit must be positive");
  HumanoidMap map;
  try {
    map = detect_humanoid(doc, source);
  } catch (const HumanoidError& e) {
    throw HumanoidError(std::string(e.what()) +
                        " (--up and --units need the file's own up axis and unit)");
  }
  BvhDocument out = up ? change_up_axis(doc, map.up, *up) : doc;
  if (metres_per_unit) scale_lengths(out, map.metres_per_unit / *metres_per_unit);
  return out;
}

}  // namespace strider::motion
