find_package(GTest REQUIRED)
include(GoogleTest)

# Test tiers: a GoogleTest suite's name ends with its tier, which becomes the
# CTest label of its tests (ctest -L unit):
#   Foo_Unit       one component on hand-made inputs (TEST(ReplayBuffer_Unit, ...))
#   Foo_Reference  an env or algorithm against Gymnasium's semantics or published
#                  numbers or the workshop's rules; determinism, golden trajectories
#   Foo_Learning   an agent trained to a return threshold
#   Foo_App        runs an app executable
# A file may hold several tiers, a suite one (a fixture class carries the suite's
# name: class Config_Unit). The underscore keeps QLearning out of the learning
# tier; the compiler reports the Suite_Name clashes GoogleTest's FAQ warns of.
# Each program's tests are discovered once per tier (TEST_FILTER "*_Unit.*"...),
# and after each link check_test_tiers.cmake fails the build on any test whose
# suite has no tier. install is find_package_consumer below, labelled by hand.
set(RL_TEST_TIERS Unit Reference Learning App)

# rl_add_test(NAME SOURCES... LIBS... [PROPERTIES...]): one GoogleTest program,
# its tests discovered into CTest labelled by tier (no LABELS: the suite names
# say it), with any more test PROPERTIES (a fixture, an environment).
function(rl_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS;PROPERTIES" ${ARGN})
  if(DEFINED ARG_LABELS OR "LABELS" IN_LIST ARG_KEYWORDS_MISSING_VALUES)
    message(FATAL_ERROR "rl_add_test(${name}): no LABELS; a test's tier ends its suite "
                        "name (see the top of ${CMAKE_CURRENT_LIST_FILE})")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  rl_target_warnings(${name})
  list(JOIN RL_TEST_TIERS " " tiers)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} "-DTEST_EXECUTABLE=$<TARGET_FILE:${name}>" "-DTIERS=${tiers}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_test_tiers.cmake
    VERBATIM)
  foreach(tier IN LISTS RL_TEST_TIERS)
    string(TOLOWER ${tier} label)
    gtest_discover_tests(${name} TEST_FILTER "*_${tier}.*"
                         PROPERTIES LABELS ${label} ${ARG_PROPERTIES} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

rl_add_test(rl_core_tests
  SOURCES rl/config_test.cpp rl/files_test.cpp rl/run_lock_test.cpp rl/interrupt_test.cpp rl/random_test.cpp rl/schedule_test.cpp
          rl/spaces_test.cpp rl/wrappers_test.cpp rl/env_checker_test.cpp rl/custom_env_test.cpp
          rl/tensorboard_test.cpp rl/crc32c_test.cpp rl/checkpoint_folder_test.cpp
          rl/vector_env_test.cpp rl/greedy_checks_test.cpp
          rl/normalize_test.cpp rl/numpy/random_state_test.cpp
          rl/numpy/generator_test.cpp
          rl/gae_test.cpp rl/stats_test.cpp rl/training_run_test.cpp rl/render_test.cpp
          rl/record_video_test.cpp rl/heatmap_plot_test.cpp
          rl/line_plot_test.cpp rl/diagnostic_rules_test.cpp
  LIBS rl::envs FFmpeg::FFmpeg)
# A real PostgreSQL server for the storage tests: started before the first test
# that needs it (the fixture postgres), stopped after the last; its URL is in
# $RL_TEST_POSTGRES/url.
set(RL_POSTGRES_STATE ${CMAKE_CURRENT_BINARY_DIR}/postgres)
set(RL_POSTGRES_SERVER ${CMAKE_CURRENT_SOURCE_DIR}/support/postgres_server.sh)
add_test(NAME postgres_server_start COMMAND ${RL_POSTGRES_SERVER} start ${RL_POSTGRES_STATE})
add_test(NAME postgres_server_stop COMMAND ${RL_POSTGRES_SERVER} stop ${RL_POSTGRES_STATE})
set_tests_properties(postgres_server_start PROPERTIES FIXTURES_SETUP postgres LABELS unit)
set_tests_properties(postgres_server_stop PROPERTIES FIXTURES_CLEANUP postgres LABELS unit)
set(RL_WITH_POSTGRES FIXTURES_REQUIRED postgres ENVIRONMENT RL_TEST_POSTGRES=${RL_POSTGRES_STATE})

rl_add_test(rl_study_tests
  SOURCES rl/study/search_space_test.cpp rl/study/parzen_estimator_test.cpp
          rl/study/sampler_test.cpp rl/study/pruner_test.cpp rl/study/storage_test.cpp
          rl/study/study_file_test.cpp rl/study/importance_test.cpp rl/robust_stats_test.cpp
  LIBS rl::core SQLite::SQLite3 Libpqxx::pqxx
  PROPERTIES ${RL_WITH_POSTGRES})
rl_add_test(rl_envs_tests
  SOURCES envs/classic_control/cart_pole_test.cpp envs/toy_text/frozen_lake_test.cpp envs/registry_test.cpp
          envs/box2d/lunar_lander_test.cpp envs/classic_control/mountain_car_test.cpp
          envs/classic_control/pendulum_test.cpp envs/classic_control/acrobot_test.cpp
          envs/finance/workshop_stock_trading_test.cpp envs/finance/market_data_test.cpp
          envs/finance/stock_trading_test.cpp envs/finance/performance_test.cpp
          envs/finance/backtest_test.cpp envs/multi_agent/level_based_foraging_test.cpp
          envs/multi_agent/coop_goal_test.cpp envs/multi_agent/message_channel_test.cpp
          envs/multi_agent/multi_agent_vector_env_test.cpp envs/multi_agent/grid_render_test.cpp
          envs/render_test.cpp
  LIBS rl::envs)
target_compile_definitions(rl_envs_tests PRIVATE RL_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                           RL_ENVS_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/envs")
rl_add_test(rl_agents_tests
  SOURCES agents/tabular/planning_test.cpp agents/tabular/tabular_agents_test.cpp agents/tabular/q_table_file_test.cpp
          agents/tabular/tabular_trainee_test.cpp
          agents/multi_agent/independent_q_learning_test.cpp
  LIBS rl::agents rl::envs)
rl_add_test(rl_torch_tests
  SOURCES rl/replay_buffer_test.cpp rl/torchscript_file_test.cpp rl/sequence_replay_test.cpp rl/rollout_buffer_test.cpp rl/flat_parameters_test.cpp
          agents/off_policy_agent_test.cpp agents/value_based/dqn_test.cpp
          agents/value_based/rainbow_test.cpp agents/value_based/dqn_closed_form_test.cpp
          agents/actor_critic/sac_test.cpp agents/actor_critic/sac_closed_form_test.cpp
          agents/actor_critic/td3_closed_form_test.cpp
          agents/actor_critic/td3_test.cpp
          agents/multi_agent/team_q_test.cpp agents/multi_agent/recurrent_team_q_test.cpp
          agents/multi_agent/mappo_test.cpp
          agents/multi_agent/team_policy_test.cpp
          agents/policy_gradient/fast_actor_critic_test.cpp agents/policy_gradient/fast_tanh_test.cpp agents/policy_gradient/ppo_test.cpp agents/policy_gradient/reinforce_test.cpp agents/linear/tile_sarsa_test.cpp
  LIBS rl::agents rl::envs)
rl_target_torch_pch(rl_torch_tests)
# Debian's interpreter, which python3-torch installs into (not a virtualenv's).
find_program(RL_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
target_compile_definitions(rl_torch_tests PRIVATE RL_SYSTEM_PYTHON="${RL_SYSTEM_PYTHON}")
if(RL_BUILD_APPS)
  rl_add_test(rl_apps_tests
    SOURCES apps/apps_test.cpp apps/stock_trading_test.cpp apps/multi_agent_test.cpp
            apps/diagnostics_test.cpp apps/continuous_control_test.cpp
            apps/checkpoint_damage_test.cpp apps/workshop_test.cpp
    LIBS rl::envs rl::torch FFmpeg::FFmpeg)
  target_compile_definitions(rl_apps_tests PRIVATE
    RL_ENV_BIN="$<TARGET_FILE:rl_env>" FROZEN_LAKE_BIN="$<TARGET_FILE:frozen_lake>"
    CARTPOLE_DQN_BIN="$<TARGET_FILE:cartpole_dqn>" LUNAR_LANDER_BIN="$<TARGET_FILE:lunar_lander>"
    WINDY_MOUNTAIN_CAR_BIN="$<TARGET_FILE:windy_mountain_car>"
    STOCK_TRADING_BIN="$<TARGET_FILE:stock_trading>" RL_SYSTEM_PYTHON="${RL_SYSTEM_PYTHON}"
    MULTI_AGENT_BIN="$<TARGET_FILE:multi_agent>"
    CONTINUOUS_CONTROL_BIN="$<TARGET_FILE:continuous_control>"
    WORKSHOP_BIN="$<TARGET_FILE:workshop>")
  add_dependencies(rl_apps_tests rl_env frozen_lake cartpole_dqn lunar_lander windy_mountain_car
                   stock_trading multi_agent continuous_control workshop)
  # The workshop's report page, opened in headless Chromium where it is
  # installed (the test says so and skips where it is not).
  rl_add_test(rl_workshop_report_tests
    SOURCES apps/workshop_report_test.cpp
    LIBS rl_app_workshop rl::core)
  find_program(RL_CHROMIUM chromium)
  if(NOT RL_CHROMIUM)
    set(RL_CHROMIUM "")
  endif()
  target_compile_definitions(rl_workshop_report_tests PRIVATE RL_CHROMIUM="${RL_CHROMIUM}")
  rl_add_test(rl_app_runs_tests
    SOURCES apps/app_runs_test.cpp
    LIBS rl_app_runs)
  rl_target_torch_pch(rl_app_runs_tests)
  rl_add_test(rl_hyperparameter_study_tests
    SOURCES apps/hyperparameter_study_test.cpp apps/study_mode_test.cpp
    LIBS rl_app_hyperparameter_study Libpqxx::pqxx
    PROPERTIES ${RL_WITH_POSTGRES})
  target_compile_definitions(rl_hyperparameter_study_tests PRIVATE
    HYPERPARAMETER_STUDY_BIN="$<TARGET_FILE:hyperparameter_study>")
  add_dependencies(rl_hyperparameter_study_tests hyperparameter_study)
endif()

# The installed package works for another CMake project: install into a scratch
# prefix, then configure, build and run a consumer that subclasses an agent.
add_test(NAME find_package_consumer
         COMMAND ${CMAKE_COMMAND} -DRL_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DSCRATCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(find_package_consumer PROPERTIES LABELS install TIMEOUT 600)

if(RL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
