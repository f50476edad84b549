#pragma once
// Pictures of motion (docs/design.md §1, motion-render): filmstrips of stick figures, animations of
// them (GIF, animated WebP), curves of one joint over time, and training-loss charts. Every picture
// is drawn through cairo and written in the format its output's extension names, through a
// temporary file renamed into place, so a failed render never leaves a partial picture.
//
// Coordinates: BVH files here are Y up (rotation.h); figures are drawn in metres, converted with
// the fitting skeleton profile's metres_per_unit, else with the unit guessed from the standing
// height (info.h). The floor is y = 0 of the file, as in the features (features.h).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "strider/motion/bvh.h"
#include "strider/motion/features.h"

namespace strider::render {

// A bad option value (an unknown colour or view, a size too small for the figures): the tools
// map it to exit code 2, unlike bad data (std::runtime_error, exit code 1).
class OptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Rgb {
  double r = 1, g = 1, b = 1;  // 0..1
};

// "#rrggbb", "rrggbb" or one of the names green, yellow, white, red, orange, blue, cyan,
// magenta, grey (or gray). Throws OptionError naming the text otherwise.
Rgb parse_color(const std::string& text);
// The default colour of the k-th file: content green, path yellow, result white (the order of
// the synthesis papers' filmstrips), then orange, cyan, magenta, red, blue, repeating.
Rgb default_color(std::size_t k);

enum class ImageFormat { png, svg, gif, webp };
// The format an output path names by its extension (.png, .svg, .gif or .webp, any letter case).
// Throws OptionError ("an output path is required" for an empty path, "OUTPUT must end in .png,
// .svg, .gif or .webp") otherwise.
ImageFormat format_for_path(const std::string& path);
// Whether the format holds an animation (GIF, WebP) rather than a still picture (PNG, SVG).
inline bool is_animation(ImageFormat f) { return f == ImageFormat::gif || f == ImageFormat::webp; }

// Where the camera looks from. The camera looks horizontally along (sin A, 0, cos A) for the
// azimuth A, tilted down by the elevation; the picture's right is then (-cos A, 0, sin A).
// So A = 90 looks along +X with +Z to the right (a take walking along +Z goes left to right),
// A = 180 looks along -Z (the front of a figure facing +Z), and elevation 90 looks straight down.
struct View {
  double azimuth_deg = 90;
  double elevation_deg = 15;  // a little from above, so the ground grid and the path show
};
// "side" (azimuth 90), "front" (180), "top" (azimuth 90, elevation 90) or an azimuth in
// degrees in [-360, 360] (elevation 15). Throws OptionError otherwise.
View parse_view(const std::string& text);

// One BVH document to draw and its label (the file name).
struct Take {
  std::string label;
  motion::BvhDocument doc;
};

// A take made ready for drawing: world positions of every node (joints and End Sites) in
// metres, the node the path follows, and which foot joints are planted in which frame.
struct FigureTrack {
  std::string label;
  std::string profile;  // the fitting skeleton profile's name, empty if none fits
  double metres_per_unit = 1;
  double frame_time = 0;
  int frames = 0, nodes = 0;
  std::vector<motion::vec3> positions;  // frames x nodes, metres
  std::vector<int> parents;             // per node, -1 for a root
  std::vector<std::uint8_t>
      bone;               // per node: 1 if the line to its parent is a rigid bone (see make_track)
  int path_node = 0;      // the profile's hips, else the first node that moves
  int head = -1;          // the joint named Head (any case), -1 if none
  double height_m = 0;    // median over frames of the vertical extent of all nodes
  std::vector<int> feet;  // left ankle, left toe, right ankle, right toe (nodes) or empty
  std::vector<std::uint8_t> planted;  // frames x feet.size(): 1 where that foot is planted
  const motion::vec3* at(int frame) const { return positions.data() + std::size_t(frame) * nodes; }
  double duration() const { return (frames - 1) * frame_time; }
  bool is_planted(int frame, std::size_t foot) const {
    return planted[std::size_t(frame) * feet.size() + foot] != 0;
  }
  // The frame shown at `time` seconds: the nearest one, the last after the end.
  int frame_at(double time) const;
  // Whether the take has ended by `time` (more than half a frame after its last frame).
  bool ended_at(double time) const;
};

// Runs forward kinematics over `take` and finds its profile (profile_for_doc of prep.h: a
// profile of `profiles_dir`/*.json or the humanoid mapping; an empty directory name or a
// skeleton that is not a humanoid means units guessed from the height and no feet); positions
// are turned so that the take's up axis is +Y. A foot joint is planted in a frame when it moves
// slower than contact.contact_speed and is lower than contact.contact_height_ankle (ankles) or
// contact_height_toe (toes), the rule the features use. A parent-to-child line is a bone unless
// its length changes by more than 10 cm over the take or exceeds half the figure's height (then
// it is a translation, such as a static ROOT to the moving hips, and is not drawn). A take
// without frames becomes its rest pose.
FigureTrack make_track(const Take& take, const std::string& profiles_dir,
                       const motion::FeatureOptions& contact = {});

struct FilmstripOptions {
  int times = 6;  // figures per take, at evenly spaced times over the longest take
  View view;
  bool overlay = false;            // all takes in one row, each cell following the first take
  std::vector<Rgb> colors;         // per take; missing ones come from default_color
  int width = 0, height = 0;       // pixels; 0 chooses from the number of times and takes
  std::string profiles_dir;        // configs/skeletons, for units and feet; empty: none
  motion::FeatureOptions contact;  // the planted-foot thresholds
};

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
};

