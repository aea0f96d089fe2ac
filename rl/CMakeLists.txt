# rl::core: the torch-free part of the library, which envs may use.
add_library(rl_core
  config.cpp
  crc32c.cpp
  checkpoint_folder.cpp
  torchscript_file.cpp
  csv_log.cpp
  n_step.cpp
  diagnostics.cpp
  diagnostic_rules.cpp
  env.cpp
  multi_agent_env.cpp
  env_checker.cpp
  multi_agent_env_checker.cpp
  multi_agent_vector_env.cpp
  multi_agent_evaluation.cpp
  files.cpp
  gae.cpp
  bar_chart.cpp
  grid_plot.cpp
  heatmap_plot.cpp
  line_plot.cpp
  greedy_checks.cpp
  parse.cpp
  plot_layout.cpp
  progress.cpp
  random.cpp
  render/canvas.cpp
  render/episode_film.cpp
  render/frame_sheet.cpp
  render/record_video.cpp
  render/rgb_frame.cpp
  render/video_writer.cpp
  schedule.cpp
  spaces.cpp
  normalize.cpp
  numpy/generator.cpp
  numpy/random_state.cpp
  robust_stats.cpp
  running_stats.cpp
  interrupt.cpp
  run_lock.cpp
  run_record.cpp
  training_run.cpp
  stats.cpp
  tensorboard.cpp
  study/grid_sampler.cpp
  study/heartbeat.cpp
  study/importance.cpp
  study/parzen_estimator.cpp
  study/pruner.cpp
  study/random_sampler.cpp
  study/search_space.cpp
  study/open_storage.cpp
  study/postgres_connection.cpp
  study/sql_storage.cpp
  study/sqlite_connection.cpp
  study/study_file.cpp
  study/tpe_sampler.cpp
  study/trial.cpp
)
add_library(rl::core ALIAS rl_core)
set_target_properties(rl_core PROPERTIES EXPORT_NAME core)
target_include_directories(rl_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                          $<INSTALL_INTERFACE:${RL_INSTALL_INCLUDEDIR}>)
target_link_libraries(rl_core
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp Cairo::Cairo FFmpeg::FFmpeg SQLite::SQLite3 Libpqxx::pqxx ZLIB::ZLIB)
target_compile_features(rl_core PUBLIC cxx_std_17)
rl_target_warnings(rl_core)

# rl::torch: the part of the library that needs LibTorch (replay buffers,
# TorchScript policies, checkpoints); envs never link it.
add_library(rl_torch
  flat_parameters.cpp
  replay_buffer.cpp
  sequence_replay.cpp
  rollout_buffer.cpp
  torchscript_policy.cpp
  torch_files.cpp
)
add_library(rl::torch ALIAS rl_torch)
set_target_properties(rl_torch PROPERTIES EXPORT_NAME torch)
target_link_libraries(rl_torch PUBLIC rl::core "${TORCH_LIBRARIES}")
rl_target_warnings(rl_torch)
rl_target_torch_pch(rl_torch)
