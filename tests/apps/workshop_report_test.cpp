// The workshop's report as a reader opens it: REPORT.md's table and links, and
// report.html in headless Chromium, where every picture and video must load
// and a missing one is named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "apps/workshop/report.hpp"
#include "rl/files.hpp"
#include "rl/render/canvas.hpp"
#include "rl/render/video_writer.hpp"
#include "tests/support/app_process.hpp"
#include "tests/support/scratch.hpp"

namespace rl::app::workshop {
namespace {

namespace fs = std::filesystem;

const std::string kChromium = RL_CHROMIUM;

RgbFrame dot(int x) {
  Canvas canvas(64, 48, colors::kWhite);
  canvas.fill_circle(x, 24, 6, {31, 119, 180});
  return canvas.frame();
}

/// A report folder with one run's plot and video, and its report.
Report sample_report(const fs::path& dir) {
  fs::create_directories(dir / "lake");
  write_png(dir / "lake" / "returns.png", dot(20));
  for (const char* name : {"episode.mp4", "episode.gif"}) {
    VideoWriter video(dir / "lake" / "videos" / name, 10);
    for (int x = 8; x < 56; x += 4) video.add(dot(x));
    video.finish();
  }
  Report report;
  report.seed = 3;
  report.rows = {{"1. Lake", "tuned <4x4>", "success_rate", "1.0000", ">= 1.000", "yes", "0.1"},
                 {"2. Cart", "tuned", "eval_mean_return", "97.0000", ">= 475.000", "no", "2.0"}};
  RunSection lake;
  lake.title = "tuned <4x4>";
  lake.command = "frozen_lake --seed 3";
  lake.paragraphs = {"The greedy policy reaches the goal & stays."};
  lake.warnings = {"a warning"};
  lake.images = {"lake/returns.png"};
  lake.gif = "lake/videos/episode.gif";
  lake.mp4 = "lake/videos/episode.mp4";
  report.sections = {lake};
  return report;
}

/// The page's DOM once Chromium has loaded it and its self-check has run.
std::string loaded_page(const fs::path& page) {
  const auto result = testing::run_command(
      "{ " + kChromium +
      " --headless --no-sandbox --disable-gpu --no-first-run --virtual-time-budget=10000"
      " --dump-dom 'file://" +
      page.string() + "' 2>/dev/null; }");
  EXPECT_EQ(result.status, 0) << result.output;
  return result.output;
}

TEST(WorkshopReport_App, MarkdownHasTheTableAndLinksEveryFile) {
  const fs::path dir = testing::scratch_path("workshop_report", "markdown");
  const std::string text = to_markdown(sample_report(dir));
  EXPECT_NE(text.find("| 2. Cart | tuned | eval_mean_return | 97.0000 | >= 475.000 | **no** |"),
            std::string::npos)
      << text;
  for (const char* link :
       {"![returns.png](lake/returns.png)", "(lake/videos/episode.gif)",
        "(lake/videos/episode.mp4)", "Command: `frozen_lake --seed 3`", "> warning: a warning"}) {
    EXPECT_NE(text.find(link), std::string::npos) << link;
  }
}

TEST(WorkshopReport_App, AGifTooLargeForThePageIsLinkedNotShown) {
  const fs::path dir = testing::scratch_path("workshop_report", "large_gif");
  Report report = sample_report(dir);
  report.sections[0].gif_bytes = 4'600'000;
  const std::string text = to_markdown(report);
  EXPECT_EQ(text.find("![the final policy's first evaluation episode]"), std::string::npos);
  EXPECT_NE(text.find("[the final policy's first evaluation episode as a GIF (4.6 MB)]"
                      "(lake/videos/episode.gif)"),
            std::string::npos)
      << text;
}

TEST(WorkshopReport_App, ThePageLoadsEveryPictureAndVideoInChromium) {
  if (kChromium.empty())
    GTEST_SKIP() << "chromium is not installed (third_party/debian-packages.txt)";
  const fs::path dir = testing::scratch_path("workshop_report", "page");
  write_file_atomically(dir / "report.html", to_html(sample_report(dir)));
  const std::string page = loaded_page(dir / "report.html");
  ASSERT_NE(page.find("data-media-checked=\"yes\""), std::string::npos)
      << "the page's self-check did not run:\n"
      << page;
  EXPECT_NE(page.find("data-broken-media=\"\""), std::string::npos) << page;
  EXPECT_EQ(page.find("<p class=\"broken\">"), std::string::npos) << page;
  // A header row and one per run, the text escaped rather than taken for markup.
  int rows = 0;
  for (auto at = page.find("<tr>"); at != std::string::npos; at = page.find("<tr>", at + 1)) ++rows;
  EXPECT_EQ(rows, 3);
  EXPECT_NE(page.find("tuned &lt;4x4&gt;"), std::string::npos);
  EXPECT_NE(page.find("<video"), std::string::npos);

  // A file gone from the folder is named, in the page and to the test.
  fs::remove(dir / "lake" / "returns.png");
  fs::remove(dir / "lake" / "videos" / "episode.mp4");
  const std::string broken = loaded_page(dir / "report.html");
  ASSERT_NE(broken.find("data-media-checked=\"yes\""), std::string::npos) << broken;
  EXPECT_NE(broken.find("lake/returns.png"), std::string::npos);
  EXPECT_NE(broken.find("2 file(s) of this report could not be loaded"), std::string::npos)
      << broken;
}

}  // namespace
}  // namespace rl::app::workshop
