#include "apps/workshop/report.hpp"

#include <fmt/format.h>

namespace rl::app::workshop {
namespace {

constexpr const char* kIntro =
    "Every exercise with its default settings, seed {}. Each run's files (config.yaml, "
    "progress.csv, summary.json, plots, saved policy, videos) are in the folder named in its "
    "section.";

/// GIFs up to this size are shown inline in REPORT.md; larger ones linked.
constexpr std::uintmax_t kInlineGifBytes = 2'000'000;

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string file_name(const std::string& path) { return path.substr(path.rfind('/') + 1); }

// Shows the pictures and videos that did not load, for a reader and for a
// headless browser's test.
constexpr const char* kMediaCheck = R"(<script>
window.addEventListener("load", () => {
  const broken = [];
  for (const image of document.images) {
    if (!(image.complete && image.naturalWidth > 0)) broken.push(image.getAttribute("src"));
  }
  const videos = [...document.querySelectorAll("video")].map((video) => new Promise((done) => {
    const failed = () => { broken.push(video.getAttribute("src")); done(); };
    if (video.error) return failed();
    if (video.readyState >= 1) return done();
    video.addEventListener("loadedmetadata", done, { once: true });
    video.addEventListener("error", failed, { once: true });
  }));
  Promise.all(videos).then(() => {
    document.body.dataset.brokenMedia = broken.join(" ");
    document.body.dataset.mediaChecked = "yes";
    if (broken.length === 0) return;
    const banner = document.createElement("p");
    banner.className = "broken";
    banner.textContent = broken.length + " file(s) of this report could not be loaded: " +
                         broken.join(", ");
    document.body.prepend(banner);
  });
});
</script>
)";

constexpr const char* kStyle = R"(<style>
body { font-family: sans-serif; max-width: 70em; margin: 2em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border: 1px solid #ccc; padding: 0.3em 0.6em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; }
td.no { color: #b00020; font-weight: bold; }
img, video { max-width: 100%; margin: 0.5em 0; display: block; }
code { background: #f4f4f4; padding: 0.1em 0.3em; }
.warning { border-left: 4px solid #e0a000; padding-left: 0.6em; }
.broken { background: #fde8e8; border: 1px solid #b00020; padding: 0.6em; }
</style>
)";

}  // namespace

std::string to_markdown(const Report& report) {
  std::string text = "# Workshop report\n\n" + fmt::format(kIntro, report.seed) + "\n\n";
  text +=
      "| exercise | run | metric | value | target | reached? | train s |\n"
      "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const ResultRow& row : report.rows) {
    text += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", row.exercise, row.run, row.metric,
                        row.value, row.target, row.reached == "no" ? "**no**" : row.reached,
                        row.train_seconds);
  }
  text += "\n## Runs\n";
  for (const RunSection& section : report.sections) {
    text += fmt::format("\n### {}\n\nCommand: `{}`\n\n", section.title, section.command);
    for (const auto& paragraph : section.paragraphs) text += paragraph + "\n\n";
    for (const auto& bullet : section.bullets) text += "- " + bullet + "\n";
    for (const auto& warning : section.warnings) text += "> warning: " + warning + "\n\n";
    for (const auto& image : section.images) {
      text += fmt::format("![{}]({})\n", file_name(image), image);
    }
    if (!section.gif.empty() && section.gif_bytes <= kInlineGifBytes) {
      text += fmt::format("\n![the final policy's first evaluation episode]({})\n", section.gif);
    } else if (!section.gif.empty()) {
      text +=
          fmt::format("\n[the final policy's first evaluation episode as a GIF ({:.1f} MB)]({})\n",
                      section.gif_bytes / 1e6, section.gif);
    }
    if (!section.mp4.empty()) text += fmt::format("\n[the same episode as MP4]({})\n", section.mp4);
  }
  return text;
}

std::string to_html(const Report& report) {
  std::string page =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>Workshop report</title>\n" +
      std::string(kStyle) + "</head>\n<body>\n<h1>Workshop report</h1>\n<p>" +
      escaped(fmt::format(kIntro, report.seed)) + "</p>\n";
  page +=
      "<table>\n<tr><th>exercise</th><th>run</th><th>metric</th><th>value</th><th>target</th>"
      "<th>reached?</th><th>train s</th></tr>\n";
  for (const ResultRow& row : report.rows) {
    page += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td{}>{}</td><td>{}</td></"
        "tr>\n",
        escaped(row.exercise), escaped(row.run), escaped(row.metric), escaped(row.value),
        escaped(row.target), row.reached == "no" ? " class=\"no\"" : "", escaped(row.reached),
        escaped(row.train_seconds));
  }
  page += "</table>\n<h2>Runs</h2>\n";
  for (const RunSection& section : report.sections) {
    page += fmt::format("<section>\n<h3>{}</h3>\n<p>Command: <code>{}</code></p>\n",
                        escaped(section.title), escaped(section.command));
    for (const auto& paragraph : section.paragraphs) page += "<p>" + escaped(paragraph) + "</p>\n";
    if (!section.bullets.empty()) {
      page += "<ul>\n";
      for (const auto& bullet : section.bullets) page += "<li>" + escaped(bullet) + "</li>\n";
      page += "</ul>\n";
    }
    for (const auto& warning : section.warnings) {
      page += "<p class=\"warning\">warning: " + escaped(warning) + "</p>\n";
    }
    for (const auto& image : section.images) {
      page +=
          fmt::format("<img src=\"{}\" alt=\"{}\">\n", escaped(image), escaped(file_name(image)));
    }
    if (!section.mp4.empty()) {
      page += fmt::format(
          "<p>The final policy's first evaluation episode:</p>\n"
          "<video src=\"{}\" controls muted loop preload=\"metadata\"></video>\n",
          escaped(section.mp4));
    } else if (!section.gif.empty()) {
      page += fmt::format("<img src=\"{}\" alt=\"the final policy's first evaluation episode\">\n",
                          escaped(section.gif));
    }
    page += "</section>\n";
  }
  return page + kMediaCheck + "</body>\n</html>\n";
}

}  // namespace rl::app::workshop
