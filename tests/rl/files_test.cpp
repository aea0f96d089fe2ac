#include "rl/files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "rl/csv_log.hpp"
#include "rl/stats.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return testing::scratch_path("files_test", name); }

TEST(AtomicWrite_Unit, ReplacesContentAndLeavesNoTemporary) {
  const auto path = scratch("nested/out.txt");
  write_file_atomically(path, "first");
  write_file_atomically(path, "second");
  EXPECT_EQ(read_text_file(path), "second");
  for (const auto& entry : fs::directory_iterator(path.parent_path())) {
    EXPECT_EQ(entry.path().filename(), "out.txt") << "left behind: " << entry.path();
  }
}

TEST(AtomicWrite_Unit, FailureNamesTheFileAndKeepsTheOldOne) {
  const auto path = scratch("keep.txt");
  write_file_atomically(path, "precious");
  const auto blocked = scratch("keep.txt") / "child.txt";  // a file cannot be a folder
  EXPECT_THROW(write_file_atomically(blocked, "x"), std::exception);
  EXPECT_EQ(read_text_file(path), "precious");
  try {
    read_text_file(scratch("missing.txt"));
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("missing.txt"), std::string::npos);
  }
}

TEST(CsvLog_Unit, WritesHeaderAndRows) {
  const auto path = scratch("progress.csv");
  CsvLog log(path, {"episode", "return"});
  log.add_row({1, 0.5});
  log.add_row({2, 0.25});
  log.flush();
  EXPECT_EQ(read_text_file(path), "episode,return\n1,0.5\n2,0.25\n");
  EXPECT_EQ(log.column("return"), (std::vector<double>{0.5, 0.25}));
  EXPECT_THROW(log.add_row({1}), std::invalid_argument);
  EXPECT_THROW(log.column("loss"), std::invalid_argument);
}

TEST(Json_Unit, WrittenFileParsesBack) {
  const auto path = scratch("summary.json");
  write_json_file(path, {{"eval_mean_return", 1.5}, {"seed", 3}});
  const auto parsed = nlohmann::json::parse(read_text_file(path));
  EXPECT_EQ(parsed["seed"], 3);
}

TEST(Json_Unit, AWholeNumberIsOnlyANonNegativeInteger) {
  const auto object = nlohmann::json::parse(
      R"({"seed": 18446744073709551615, "huge": 1.4e37, "negative": -3, "half": 1.5, "text": "7"})");
  EXPECT_EQ(whole_number(object, "seed"), 18446744073709551615u);
  for (const char* key : {"huge", "negative", "half", "text"}) {
    try {
      whole_number(object, key);
      ADD_FAILURE() << key << " was taken as a whole number";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(std::string("\"") + key + "\" is "),
                std::string::npos)
          << error.what();
      EXPECT_NE(std::string(error.what()).find("not a whole number"), std::string::npos);
    }
  }
  EXPECT_THROW(whole_number(object, "missing"), nlohmann::json::out_of_range);
}

TEST(Stats_Unit, MeanStdAndTrailingMean) {
  const auto ms = mean_std({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(ms.mean, 2.5);
  EXPECT_DOUBLE_EQ(ms.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(trailing_mean({1, 2, 3, 4}, 2), 3.5);
  EXPECT_DOUBLE_EQ(trailing_mean({1, 2}, 10), 1.5);
}

}  // namespace
}  // namespace rl
