#include "agents/learner_checkpoint.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "rl/checkpoint_folder.hpp"
#include "rl/files.hpp"
#include "rl/torch_files.hpp"

namespace rl {

void save_tensor_archive(const std::filesystem::path& file,
                         const std::vector<std::pair<std::string, torch::Tensor>>& tensors) {
  torch::serialize::OutputArchive archive;
  for (const auto& [name, tensor] : tensors) archive.write(name, tensor.detach());
  save_archive(archive, file);
}

std::vector<torch::Tensor> load_tensor_archive(const std::filesystem::path& file,
                                               const std::vector<std::string>& names) {
  torch::serialize::InputArchive archive;
  load_archive(archive, file);
  std::vector<torch::Tensor> tensors(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) archive.read(names[i], tensors[i]);
  return tensors;
}

void restore_flat(FlatParameters& parameters, const torch::Tensor& values,
                  const std::filesystem::path& file, const std::string& name) {
  if (values.numel() != parameters.size()) {
    throw std::runtime_error(
        fmt::format("{}: the checkpoint's {} has {} parameters, this config's {}", file.string(),
                    name, values.numel(), parameters.size()));
  }
  torch::NoGradGuard no_grad;
  parameters.values().copy_(values);
}

void save_learner_state(const std::filesystem::path& dir, const FlatParameters& parameters,
                        torch::optim::Optimizer& optimizer, const at::Generator& generator) {
  torch::serialize::OutputArchive archive;
  archive.write("parameters", parameters.values().detach());
  archive.write("generator", generator.get_state());
  save_archive(archive, dir / "learner.pt");
  save_value(optimizer, dir / "optimizer.pt");
}

void load_learner_state(const std::filesystem::path& dir, FlatParameters& parameters,
                        torch::optim::Optimizer& optimizer, at::Generator& generator) {
  const auto file = dir / "learner.pt";
  if (!std::filesystem::exists(file)) {
    throw std::runtime_error(
        fmt::format("{}: no checkpoint here (learner.pt is missing)", dir.string()));
  }
  torch::serialize::InputArchive archive;
  load_archive(archive, file);
  torch::Tensor values, generator_state;
  archive.read("parameters", values);
  archive.read("generator", generator_state);
  if (values.numel() != parameters.size()) {
    throw std::runtime_error(
        fmt::format("{}: the checkpoint's network has {} parameters, this "
                    "config's {}",
                    file.string(), values.numel(), parameters.size()));
  }
  {
    torch::NoGradGuard no_grad;
    parameters.values().copy_(values);
  }
  generator.set_state(generator_state);
  load_value(optimizer, dir / "optimizer.pt");
}

void write_agent_checkpoint(const std::filesystem::path& dir, const FlatParameters& parameters,
                            torch::optim::Optimizer& optimizer, const at::Generator& generator,
                            const std::function<void(std::ostream&)>& write_state,
                            const std::function<void(const std::filesystem::path&)>& extra) {
  write_checkpoint_folder(dir, [&](const std::filesystem::path& temporary) {
    save_learner_state(temporary, parameters, optimizer, generator);
    std::ostringstream state;
    write_state(state);
    write_file_atomically(temporary / "state.txt", state.str());
    if (extra) extra(temporary);
  });
}

std::istringstream read_agent_checkpoint(const std::filesystem::path& dir,
                                         FlatParameters& parameters,
                                         torch::optim::Optimizer& optimizer,
                                         at::Generator& generator) {
  verify_checkpoint_folder(dir);
  load_learner_state(dir, parameters, optimizer, generator);
  return std::istringstream(read_text_file(dir / "state.txt"));
}

}  // namespace rl
