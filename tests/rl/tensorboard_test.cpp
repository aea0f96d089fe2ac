#include "rl/tensorboard.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rl
