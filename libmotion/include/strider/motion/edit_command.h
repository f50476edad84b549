#pragma once
// What bvh-edit does once its command line is parsed: the edits in their fixed order on one
// file. The tool keeps only its options.
#include <optional>
#include <string>

#include "strider/motion/edit.h"

namespace strider::motion {

// bvh-edit's command line after parsing: text options are empty and numbers 0 when not given.
struct EditRequest {
  std::string input, output;  // '-' for stdin, stdout
  std::string frames;         // "A:B" as parse_frame_range reads it
  double fps = 0;             // resample to this rate
  bool mirror = false;
  double scale = 0;                      // multiply every length by this
  std::string up, units;                 // signed_axis_from_string, length_unit_named
  std::optional<Corruption> corruption;  // corrupt last, with these settings
  bool force = false;                    // write over an existing file of another kind
};

// The form of --frames alone, before the file is read: "A:B" with A and B optional signed
// integers. Throws std::invalid_argument ("'x' is not of the form A:B (e.g. 0:120, 30:, -60:)").
void check_frame_range_form(const std::string& text);

// Checks the output against the input (check_output_path), reads the input, then trims, resamples,
// mirrors, scales, turns to the up axis and unit and corrupts it, each where asked and in that
// order, and writes the result atomically. Throws strider::UsageError for an output that would
// destroy the input; std::runtime_error naming the input for bad data and for an edit the
// take cannot take (a frame range outside it, a file that is not a humanoid for up and units).
void edit_file(const EditRequest& request);

}  // namespace strider::motion
