#pragma once
// motion-prep's work: BVH takes -> resampled features -> windows (and mirrored windows) with
// labels from the file names -> normalisation statistics -> a clip set.
#include <functional>
#include <string>
#include <vector>

#include "strider/common/settings.h"
#include "strider/motion/dataset.h"

namespace strider::motion {

struct PrepConfig {
  double fps = 60;
  int window = 240, stride = 120;
  bool mirror = true;
  FeatureOptions features;
  // Labels from the file name (without directories): group numbers of content and style.
  std::string label_regex = "^dataset-2_([^_]+)_([^_]+)_[0-9]+\\.bvh$";
  int content_group = 1, style_group = 2;
};

// The settings table of preparation (settings.h; configs/prep.json is its defaults). Its rules:
// the window is even, the label regex compiles (ECMAScript without back-references: it is
// matched in polynomial time, so nested repeats such as "(a+)+$" cannot hang) and has the groups
// named.
const settings::Schema<PrepConfig>& prep_settings();

// Every .bvh file among `inputs` (files as given, directories searched recursively, sorted).
std::vector<std::string> collect_bvh_files(const std::vector<std::string>& inputs);

// A profile by name (looked up as DIR/NAME.json) or by path to a .json file.
SkeletonProfile resolve_profile(const std::string& name_or_path, const std::string& profiles_dir);
// The first profile in DIR/*.json (by name) that fits `doc`; throws std::runtime_error listing,
// per profile, the joints the document lacks.
SkeletonProfile detect_profile(const BvhDocument& doc, const std::string& source,
                               const std::string& profiles_dir);

// Prepares the takes in parallel (OpenMP); the result does not depend on the thread count.
// `profile` is used for every file (pass the detected profile of the first file for "auto").
// `progress(done, total)` is called from the calling thread only.
ClipSet prepare_clips(const std::vector<std::string>& files, const SkeletonProfile& profile,
                      const PrepConfig& config, const std::function<void(int, int)>& progress = {});

// A text table: per-channel mean and std of the real frames, and the contact share per foot
// joint and content label.
std::string clip_statistics(const ClipSet& clips);

}  // namespace strider::motion

namespace strider::motion {
// Writes each window of `clips` as a BVH under `dir` (created if missing): the source take
// resampled to the clip set's rate (mirrored for mirrored windows), the window's real frames,
// named <take>_<start>[_mirrored].bvh. Returns the number of files written. Throws UsageError,
// before writing any, when a window's file would be one of the takes; std::runtime_error naming
// the path when a directory or file cannot be written.
int export_window_bvh(const ClipSet& clips, const std::string& dir);
}  // namespace strider::motion
