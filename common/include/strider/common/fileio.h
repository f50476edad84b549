#pragma once
// File I/O shared by libmotion and libnn (and knowing neither): whole-file reads, writes that
// never leave a partial file, and CRC-32.
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace strider {

// Reads a whole file, or stdin for "-". Throws std::runtime_error("cannot open: ...") and the
// like, without the path (callers put the path in front).
std::string read_text_file(const std::string& path);

// How messages name an input path: "<stdin>" for "-" (read_text_file's standard input).
inline std::string input_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// Writes bytes to `path` through a temporary file in the same directory renamed into place, so
// an interrupted or failed write never leaves a partial file ("-" writes stdout). Throws
// std::runtime_error naming the path.
void write_file_atomic(const std::string& path, std::string_view bytes);

// Reads and parses a JSON object file; `what` names it in errors ("the prep config"). Throws
// std::runtime_error "PATH: cannot read WHAT: ..." or "PATH: WHAT must be a JSON object".
nlohmann::json read_json_object(const std::string& path, const std::string& what);

// CRC-32 (IEEE 802.3, the zlib polynomial), continuing from `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace strider
