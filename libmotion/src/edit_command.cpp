#include "strider/motion/edit_command.h"

#include <stdexcept>

#include "strider/common/fileio.h"
#include "strider/motion/humanoid.h"
#include "strider/motion/info.h"

namespace strider::motion {

void check_frame_range_form(const std::string& v) {
  const auto colon = v.find(':');
  const bool ok = colon != std::string::npos &&
                  v.find_first_not_of("-0123456789:") == std::string::npos &&
                  v.find(':', colon + 1) == std::string::npos;
  if (!ok)
    throw std::invalid_argument("'" + v + "' is not of the form A:B (e.g. 0:120, 30:, -60:)");
}

void edit_file(const EditRequest& r) {
  check_output_path(r.output, {r.input}, FileKind::bvh, r.force);
  BvhDocument doc = read_bvh_file(r.input);
  const std::string name = input_name(r.input);
  try {
    if (!r.frames.empty()) {
      const auto range = parse_frame_range(r.frames, doc.frame_count);
      doc = trim(doc, range.begin, range.end);
    }
    if (r.fps > 0) doc = resample(doc, r.fps);
    if (r.mirror) doc = mirror(doc);
    if (r.scale > 0) scale_lengths(doc, r.scale);
    if (!r.up.empty() || !r.units.empty())
      doc = convert_up_and_units(
          doc, name, r.up.empty() ? std::nullopt : std::optional(signed_axis_from_string(r.up)),
          r.units.empty() ? std::nullopt : std::optional(length_unit_named(r.units)->metres));
    if (r.corruption) doc = corrupt(doc, *r.corruption);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(name + ": " + e.what());
  }
  write_bvh_file(doc, r.output);
}

}  // namespace strider::motion
