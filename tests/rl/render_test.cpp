// The drawing surface (Cairo), PNG files and episode sheets.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rl/render/canvas.hpp"
#include "rl/render/frame_sheet.hpp"
#include "rl/render/video_writer.hpp"

namespace rl {
namespace {

namespace fs = std::filesystem;

bool is(const RgbFrame& frame, int x, int y, Color color) {
  const std::uint8_t* p = frame.at(x, y);
  return p[0] == color.r && p[1] == color.g && p[2] == color.b;
}

int pixels_not(const RgbFrame& frame, Color color, int x0, int y0, int x1, int y1) {
  int count = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) count += !is(frame, x, y, color);
  }
  return count;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("rl_render_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Canvas_Unit, PaintsItsBackgroundAndShapesWherePlaced) {
  constexpr Color kBlue{31, 119, 180}, kGrey{64, 64, 64};
  Canvas canvas(60, 40, colors::kWhite);
  canvas.fill_rect(10, 10, 20, 10, kGrey);
  canvas.fill_circle(45, 30, 6, kBlue);
  const RgbFrame frame = canvas.frame();
  ASSERT_EQ(frame.width, 60);
  ASSERT_EQ(frame.height, 40);
  ASSERT_EQ(frame.pixels.size(), 60u * 40u * 3u);
  EXPECT_TRUE(is(frame, 0, 0, colors::kWhite));
  EXPECT_TRUE(is(frame, 10, 10, kGrey));  // the rectangle's first pixel
  EXPECT_TRUE(is(frame, 29, 19, kGrey));  // and its last
  EXPECT_TRUE(is(frame, 30, 19, colors::kWhite));
  EXPECT_TRUE(is(frame, 45, 30, kBlue));
  EXPECT_TRUE(is(frame, 45, 38, colors::kWhite));  // outside the radius
}

TEST(Canvas_Unit, TextLeavesInkAroundItsCentreOnly) {
  Canvas canvas(100, 40, colors::kWhite);
  canvas.text("42", 50, 20, 16, colors::kBlack, Weight::kBold);
  const RgbFrame frame = canvas.frame();
  EXPECT_GT(pixels_not(frame, colors::kWhite, 38, 10, 62, 30), 20);
  EXPECT_EQ(pixels_not(frame, colors::kWhite, 0, 0, 30, 40), 0);
  EXPECT_EQ(pixels_not(frame, colors::kWhite, 70, 0, 100, 40), 0);
  EXPECT_GT(canvas.text_width("4242", 16), canvas.text_width("42", 16));
}

TEST(Canvas_Unit, RefusesSizesItCannotHold) {
  EXPECT_THROW(Canvas(0, 10, colors::kWhite), std::invalid_argument);
  EXPECT_THROW(Canvas(10, -1, colors::kWhite), std::invalid_argument);
  EXPECT_THROW(Canvas(20000, 10, colors::kWhite), std::invalid_argument);
  Canvas canvas(10, 10, colors::kWhite);
  RgbFrame short_of_pixels{4, 4, std::vector<std::uint8_t>(10)};
  EXPECT_THROW(canvas.draw(short_of_pixels, 0, 0), std::invalid_argument);
}

TEST(Png_Unit, RoundTripsAFrameExactly) {
  const fs::path dir = scratch("round_trip");
  Canvas canvas(33, 17, {10, 20, 30});
  canvas.fill_circle(16, 8, 6, {200, 100, 0});
  const RgbFrame frame = canvas.frame();
  write_png(dir / "frame.png", frame);
  const RgbFrame back = read_png(dir / "frame.png");
  EXPECT_EQ(back.width, frame.width);
  EXPECT_EQ(back.height, frame.height);
  EXPECT_EQ(back.pixels, frame.pixels);
  // Atomically: nothing but the file is left beside it.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(Png_Unit, ADamagedFileIsRefusedByName) {
  const fs::path dir = scratch("damaged");
  std::ofstream(dir / "frame.png") << "not a picture";
  try {
    read_png(dir / "frame.png");
    FAIL() << "read a file that is not a PNG";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("frame.png"), std::string::npos) << error.what();
  }
  EXPECT_THROW(read_png(dir / "missing.png"), std::runtime_error);
  EXPECT_THROW(write_png(dir / "empty.png", RgbFrame{}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "empty.png"));
}

RgbFrame plain(int width, int height, Color color) {
  Canvas canvas(width, height, color);
  return canvas.frame();
}

