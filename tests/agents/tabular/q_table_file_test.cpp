#include "agents/tabular/q_table_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "rl/files.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return testing::scratch_path("qtable_test", name); }

std::string load_error(const std::string& content) {
  const auto path = scratch("bad.csv");
  write_file_atomically(path, content);
  try {
    load_q_table(path);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  ADD_FAILURE() << "accepted: " << content;
  return "";
}

TEST(QTableFile_Unit, RoundTripsBitForBit) {
  Eigen::MatrixXd q(3, 2);
  q << 0.1, 1.0 / 3.0, -2.5e-17, 7, 0, 1e300;
  save_q_table(scratch("q.csv"), q);
  EXPECT_EQ(load_q_table(scratch("q.csv")), q);
}

TEST(QTableFile_Unit, MalformedFilesNameTheLine) {
  EXPECT_NE(load_error("").find("empty"), std::string::npos);
  EXPECT_NE(load_error("s,q0\n0,1\n").find(":1:"), std::string::npos);
  EXPECT_NE(load_error("state,q0,q1\n0,1,2\n1,3\n").find(":3:"), std::string::npos);
  EXPECT_NE(load_error("state,q0\n0,1\n2,3\n").find("out of order"), std::string::npos);
  EXPECT_NE(load_error("state,q0\n0,abc\n").find("'abc'"), std::string::npos);
  EXPECT_NE(load_error("state,q0\n0,nan\n").find("finite"), std::string::npos);
  EXPECT_NE(load_error("state,q0\n").find("no states"), std::string::npos);
}

}  // namespace
}  // namespace rl
