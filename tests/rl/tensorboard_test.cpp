#include "rl/tensorboard.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>

#include "rl/files.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {

TEST(TensorBoard_Unit, ScalarsReadBackWithTheirTagsAndSteps) {
  const auto dir = testing::scratch_path("tensorboard_test", "events");
  std::filesystem::remove_all(dir);
  TensorBoardWriter writer(dir);
  writer.add_scalar("charts/episodic_return", 0.5, 10);
  writer.add_scalar("losses/td_loss", -2.25, 1ll << 40);
  writer.flush();
  const auto events = read_scalar_events(writer.path());
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].tag, "charts/episodic_return");
  EXPECT_FLOAT_EQ(events[0].value, 0.5f);
  EXPECT_EQ(events[0].step, 10);
  EXPECT_EQ(events[1].step, 1ll << 40);
  EXPECT_FLOAT_EQ(events[1].value, -2.25f);

  // One flipped byte is caught by the CRC.
  std::string bytes = read_text_file(writer.path());
  bytes[bytes.size() - 10] ^= 0x01;
  write_file_atomically(writer.path(), bytes);
  EXPECT_THROW(read_scalar_events(writer.path()), std::runtime_error);
}

std::filesystem::path fresh_events_dir(const std::string& name) {
  const auto dir = testing::scratch_path("tensorboard_test", name);
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(TensorBoard_Unit, EventsAreAppendedAsTheyComeSoALongRunHoldsNoMoreThanABatch) {
  TensorBoardWriter writer(fresh_events_dir("append"));
  constexpr int kEvents = 20'000;  // about 1 MB of records
  // Each growth of the file is one batch that waited in memory.
  std::uint64_t largest_batch = 0, written = 0;
  for (int k = 0; k < kEvents; ++k) {
    writer.add_scalar("charts/SPS", k, k);
    if (writer.bytes_written() != written) {
      largest_batch = std::max(largest_batch, writer.bytes_written() - written);
      written = writer.bytes_written();
      ASSERT_EQ(std::filesystem::file_size(writer.path()), written);
    }
  }
  EXPECT_GT(written, 10 * TensorBoardWriter::kPendingBytes) << "events waited for flush()";
  EXPECT_LT(largest_batch, TensorBoardWriter::kPendingBytes + 100);
  writer.flush();
  const auto events = read_scalar_events(writer.path());
  ASSERT_EQ(events.size(), static_cast<std::size_t>(kEvents));
  for (int k = 0; k < kEvents; ++k) ASSERT_EQ(events[k].step, k);
  EXPECT_EQ(std::filesystem::file_size(writer.path()), writer.bytes_written());
}

TEST(TensorBoard_Unit, GoingOnFromACheckpointDropsTheEventsLoggedAfterIt) {
  std::filesystem::path path;
  std::uint64_t at_checkpoint = 0;
  {
    TensorBoardWriter writer(fresh_events_dir("resume"));
    path = writer.path();
    for (int step = 1; step <= 3; ++step) writer.add_scalar("a", step, step);
    writer.flush();
    at_checkpoint = writer.bytes_written();
    writer.add_scalar("a", 4, 4);  // after the checkpoint: a killed run's
  }                                // the destructor appends what waits
  ASSERT_EQ(read_scalar_events(path).size(), 4u);
  {
    TensorBoardWriter resumed(path, at_checkpoint);
    EXPECT_EQ(std::filesystem::file_size(path), at_checkpoint);
    resumed.add_scalar("a", 40, 4);
  }
  const auto events = read_scalar_events(path);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[3].value, 40) << "the resumed run's step 4, once";

  try {
    TensorBoardWriter longer(path, std::filesystem::file_size(path) + 1);
    ADD_FAILURE() << "a file shorter than its checkpoint was taken";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
  EXPECT_THROW(TensorBoardWriter(path.parent_path() / "missing", 0), std::runtime_error);
}

TEST(TensorBoard_Unit, ARecordCutAtTheEndEndsTheFileAndADamagedOneIsRefused) {
  TensorBoardWriter writer(fresh_events_dir("cut"));
  writer.add_scalar("a", 1, 1);
  writer.add_scalar("a", 2, 2);
  writer.flush();
  const std::string bytes = read_text_file(writer.path());
  for (std::size_t cut : {1, 5, 12, 20}) {  // into the last record's CRC, data and length
    write_file_atomically(writer.path(), bytes.substr(0, bytes.size() - cut));
    const auto events = read_scalar_events(writer.path());
    ASSERT_EQ(events.size(), 1u) << "cut " << cut;
    EXPECT_EQ(events[0].step, 1);
  }
  std::string flipped = bytes;
  flipped[bytes.size() - 30] ^= 0x01;
  write_file_atomically(writer.path(), flipped);
  EXPECT_THROW(read_scalar_events(writer.path()), std::runtime_error);
}

TEST(TensorBoard_Unit, AnAppendThatFailsIsCutBackSoTheFileEndsWithAWholeRecord) {
  TensorBoardWriter writer(fresh_events_dir("full"));
  writer.add_scalar("a", 1, 1);
  writer.flush();
  const auto before = writer.bytes_written();
  // In a child process limited to 100 bytes more, as a disk that fills up.
  const pid_t child = fork();
  if (child == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{before + 100, before + 100};
    setrlimit(RLIMIT_FSIZE, &limit);
    writer.add_text("long", std::string(1000, 'x'), 2);
    try {
      writer.flush();
    } catch (const std::runtime_error& error) {
      const bool named =
          std::string(error.what()).find(writer.path().string()) != std::string::npos;
      _exit(named && std::filesystem::file_size(writer.path()) == before ? 0 : 2);
    }
    _exit(1);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the append did not fail; 2: it was not cut back";
  EXPECT_EQ(read_scalar_events(writer.path()).size(), 1u);
}

}  // namespace
}  // namespace rl
