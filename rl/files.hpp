#pragma once
// Result files are written atomically: to a temporary file beside the target, then
// renamed over it, so a run killed at any moment leaves either the old file or the
// new one, never half of one.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

namespace rl {

/// Replaces `path` with `content` atomically; creates missing parent folders.
/// Throws std::runtime_error naming the file if anything fails.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Lets `writer` create the file at a temporary path, then renames it to `path`;
/// for libraries that insist on writing files themselves (PNG plots).
void write_via_temporary(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path&)>& writer);

/// Pretty-printed JSON, written atomically.
void write_json_file(const std::filesystem::path& path, const nlohmann::json& value);

/// The whole file as text; throws std::runtime_error naming the file if unreadable.
std::string read_text_file(const std::filesystem::path& path);

/// `object[key]` as a whole number >= 0 (a seed, a size, a format number) from
/// a JSON file on the user's disk. JSON also writes 1e37, -3 or 1.5 there, and
/// converting those to an integer is undefined, so they throw
/// std::invalid_argument ("\"seed\" is 1e+37, not a whole number"); a missing
/// key throws nlohmann's out_of_range. Callers name the file.
std::uint64_t whole_number(const nlohmann::json& object, const std::string& key);

}  // namespace rl
