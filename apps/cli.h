#pragma once
// What every tool shares: option parsing with CLI11, logging flags, and the mapping from
// outcomes to exit codes (0 success, 1 bad data or failed run, 2 bad usage).
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace strider::cli {

inline constexpr int kOk = 0, kFailed = 1, kUsage = 2;

// Adds --version and -v/-q to `app`, with `example` as the help footer.
void add_common(CLI::App& app, const std::string& example);

// Parses argv into `app` and runs `body`. Help and version print and return 0; a usage error
// prints "error: ..." and returns 2; an exception from `body` prints "error: what()" and
// returns 1. Otherwise returns what `body` returns.
int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// The directory of the documented defaults (configs/: prep.json, skeletons/ ...): the
// environment's STRIDER_CONFIGS if set, else the source tree's configs/.
std::string config_dir();
// The model the tools use when --model is not given: the environment's STRIDER_MODEL if set,
// else the source tree's samples/models/bandai-locomotion.ckpt.
std::string default_model();

// Prints "error: message" on stderr.
void print_error(const std::string& message);

}  // namespace strider::cli
