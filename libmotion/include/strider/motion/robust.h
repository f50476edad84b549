#pragma once
// The robust keep of motion-repair (docs/design.md §5), free of any network: of the difference
// between a take's own joint positions and a smoother motion's (the manifold's), keep what is
// neither an outlier nor noise, on bone vectors as their parents carry them, and hold the feet
// that both plant. Positions are frames x joints, frame-major, in metres.
#include <vector>

#include "strider/common/settings.h"
#include "strider/motion/profile.h"
#include "strider/motion/rotation.h"

namespace strider::motion {

struct RobustOptions {
  // seconds: the Gaussian sigma of the kept residual's smooth part;
  double keep_sigma = 0.07;
  // the robust z (distance from the residual's running median over its per-joint median
  // distance) beyond which a joint's frame is an outlier and its input is dropped;
  double outlier_threshold = 4;
  // the multiple of the input's per-joint noise level (from fourth differences) below which
  // the residual's detail (what its smooth part leaves) is dropped as noise.
  double detail_threshold = 3;
  // the swing (second difference over a source frame, times the bone's length) without which a
  // bone vector's frame is no outlier, whatever its residual: about 20 degrees out and back;
  double outlier_turn = 0.35;
  // m/s: a foot the manifold plants is held (hold_planted) where its kept position, smoothed
  // over hold_sigma, moves slower than this; 0 holds nothing;
  double plant_speed = 0.8;
  // seconds: the Gaussian sigma of that smoothing and of the held position's average. Apart
  // from keep_sigma: a held foot wants the noise averaged away, a swinging hand its detail kept.
  double hold_sigma = 0.1;
  // seconds: a wider average of a held foot, taken where it lies within still_reach (metres) of
  // the hold_sigma one, fading out by twice that: it removes the slow wander that the chain's
  // smoothed noise leaves in a foot standing still, and leaves a pivoting foot to hold_sigma.
  double still_sigma = 0.5;
  double still_reach = 0.015;
};

// The settings table of the robust keep (settings.h): keep_sigma, outlier_threshold,
// detail_threshold, outlier_turn, plant_speed, hold_sigma, still_sigma and still_reach, merged
// at the top level of repair's (configs/repair.json).
const settings::Schema<RobustOptions>& robust_settings();

struct KeptInput {
  std::vector<vec3> positions;  // frames x joints, metres
  double outlier_share = 0, kept_residual_cm = 0;
  std::vector<double> widths;  // seconds: each point's smooth-part sigma, as chosen
};
// The robust method's blend (docs/design.md §5), per point j of `joints` on points (metres,
// frames x joints, frame-major) of the input and of the manifold's motion at `fps`; with
// `bone_vectors`, points 1.. are bone vectors (each point less its parent) and point 0 the hips:
// the residual r = input - manifold; its running median m over the 2 round(keep_sigma * fps) + 1
// frames about it (the window shifted inwards near the take's ends, not cut short); a frame is
// an outlier to the degree that |r - m| exceeds outlier_threshold times the point's median
// |r - m| (at least 5 mm), with weight w = min(1, (outlier_threshold * scale / |r - m|)^2) --
// for a bone vector only where the input's own second difference over `step` frames, at the
// frame or within `step` of it, exceeds outlier_turn times its mean length (a spike swings a
// bone out and back; a manifold that cannot follow fast smooth motion does not make one);
// the smooth part s = at each frame, the value there of a quadratic in time fitted to r by least
// squares with weights w times a Gaussian (which follows the residual's peaks where an average
// would flatten them; within 1.5 widths of a take's end blended towards the local line's value,
// by the share of the two fits' squared difference that the quadratic's extra noise does not
// explain: one-sided, a quadratic passes five times the noise), every fit reading r itself,
// its sigma for the point the one of 0.6, 0.8,
// 1, 1.3 or 1.7 times keep_sigma of least Stein's unbiased risk estimate over frames that are
// not outliers (sum w |r - s|^2 + 6 noise^2 step l_t, l_t the fit's own weight on r_t: a noisy
// point gets a wider fit, a fast one a narrower); its
// variation about its mean over the take scaled by the Wiener gain max(0, 1 - N / P), P its
// power and N the input noise's power through the fits (noise level squared times `step` times
// the fits' sums of squared weights); the detail d = r - s, shrunk towards zero by
// detail_threshold times the point's noise level (the median norm of the input's fourth
// difference over `step` frames at every step-th frame, / sqrt(70): frames at the model's rate
// between two source frames are interpolated and would read as less noisy) and weighted by w.
// Returns manifold + s + w * shrunk(d): the input itself where the manifold differs from it only
// smoothly and the input is not noisy (a constant residual is kept exactly), the manifold plus
// the input's smooth difference where a frame is a spike. Throws std::invalid_argument for sizes
// that do not match or fps, step or keep_sigma not positive.
KeptInput keep_input(const std::vector<vec3>& input, const std::vector<vec3>& manifold, int joints,
                     double fps, int step, const RobustOptions& options, bool bone_vectors = false);

// Bone vectors as their parent bone carries them (docs/design.md §5): `bones` and `reference`
// hold frames x joints vectors (point 0 the hips, each other point j its bone from
// parents[j]). A bone whose parent joint has a bone of its own (parents[parents[j]] >= 0) is
// turned back by the smallest rotation taking the reference's parent bone onto bones' parent
// bone, so that what a parent's turn does to its children is taken out of them: a rotation
// noise or a spike at one joint is then seen in that joint's bone alone, not in every bone
// below it. Other points, and those flagged in `as_is` (empty: none), are as they are. Throws
// std::invalid_argument for sizes that do not match (parents.size() is the joint count, as_is
// empty or as long; parents before children).
std::vector<vec3> relative_to_parents(const std::vector<vec3>& bones,
                                      const std::vector<vec3>& reference,
                                      const std::vector<int>& parents,
                                      const std::vector<char>& as_is = {});
// The inverse, parents first: each such bone turned by the smallest rotation from the
// reference's parent bone to the result's own parent bone. absolute_from_parents(
// relative_to_parents(b, m, p), m, p) is b (to rounding).
std::vector<vec3> absolute_from_parents(const std::vector<vec3>& relative,
                                        const std::vector<vec3>& reference,
                                        const std::vector<int>& parents,
                                        const std::vector<char>& as_is = {});

// Planted feet stay planted (docs/design.md §5). For each joint j with flags in planted[j]
// (one per frame; empty: not a foot), the frames held are those flagged whose position,
// smoothed by a Gaussian of hold_sigma seconds, moves slower than plant_speed. Each run of held
// frames takes a Gaussian average (sigma hold_sigma, over +-4 sigma) of the positions over the
// run alone (the noise gone, a slow drift kept), moved towards the wider one of still_sigma by
// min(1, max(0, 2 - distance / still_reach)) of their distance (a foot that stands still loses
// its slow wander too; still_reach 0: the narrow one alone), faded in and out linearly over
// half of hold_sigma where the contact begins and ends (not at the first and last frame of the
// take). With `partner` (empty, or one entry per flag list: the other point of j's foot, or -1),
// two partners move as one piece: in a frame where either is held, both move by the mean of the
// held ones' translations, so the vector between them (ankle to toe) stays as it was.
// Repair flags the frames where the manifold's motion plants a foot (the features' rule, with
// relabel_speed as its speed limit), so a foot is held where both the manifold and the input
// say it stands. Throws std::invalid_argument for counts that do not match, partners that do
// not pair two points both ways, or fps, hold_sigma or still_sigma not positive.
void hold_planted(std::vector<vec3>& positions, int joints, double fps,
                  const std::vector<std::vector<bool>>& planted, const RobustOptions& options,
                  const std::vector<int>& partner = {});

// The whole keep of a take seen through `profile` (docs/design.md §5): `manifold` and `input`
// are world positions of its points (frames x profile.joints.size()) at `fps`, `step` the
// model-rate frames per source frame, `planted` as hold_planted takes it. Keeps on bone vectors
// (keep_input with bone_vectors), each bone as its parent carries it except the legs
// (relative_to_parents), each kept bone at the input's own median length, then holds each foot's
// ankle and toe as one piece (hold_planted). Returns the kept world positions with keep_input's
// figures. Throws std::invalid_argument as keep_input and hold_planted do.
KeptInput keep_robust(const std::vector<vec3>& manifold, const std::vector<vec3>& input,
                      const std::vector<std::vector<bool>>& planted, const SkeletonProfile& profile,
                      double fps, int step, const RobustOptions& options);

}  // namespace strider::motion
