#include "rl/checkpoint_folder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "rl/files.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {
namespace fs = std::filesystem;

fs::path fresh_scratch(const std::string& name) {
  const auto dir = testing::scratch_path("checkpoint_folder_test", name);
  fs::remove_all(dir);
  fs::remove_all(dir.string() + ".old");
  return dir;
}

// A checkpoint of three files, one of them in a subfolder.
void write_example(const fs::path& dir, const std::string& weights) {
  write_checkpoint_folder(dir, [&](const fs::path& folder) {
    write_file_atomically(folder / "state.txt", "dqn 4400 1100\n");
    write_file_atomically(folder / "learner.pt", weights);
    write_file_atomically(folder / "best" / "policy.pt", "best policy bytes");
  });
}

// What verify_checkpoint_folder says, or "" if it accepts the folder.
std::string refusal(const fs::path& dir) {
  try {
    verify_checkpoint_folder(dir);
    return "";
  } catch (const std::runtime_error& error) {
    return error.what();
  }
}

void flip_a_byte(const fs::path& file, std::size_t at) {
  std::string bytes = read_text_file(file);
  bytes.at(at) = static_cast<char>(bytes.at(at) ^ 0x20);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

TEST(CheckpointFolder_Unit, AWholeFolderListsEveryFileAndVerifies) {
  const auto dir = fresh_scratch("whole");
  write_example(dir, std::string(100000, 'w'));
  EXPECT_EQ(refusal(dir), "");
  const auto manifest = nlohmann::json::parse(read_text_file(dir / kCheckpointManifest));
  ASSERT_EQ(manifest["files"].size(), 3u);
  EXPECT_EQ(manifest["files"][0]["file"], "best/policy.pt");
  EXPECT_EQ(manifest["files"][1]["file"], "learner.pt");
  EXPECT_EQ(manifest["files"][1]["bytes"], 100000);
  EXPECT_FALSE(fs::exists(dir.string() + ".tmp"));
}

TEST(CheckpointFolder_Unit, AFlippedByteIsRefusedByTheFilesName) {
  for (const std::string file : {"learner.pt", "state.txt", "best/policy.pt"}) {
    const auto dir = fresh_scratch("flipped");
    write_example(dir, std::string(5000, 'w'));
    flip_a_byte(dir / file, 3);
    const auto why = refusal(dir);
    EXPECT_NE(why.find((dir / file).string() + " has checksum"), std::string::npos) << why;
    EXPECT_NE(why.find("damaged"), std::string::npos) << why;
  }
}

TEST(CheckpointFolder_Unit, ATruncatedMissingOrGrownFileIsRefusedByName) {
  const auto dir = fresh_scratch("truncated");
  write_example(dir, std::string(5000, 'w'));
  fs::resize_file(dir / "learner.pt", 4096);
  EXPECT_NE(refusal(dir).find("learner.pt has 4096 bytes, the manifest says 5000"),
            std::string::npos)
      << refusal(dir);
  write_example(dir, std::string(5000, 'w'));
  std::ofstream(dir / "state.txt", std::ios::app) << "more";
  EXPECT_NE(refusal(dir).find("state.txt has 18 bytes, the manifest says 14"), std::string::npos)
      << refusal(dir);
  write_example(dir, std::string(5000, 'w'));
  fs::remove(dir / "best" / "policy.pt");
  EXPECT_NE(refusal(dir).find("policy.pt is missing"), std::string::npos) << refusal(dir);
}

TEST(CheckpointFolder_Unit, AMissingOrMalformedManifestIsRefused) {
  const auto dir = fresh_scratch("manifest");
  EXPECT_NE(refusal(dir).find("no checkpoint here"), std::string::npos) << refusal(dir);
  write_example(dir, "weights");
  const auto manifest = dir / kCheckpointManifest;
  const std::string good = read_text_file(manifest);
  fs::resize_file(manifest, good.size() / 2);
  EXPECT_NE(refusal(dir).find("manifest.json is malformed"), std::string::npos) << refusal(dir);
  for (const std::string bad :
       {R"({"format": 2, "files": []})", R"({"format": 1, "files": [{"file": "../x"}]})",
        R"({"format": 1, "files": [{"file": "/etc/passwd", "bytes": 1, "crc32c": "0"}]})",
        R"({"format": 1, "files": [{"file": "state.txt", "bytes": "many", "crc32c": "0"}]})",
        R"([1, 2])"}) {
    std::ofstream(manifest, std::ios::trunc) << bad;
    EXPECT_NE(refusal(dir).find("manifest.json"), std::string::npos) << bad << ": " << refusal(dir);
  }
  // Numbers JSON allows but no size or format is; converting them was
  // undefined behaviour (found by checkpoint_manifest_fuzzer).
  for (const std::string bad :
       {R"({"format": 1, "files": [{"file": "state.txt", "bytes": 1.4e37, "crc32c": "0"}]})",
        R"({"format": 1, "files": [{"file": "state.txt", "bytes": -14, "crc32c": "0"}]})",
        R"({"format": 1, "files": [{"file": "state.txt", "bytes": 14.5, "crc32c": "0"}]})",
        R"({"format": 1e300, "files": []})", R"({"format": "1", "files": []})"}) {
    std::ofstream(manifest, std::ios::trunc) << bad;
    const std::string why = refusal(dir);
    EXPECT_NE(why.find("manifest.json is malformed"), std::string::npos) << bad << ": " << why;
    EXPECT_NE(why.find("not a whole number"), std::string::npos) << bad << ": " << why;
  }
  fs::remove(manifest);
  EXPECT_NE(refusal(dir).find("manifest.json is missing"), std::string::npos) << refusal(dir);
}

TEST(CheckpointFolder_Unit, AFailedWriteKeepsThePreviousCheckpointWhole) {
  const auto dir = fresh_scratch("failed_write");
  write_example(dir, "the first weights");
  try {
    write_checkpoint_folder(dir, [](const fs::path& folder) {
      write_file_atomically(folder / "learner.pt", "half of the second");
      throw std::runtime_error("cannot write replay.pt: No space left on device");
    });
    FAIL() << "the writer's error is passed on";
  } catch (const std::runtime_error& error) {
    const std::string why = error.what();
    EXPECT_NE(why.find("No space left on device"), std::string::npos) << why;
    EXPECT_NE(why.find("the last whole checkpoint"), std::string::npos) << why;
  }
  EXPECT_EQ(refusal(dir), "");
  EXPECT_EQ(read_text_file(dir / "learner.pt"), "the first weights");
  EXPECT_FALSE(fs::exists(dir.string() + ".tmp")) << "the half-written folder is removed";
}

TEST(CheckpointFolder_Unit, TheSecondCheckpointReplacesTheFirstWhole) {
  const auto dir = fresh_scratch("replaced");
  write_example(dir, "the first weights");
  write_checkpoint_folder(dir, [](const fs::path& folder) {
    write_file_atomically(folder / "learner.pt", "the second weights");
  });
  EXPECT_EQ(refusal(dir), "");
  EXPECT_EQ(read_text_file(dir / "learner.pt"), "the second weights");
  EXPECT_FALSE(fs::exists(dir / "state.txt")) << "nothing of the first is left";
  EXPECT_FALSE(fs::exists(dir.string() + ".tmp"));
  EXPECT_FALSE(fs::exists(dir.string() + ".old"));
}

TEST(CheckpointFolder_Unit, APreviousCheckpointLeftBesideByACrashIsPutBack) {
  // A crash between the two renames of a file system without atomic exchange.
  const auto dir = fresh_scratch("crashed_swap");
  write_example(dir, "the only weights");
  fs::rename(dir, dir.string() + ".old");
  EXPECT_EQ(refusal(dir), "");
  EXPECT_EQ(read_text_file(dir / "learner.pt"), "the only weights");
}

}  // namespace
}  // namespace rl