// Where the filmstrip puts things: one row per take (titled with its label) and one column per
// time (headed with the time); cell(take, column) holds one figure, centred on the ground point
// of its path node, so the fixed grid slides beneath a moving figure. Overlaid, one row holds
// every take, centred on the first take's path node. All cells share one scale. A take shorter
// than a time shows its last frame, dimmed (`ended`).
struct FilmstripLayout {
  int width = 0, height = 0;
  std::vector<double> times;        // seconds: 0, evenly spaced, the longest take's duration last
  std::vector<Rect> cells;          // rows x times, row-major: a row per take, or one overlaid
  std::vector<int> frames;          // takes x times: the frame drawn in each cell
  std::vector<std::uint8_t> ended;  // takes x times: 1 where the take ended before that time
  double pixels_per_metre = 0;
  bool overlay = false;
  // The index of a take's frame and ended flag at a column.
  std::size_t index(std::size_t take, std::size_t column) const {
    return take * times.size() + column;
  }
  const Rect& cell(std::size_t take, std::size_t column) const {
    return cells[(overlay ? 0 : take) * times.size() + column];
  }
};
// The layout for these tracks. Throws OptionError if times < 1 or the size leaves a cell
// smaller than 40 x 60 pixels, and std::invalid_argument for no tracks.
FilmstripLayout filmstrip_layout(const std::vector<FigureTrack>& tracks,
                                 const FilmstripOptions& options);

// Draws the filmstrip of `takes` to `output` (.png or .svg; OptionError for another format): per
// cell a ground grid (0.5 m)
// around the figure, the path node's trace on the ground, the stick figure (a line from every
// node to its parent, End Sites included; bones on the far side drawn darker), a head circle,
// and a marker on each planted foot joint. Returns warnings for the user, one per take that fits
// no profile or humanoid mapping ("LABEL: not a humanoid; ..."). Throws OptionError for bad
// options and std::runtime_error naming `output` if it cannot be written.
std::vector<std::string> render_filmstrip(const std::vector<Take>& takes,
                                          const FilmstripOptions& options,
                                          const std::string& output);

// Animation frame rates: a number above 0 and at most 120 frames per second. Throws OptionError
// naming the text otherwise (not a number, NaN, infinite, out of range).
double parse_fps(const std::string& text);

// A time range in seconds, [start, end); end < 0 means the end of the longest take.
struct TimeRange {
  double start = 0, end = -1;
};
// "A:B" (seconds, A >= 0, B > A, both finite), "A:" (from A to the end) or ":B" (from 0). Throws
// OptionError naming the text otherwise.
TimeRange parse_seconds(const std::string& text);

struct AnimationOptions {
  double fps = 0;   // frames per second; 0: 30, or the fastest take's rate if that is lower
  TimeRange range;  // seconds of the takes to play
  View view;
  std::vector<Rgb> colors;         // per take; missing ones come from default_color
  int width = 0, height = 0;       // pixels; 0 chooses (480 high, a column of 0.68 x its height)
  bool overlay = false;            // all takes in one panel (following the first) not side by side
  std::string profiles_dir;        // configs/skeletons, for units and feet; empty: none
  motion::FeatureOptions contact;  // the planted-foot thresholds
  int threads = 0;                 // threads drawing frames (at most 64); 0: one per core
};

