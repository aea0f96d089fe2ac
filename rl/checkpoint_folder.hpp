#pragma once
// A checkpoint folder that detects its own damage. Every file in it is listed
// in manifest.json with its size and CRC-32C; the manifest is written last,
// after every file has reached the disk, so a folder without one is
// incomplete. The new folder replaces the previous one in a single atomic
// exchange: a crash, a kill or a full disk at any moment leaves the previous
// whole checkpoint or the new whole one, never a mix.
//
// Loading verifies the folder before an agent reads a byte of it, and refuses
// a missing, truncated or damaged file by name: a checkpoint that LibTorch
// would misread is never handed to it.

#include <filesystem>
#include <functional>

namespace rl {

/// The manifest's file name inside a checkpoint folder.
inline constexpr const char* kCheckpointManifest = "manifest.json";

/// Lets `writer` fill a temporary folder beside `dir`, then lists its files
/// in the manifest, syncs them, and swaps the folder in for `dir`. If anything
/// fails (a full disk), the temporary folder is removed, `dir` is left as it
/// was, and std::runtime_error says which file could not be written.
void write_checkpoint_folder(const std::filesystem::path& dir,
                             const std::function<void(const std::filesystem::path&)>& writer);

/// Throws std::runtime_error naming the file unless `dir` is one whole
/// checkpoint: its manifest present and well-formed, and every file it lists
/// present with the listed size and checksum. Files the manifest does not list
/// are ignored. If a crash left only the previous checkpoint beside `dir`
/// (a file system without atomic exchange), that one is put back first.
void verify_checkpoint_folder(const std::filesystem::path& dir);

}  // namespace rl
