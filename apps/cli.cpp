#include "cli.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "strider/common/fileio.h"
#include "strider/version.h"

namespace strider::cli {

namespace {
int verbosity = 0;
}

void add_common(CLI::App& app, const std::string& example) {
  app.set_version_flag("--version", std::string(app.get_name()) + " (strider) " + kVersion);
  app.add_flag_function(
      "-v,--verbose", [](std::int64_t n) { verbosity += static_cast<int>(n); },
      "More log output on stderr (repeatable)");
  app.add_flag_function(
      "-q,--quiet", [](std::int64_t n) { verbosity -= static_cast<int>(n); },
      "Only errors on stderr");
  app.footer("Example:\n  " + example);
}

std::string config_dir() {
  const char* env = std::getenv("STRIDER_CONFIGS");
  return env && *env ? env : STRIDER_CONFIG_DIR;
}

std::string default_model() {
  const char* env = std::getenv("STRIDER_MODEL");
  return env && *env ? env : STRIDER_DEFAULT_MODEL;
}

void write_report(const std::string& path, const nlohmann::ordered_json& report) {
  if (path == "-")
    std::printf("%s\n", report.dump(2).c_str());
  else if (!path.empty())
    write_file_atomic(path, report.dump(2) + "\n");
}

void print_error(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  std::fflush(stderr);
}

namespace {
// A whole-text finite number, or nothing.
bool parse_finite(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(out);
}
}  // namespace

nlohmann::json setting_value(const settings::FieldInfo& info, const std::string& name,
                             const std::string& text) {
  using settings::Kind;
  if (info.kind != Kind::number && info.kind != Kind::integer) return text;
  double v = 0;
  if (!parse_finite(text, v))
    throw settings::SettingsError(name + ": '" + text + "' is not a finite number");
  if (info.kind == Kind::integer && std::floor(v) == v && std::abs(v) < 9e15)
    return static_cast<std::int64_t>(v);
  return v;
}

CLI::Validator number_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0;
        if (!parse_finite(text, v)) return "'" + text + "' is not a finite number";
        if (v < lo || v > hi)
          return text + " is not in [" + settings::format_number(lo) + ", " +
                 settings::format_number(hi) + "]";
        return "";
      },
      "NUMBER in [" + settings::format_number(lo) + ", " + settings::format_number(hi) + "]");
}

int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    print_error(std::string(e.what()) + " (see " + app.get_name() + " --help)");
    return kUsage;
  }
  auto logger = spdlog::stderr_logger_st("strider");
  logger->set_pattern("%n: %l: %v");
  spdlog::set_default_logger(logger);
  spdlog::set_level(verbosity > 0   ? spdlog::level::debug
                    : verbosity < 0 ? spdlog::level::err
                                    : spdlog::level::info);
  try {
    return body();
  } catch (const std::exception& e) {
    print_error(e.what());
    return kFailed;
  }
}

}  // namespace strider::cli