TEST(FrameSheet_Unit, TilesTheFramesInRowsUnderATitle) {
  constexpr Color kRed{214, 39, 40}, kGreen{44, 160, 44};
  std::vector<RgbFrame> frames;
  std::vector<std::string> captions;
  for (int k = 0; k < 5; ++k) {
    frames.push_back(plain(100, 60, k % 2 == 0 ? kRed : kGreen));
    captions.push_back("step " + std::to_string(k));
  }
  const RgbFrame sheet = frame_sheet("an episode", frames, captions, {3, 0.5});
  // 3 columns of 50-pixel tiles with 6-pixel gaps and 8-pixel margins; 2 rows
  // of 30-pixel tiles, each with an 18-pixel caption, under a 30-pixel title.
  EXPECT_EQ(sheet.width, 8 + 3 * 50 + 2 * 6 + 8);
  EXPECT_EQ(sheet.height, 8 + 30 + 2 * (30 + 18) + 6 + 8);
  EXPECT_TRUE(is(sheet, 8 + 25, 38 + 15, kRed));                              // frame 0
  EXPECT_TRUE(is(sheet, 8 + 56 + 25, 38 + 15, kGreen));                       // frame 1
  EXPECT_TRUE(is(sheet, 8 + 56 + 25, 38 + 48 + 6 + 15, kRed));                // frame 4, second row
  EXPECT_TRUE(is(sheet, 8 + 2 * 56 + 25, 38 + 48 + 6 + 15, colors::kWhite));  // no sixth
  EXPECT_GT(pixels_not(sheet, colors::kWhite, 8, 8, sheet.width - 8, 38), 0);  // the title
}

TEST(FrameSheet_Unit, RefusesWhatItCannotLayOut) {
  const RgbFrame frame = plain(10, 10, colors::kWhite);
  EXPECT_THROW(frame_sheet("t", {}, {}), std::invalid_argument);
  EXPECT_THROW(frame_sheet("t", {frame}, {"a", "b"}), std::invalid_argument);
  EXPECT_THROW(frame_sheet("t", {frame, plain(12, 10, colors::kWhite)}, {"a", "b"}),
               std::invalid_argument);
  EXPECT_THROW(frame_sheet("t", {frame}, {"a"}, {0, 0.5}), std::invalid_argument);
}

std::string file_head(const fs::path& path, std::size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string head(bytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(bytes));
  return head;
}

/// A 33 x 17 frame (odd sides: MP4 pads them) with a dot at column `x`.
RgbFrame moving_dot(int x) {
  Canvas canvas(33, 17, colors::kWhite);
  canvas.fill_circle(x, 8, 4, {31, 119, 180});
  return canvas.frame();
}

TEST(VideoWriter_Unit, WritesMp4AndGifWholeOrNotAtAll) {
  const fs::path dir = scratch("video");
  for (const char* name : {"dot.mp4", "dot.gif"}) {
    VideoWriter video(dir / name, 10);
    for (int x = 2; x < 31; x += 2) video.add(moving_dot(x));
    EXPECT_FALSE(fs::exists(dir / name)) << "visible before it is whole";
    video.finish();
    EXPECT_EQ(video.frames(), 15);
    ASSERT_TRUE(fs::exists(dir / name)) << name;
    EXPECT_GT(fs::file_size(dir / name), 100u) << name;
  }
  EXPECT_EQ(file_head(dir / "dot.gif", 6), "GIF89a");
  const std::string mp4 = file_head(dir / "dot.mp4", fs::file_size(dir / "dot.mp4"));
  EXPECT_EQ(mp4.substr(4, 4), "ftyp");
  // faststart: the index (moov) before the data (mdat), so a browser plays it as it loads.
  ASSERT_NE(mp4.find("moov"), std::string::npos);
  EXPECT_LT(mp4.find("moov"), mp4.find("mdat"));
  {
    VideoWriter abandoned(dir / "abandoned.gif", 10);
    abandoned.add(moving_dot(3));
  }
  // Nothing but the two finished videos.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
}

TEST(VideoWriter_Unit, RefusesWhatItCannotWrite) {
  const fs::path dir = scratch("bad_video");
  EXPECT_THROW(VideoWriter(dir / "dot.avi", 10), std::invalid_argument);
  EXPECT_THROW(VideoWriter(dir / "dot.mp4", 0), std::invalid_argument);
  VideoWriter video(dir / "dot.gif", 10);
  EXPECT_THROW(video.finish(), std::runtime_error);  // no frames
  video.add(moving_dot(3));
  EXPECT_THROW(video.add(plain(20, 20, colors::kWhite)), std::invalid_argument);
  EXPECT_THROW(video.add(RgbFrame{}), std::invalid_argument);
}

}  // namespace
}  // namespace rl
