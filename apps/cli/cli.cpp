#include "cli.h"

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "strider/common/fileio.h"
#include "strider/common/parallel.h"
#include "strider/version.h"

namespace strider::cli {

namespace {
int verbosity = 0;

// Flushes stdout and reports a write error that happened at any time during the run (a full
// disk, /dev/full, a closed pipe without SIGPIPE): output that was lost is a failed run.
int check_stdout(int status) {
  errno = 0;
  std::cout.flush();
  const bool flushed = std::fflush(stdout) == 0;
  if (flushed && !std::ferror(stdout) && std::cout.good()) return status;
  const int err = errno != 0 ? errno : EIO;
  print_error(std::string("writing standard output: ") + std::strerror(err));
  return status == kOk ? kFailed : status;
}
// CLI11's message, with the subcommands named when one is missing or unknown.
std::string usage_message(CLI::App& app, const CLI::ParseError& e) {
  std::string message = e.what();
  const auto subcommands = app.get_subcommands([](CLI::App*) { return true; });
  if (subcommands.empty() || message.find("subcommand") == std::string::npos) return message;
  std::string names;
  for (std::size_t i = 0; i < subcommands.size(); ++i)
    names += (i == 0                        ? ""
              : i + 1 == subcommands.size() ? " or "
                                            : ", ") +
             subcommands[i]->get_name();
  message = "A subcommand is required: " + names;
  const auto extra = app.remaining();
  if (!extra.empty()) message += " ('" + extra.front() + "' is not one)";
  return message;
}
}  // namespace

void add_common(CLI::App& app, const std::string& example) {
  app.set_version_flag("--version", std::string(app.get_name()) + " (strider) " + kVersion);
  app.add_flag_function(
      "-v,--verbose", [](std::int64_t n) { verbosity += static_cast<int>(n); },
      "More log output on stderr (repeatable)");
  app.add_flag_function(
      "-q,--quiet", [](std::int64_t n) { verbosity -= static_cast<int>(n); },
      "Only errors on stderr");
  app.footer("Example:\n  " + example + "\nData: " + share_dir() +
             " (models/, configs/, paths/; STRIDER_MODEL and STRIDER_CONFIGS override)");
}

std::string share_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  // Without /proc (a chroot without it mounted) the current folder stands in for bin/.
  const auto bin = ec ? std::filesystem::current_path(ec) : exe.parent_path();
  return (bin / STRIDER_SHARE_RELATIVE).lexically_normal().string();
}

std::string config_dir() {
  const char* env = std::getenv("STRIDER_CONFIGS");
  return env && *env ? env : share_dir() + "/configs";
}

std::string default_model() {
  const char* env = std::getenv("STRIDER_MODEL");
  return env && *env ? env : share_dir() + "/models/bandai-locomotion.ckpt";
}

void write_report(const std::string& path, const nlohmann::ordered_json& report) {
  if (path == "-")
    std::printf("%s\n", json_text(report, 2).c_str());
  else if (!path.empty())
    write_file_atomic(path, json_text(report, 2) + "\n");
}

void print_error(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  std::fflush(stderr);
}

CLI::Validator number_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const auto v = settings::finite_number(text);
        if (!v) return "'" + text + "' is not a finite number";
        if (*v < lo || *v > hi)
          return text + " is not in [" + settings::format_number(lo) + ", " +
                 settings::format_number(hi) + "]";
        return "";
      },
      "NUMBER in [" + settings::format_number(lo) + ", " + settings::format_number(hi) + "]");
}

CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ec != std::errc() || ptr != end)
          return "'" + text + "' is not an integer in [0, 18446744073709551615]";
        return "";
      },
      "INTEGER in [0, 18446744073709551615]");
}

int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return check_stdout(app.exit(e));
  } catch (const CLI::Success&) {
    return check_stdout(kOk);  // what the option printed is the run (--describe-config)
  } catch (const CLI::ParseError& e) {
    print_error(usage_message(app, e) + " (see " + app.get_name() + " --help)");
    return kUsage;
  }
  auto logger = spdlog::stderr_logger_st("strider");
  logger->set_pattern("%n: %l: %v");
  spdlog::set_default_logger(logger);
  int status = kFailed;
  try {
    // Under an MPI launcher every rank runs this; rank 0 alone logs more than errors.
    parallel::start(&argc, &argv);
    spdlog::set_level(verbosity < 0 || parallel::rank() > 0 ? spdlog::level::err
                      : verbosity > 0                       ? spdlog::level::debug
                                                            : spdlog::level::info);
    status = body();
  } catch (const strider::UsageError& e) {
    print_error(e.what());
    status = kUsage;
  } catch (const std::exception& e) {
    print_error(e.what());
    status = kFailed;
  }
  status = check_stdout(status);
  // A failed run leaves nothing behind: not the output written before a later step (a report,
  // the stdout summary, an export) failed.
  if (status != kOk) remove_committed_outputs();
  // A failed rank ends the others, which may be waiting for it in a collective.
  if (status != kOk) parallel::abort_all(status);
  parallel::stop();
  return status;
}

}  // namespace strider::cli
