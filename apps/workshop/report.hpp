#pragma once
// The workshop's report, written twice from the same content: REPORT.md for a
// repository or an editor, report.html for a browser. Both name every file by
// its path inside the report folder, so the folder is whole on its own and
// opens from disk.
//
// The page checks itself once loaded: every picture and video that fails to
// load is named in a banner at the top, and the body's data-media-checked and
// data-broken-media attributes say the same to a headless browser.

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace rl::app::workshop {

/// One line of the results table; `reached` is "yes", "no" or "n/a".
struct ResultRow {
  std::string exercise, run, metric, value, target, reached, train_seconds;
};

/// One run's section: what it is, how to run it again, and what it showed.
struct RunSection {
  std::string title;
  std::string command;
  std::vector<std::string> paragraphs;  ///< the app's findings
  std::vector<std::string> bullets;     ///< one line per case (the wind sweep's strengths)
  std::vector<std::string> warnings;
  std::vector<std::string> images;  ///< paths inside the report folder
  std::string gif, mp4;             ///< the filmed episode, if any
  /// The GIF's size: one too large to load with the page (a long episode's)
  /// is linked rather than shown inline.
  std::uintmax_t gif_bytes = 0;
};

struct Report {
  std::uint64_t seed = 0;
  std::vector<ResultRow> rows;
  std::vector<RunSection> sections;
};

std::string to_markdown(const Report& report);
/// A single page with its style and its self-check inline, nothing fetched.
std::string to_html(const Report& report);

}  // namespace rl::app::workshop