// Where the animation puts things: a header line with the time and frame counter, then one
// panel per take side by side (or one panel for all when overlaid), each titled with its
// label(s). Frame k shows time times[k] = range start + k / fps; a take shows its frame_at that
// time (its last, dimmed, once it has ended_at it), centred on the ground point of its path node
// (overlaid: of the first take's), so the grid slides beneath a moving figure. All panels share
// one scale. Frame k lasts 1 / fps.
struct AnimationLayout {
  int width = 0, height = 0;
  double fps = 0;
  std::vector<double> times;  // seconds, one per animation frame
  std::vector<Rect> cells;    // one per take, or one when overlaid
  double pixels_per_metre = 0;
};
// The layout for these tracks. Throws OptionError for an fps outside (0, 120], a range that
// starts at or after the end of the longest take (a range past the end is cut there), a size
// over 4096 pixels a side or leaving a panel smaller than 40 x 60 pixels, and more than 3e9
// pixels to draw in all (frames x width x height); std::invalid_argument for no tracks.
AnimationLayout animation_layout(const std::vector<FigureTrack>& tracks,
                                 const AnimationOptions& options);

// Draws the animation of `takes` to `output` (.gif or .webp; OptionError for another format):
// every frame as the filmstrip draws a cell (ground grid, root path, stick figure, planted feet
// at that frame), plus the counter "t 1.23 s  frame 74/600". Both formats quantise every frame,
// without dithering, to one fixed palette of at most 255 colours: the figure, path, grid, marker
// and text colours with their depth shades and antialiasing blends. GIF: frames after the first
// stored as the rectangle that changed, unchanged pixels transparent; delays in hundredths of a
// second, rounded so that they add up to the frames' times (a GIF needs fps <= 50, as players
// slow shorter delays down; OptionError otherwise). WebP: lossless over that palette, timestamps
// in milliseconds. Both loop forever. Frames are drawn on `options.threads` threads and encoded
// in order on the calling thread. Returns the warnings of render_filmstrip; throws OptionError
// for bad options (before writing anything) and std::runtime_error naming `output` if it cannot
// be encoded or written; a failed run leaves any earlier `output` as it was.
std::vector<std::string> render_animation(const std::vector<Take>& takes,
                                          const AnimationOptions& options,
                                          const std::string& output);

struct ChartOptions {
  std::vector<Rgb> colors;    // per file; missing ones come from default_color
  int width = 0, height = 0;  // pixels; 0 for the chart's default size (at least 400 x 300)
  std::string profiles_dir;   // curves: configs/skeletons, for the units; empty: guessed
};

// Draws one chart of the joint named `joint` for every take, one colour per take, against time
// in seconds: above, its world position (metres, from forward kinematics); below, its rotation
// channels as stored (degrees, with 360-degree jumps unwrapped so curves stay continuous). The
// line style tells the axis (X solid, Y dashed, Z dotted); the legend names the files. Throws
// std::runtime_error "LABEL: no joint 'JOINT' (joints: ...)" if a take lacks it, OptionError
// for a size under 400 x 300.
void render_curves(const std::vector<Take>& takes, const std::string& joint,
                   const ChartOptions& options, const std::string& output);

// One training run's losses per epoch, as motion-train writes them.
struct LossCurve {
  std::string label;
  std::vector<double> epoch, train, validation;  // a missing value (empty field or nan) is NaN
};

// Reads a CSV whose header names at least the columns epoch and train_loss (validation_loss is
// optional; other columns are ignored). Throws std::runtime_error "PATH:LINE: ..." for a row with
// the wrong number of fields or a field that is not a number, and "PATH: ..." for an unreadable
// file, a header without those columns or no rows, or a file over kMaxLossCsvBytes. The label is
// the file name.
inline constexpr std::uint64_t kMaxLossCsvBytes = std::uint64_t(16) << 20;
LossCurve read_loss_csv(const std::string& path);

// Whether the loss chart uses a logarithmic y axis: when its positive losses span more than a
// factor of ten.
bool loss_uses_log_scale(const std::vector<LossCurve>& curves);

// Draws training (solid) and validation (dashed) loss against epoch for every curve, one colour
// per curve, with a legend. Throws std::invalid_argument for no curves or no finite values,
// OptionError for a size under 400 x 300.
void render_loss(const std::vector<LossCurve>& curves, const ChartOptions& options,
                 const std::string& output);

}  // namespace strider::render
