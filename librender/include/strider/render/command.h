#pragma once
// What motion-render does once its command line is parsed: the checks across its options, then
// the one picture they ask for. The tool keeps only its options, so the rules of which options go
// together sit beside the drawing they protect.
#include <string>
#include <vector>

#include "strider/render/render.h"

namespace strider::render {

// motion-render's command line as typed: text options are empty and numbers 0 when not given
// (times is 6 then, and times_given false).
struct RenderRequest {
  std::vector<std::string> files;    // BVH files, '-' for stdin
  std::vector<std::string> losses;   // loss CSV files (motion-train's), instead of BVH files
  std::vector<std::string> colours;  // per file, as parse_color reads them
  std::string output;                // the picture; its extension names the format
  std::string view = "side";         // as parse_view reads it
  std::string joint;                 // --curves: the joint whose channels to chart
  std::string fps, seconds;          // animations: as parse_fps and parse_seconds read them
  int times = 6;                     // figures per file of a filmstrip
  bool times_given = false;
  int width = 0, height = 0;  // pixels; 0 chooses
  int threads = 0;            // animation threads; 0: one per core
  bool overlay = false;       // all files in one panel
  bool force = false;         // write over an existing file of another kind
  std::string profiles_dir;   // configs/skeletons
};

// Throws strider::UsageError if '-' (standard input) is among `files` more than once.
void check_one_stdin(const std::vector<std::string>& files);

// Reads every BVH file ('-' for stdin) as a Take labelled with its file name without directories
// ("<stdin>" for '-'). Throws what read_bvh_file throws, naming the file.
std::vector<Take> read_takes(const std::vector<std::string>& files);

// Draws the picture `request` asks for: the loss chart of `losses`, the curves of `joint`, an
// animation (.gif, .webp) or a filmstrip (.png, .svg) of `files`. Before reading anything it
// checks the options against each other and the output path against the inputs
// (check_output_path). Throws strider::UsageError, in motion-render's words, for options that do
// not go together and for an OptionError of the drawing (its message then ends "(see
// motion-render --help)"); std::runtime_error for unreadable data or an unwritable output.
// Returns the warnings for the user (takes drawn without a profile), one a line.
std::vector<std::string> render_command(const RenderRequest& request);

}  // namespace strider::render
