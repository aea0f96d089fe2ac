// Policy files are read by our own checks before LibTorch sees them: a real
// TorchScript file passes and loads; every truncation and every flipped byte
// that makes it damaged is refused by name, and the flips the checks let
// through (bytes no reader uses, or deflated code whose damage LibTorch's own
// CRC check finds) never crash LibTorch.
#include "rl/torchscript_file.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <torch/optim/adam.h>
#include <torch/script.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "rl/files.hpp"
#include "rl/torch_files.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {

/// A small scripted policy's file, as save_module writes it.
std::string policy_bytes() {
  torch::jit::Module module("rl.TestPolicy");
  module.register_parameter("weight", torch::arange(12, torch::kFloat32).reshape({3, 4}), false);
  module.define(
      "def forward(self, obs: Tensor) -> Tensor:\n"
      "    return torch.argmax(torch.matmul(obs, self.weight.t()), dim=1)\n");
  std::ostringstream out;
  module.save(out);
  return out.str();
}

std::string refusal(const std::string& bytes) {
  try {
    check_torchscript_bytes(bytes, "policy.pt");
  } catch (const TorchFileError& error) {
    return error.what();
  }
  return "";
}

TEST(TorchScriptFile_Unit, ARealPolicyPassesAndLoadsThroughTheCheck) {
  const std::string bytes = policy_bytes();
  EXPECT_EQ(refusal(bytes), "");
  const auto path = testing::scratch_path("torchscript_file_test", "policy.pt");
  write_file_atomically(path, bytes);
  auto module = load_module(path);
  const auto actions = module.forward({torch::ones({2, 4})}).toTensor();
  EXPECT_EQ(actions[0].item<std::int64_t>(), 2);

  const auto missing = path.parent_path() / "missing.pt";
  try {
    load_module(missing);
    ADD_FAILURE() << "a missing file loaded";
  } catch (const TorchFileError& error) {
    EXPECT_NE(std::string(error.what()).find(missing.string()), std::string::npos);
  }
}

TEST(TorchScriptFile_Unit, ACheckpointsArchivesAreCheckedAsAPolicyIs) {
  const auto dir = testing::scratch_path("torchscript_file_test", "checkpoint");
  std::filesystem::create_directories(dir);
  // An archive of tensors by name, and an optimizer's state: what checkpoints hold.
  torch::serialize::OutputArchive networks;
  networks.write("weights", torch::arange(64, torch::kFloat32));
  save_archive(networks, dir / "networks.pt");
  auto weight = torch::ones({4}, torch::requires_grad());
  torch::optim::Adam adam({weight}, torch::optim::AdamOptions(1e-3));
  weight.sum().backward();
  adam.step();
  save_value(adam, dir / "optimizer.pt");

  torch::serialize::InputArchive read;
  load_archive(read, dir / "networks.pt");
  torch::Tensor weights;
  read.read("weights", weights);
  EXPECT_TRUE(torch::equal(weights, torch::arange(64, torch::kFloat32)));
  auto other = torch::zeros({4}, torch::requires_grad());
  torch::optim::Adam restored({other}, torch::optim::AdamOptions(1e-3));
  load_value(restored, dir / "optimizer.pt");
  EXPECT_EQ(restored.state().size(), 1u);

  // A flipped byte in a tensor's record is refused by file and record name.
  std::string bytes = read_text_file(dir / "networks.pt");
  // Its data starts after the local header (30 bytes, then the name and the
  // extra field, whose lengths are at 26 and 28).
  const auto name = bytes.find("archive/data/0");
  ASSERT_NE(name, std::string::npos);
  ASSERT_GE(name, 30u);
  const auto u16 = [&](std::size_t at) {
    return static_cast<std::size_t>(static_cast<unsigned char>(bytes[at])) |
           static_cast<std::size_t>(static_cast<unsigned char>(bytes[at + 1])) << 8;
  };
  const std::size_t header = name - 30;
  ASSERT_EQ(bytes.substr(header, 4), std::string("PK\x03\x04", 4));
  bytes.at(name + u16(header + 26) + u16(header + 28) + 5) ^= 0x01;
  write_file_atomically(dir / "networks.pt", bytes);
  try {
    torch::serialize::InputArchive damaged;
    load_archive(damaged, dir / "networks.pt");
    ADD_FAILURE() << "a damaged archive loaded";
  } catch (const TorchFileError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find((dir / "networks.pt").string()), std::string::npos) << what;
    EXPECT_NE(what.find("archive/data/0 fails its CRC-32"), std::string::npos) << what;
  }
  // A cut one too.
  const std::string whole = read_text_file(dir / "optimizer.pt");
  write_file_atomically(dir / "optimizer.pt", whole.substr(0, whole.size() / 2));
  EXPECT_THROW(load_value(restored, dir / "optimizer.pt"), TorchFileError);
}

TEST(TorchScriptFile_Unit, ForeignFilesAreRefusedWithTheReason) {
  EXPECT_NE(refusal("a policy, written out as text by hand\n").find("no zip end record"),
            std::string::npos);
  EXPECT_NE(refusal("").find("too short"), std::string::npos);
  // Python's torch.save writes the same zip without constants.pkl: as if the
  // record were renamed.
  std::string saved = policy_bytes();
  for (std::size_t at = saved.find("constants.pkl"); at != std::string::npos;
       at = saved.find("constants.pkl", at + 1)) {
    saved.replace(at, 13, "constantz.pkl");
  }
  EXPECT_NE(refusal(saved).find("a file torch.save wrote"), std::string::npos) << refusal(saved);
  // A record whose CRC fails names itself: the tensor's bytes, and the deflated code.
  std::string damaged = policy_bytes();
  damaged[damaged.find("archive/data/0") + 14 + 20] ^= 0x01;
  EXPECT_NE(refusal(damaged).find("archive/data/0 fails its CRC-32"), std::string::npos)
      << refusal(damaged);
}

TEST(TorchScriptFile_Unit, EveryCutIsRefused) {
  const std::string bytes = policy_bytes();
  for (std::size_t length = 0; length < bytes.size(); length += 7) {
    const std::string message = refusal(bytes.substr(0, length));
    EXPECT_NE(message.find("policy.pt: not a TorchScript file: "), std::string::npos)
        << "cut at " << length << " of " << bytes.size();
  }
}

TEST(TorchScriptFile_Unit, EveryFlippedByteIsRefusedOrHarmlessToLibTorch) {
  const std::string bytes = policy_bytes();
  std::vector<std::string> passed;
  int refused = 0, crc_named = 0;
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
    const std::string message = refusal(damaged);
    if (message.empty()) {
      passed.push_back(damaged);
      continue;
    }
    ++refused;
    crc_named += message.find("fails its CRC-32: the file is damaged") != std::string::npos;
  }
  // What passes is bytes no reader uses: times and dates, "made by" versions,
  // attributes, the 64-byte alignment padding, the local headers' CRC and sizes
  // (LibTorch's writer puts them in data descriptors).
  EXPECT_GT(refused, static_cast<int>(bytes.size()) / 2) << passed.size() << " passed";
  EXPECT_GT(crc_named, 100) << "damaged records are named";
  // What passed goes to LibTorch in a child process, which must not crash:
  // each loads, or LibTorch refuses it with an exception.
  const pid_t child = fork();
  if (child == 0) {
    for (const auto& damaged : passed) {
      std::istringstream in(damaged);
      try {
        auto module = torch::jit::load(in);
        module.forward({torch::ones({1, 4})});
      } catch (const std::exception&) {
      }
    }
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "LibTorch crashed on a file the check let through (signal "
      << (WIFSIGNALED(status) ? WTERMSIG(status) : 0) << "); " << passed.size() << " passed";
}

}  // namespace
}  // namespace rl
