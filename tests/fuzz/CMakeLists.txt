# libFuzzer harnesses, one per parser of user input (the fuzz preset: clang,
# with AddressSanitizer and UBSan, every library instrumented for coverage).
# Each harness is a CTest test (label fuzz) that runs a fixed number of inputs
# mutated from its seed corpus (corpus/NAME: real files, and every input that
# once crashed it), so CI fuzzes on every submission; a campaign runs the
# binary by hand for as long as it likes (see README.md here).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RL_FUZZ needs clang (libFuzzer); use the fuzz preset")
endif()
set(RL_FUZZ_RUNS 20000 CACHE STRING "Inputs each fuzz test runs")

# rl_add_fuzzer(NAME SOURCES... LIBS...): the harness NAME.cpp and its test.
function(rl_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
  file(MAKE_DIRECTORY ${found})
  # New inputs go to the build's folder; the source's corpus is only read.
  add_test(NAME ${name}
           COMMAND ${name} -runs=${RL_FUZZ_RUNS} -seed=1 -max_len=65536 -timeout=10
                   -rss_limit_mb=4096 ${found} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

rl_add_fuzzer(config_fuzzer LIBS rl::core)
rl_add_fuzzer(study_file_fuzzer LIBS rl::core)
rl_add_fuzzer(checkpoint_manifest_fuzzer LIBS rl::core)
rl_add_fuzzer(torchscript_file_fuzzer LIBS rl::core)
rl_add_fuzzer(market_csv_fuzzer LIBS rl::envs)
rl_add_fuzzer(env_keywords_fuzzer LIBS rl::envs)
# The Q-table reader alone, without the rest of the agents (and LibTorch).
rl_add_fuzzer(q_table_fuzzer SOURCES ${PROJECT_SOURCE_DIR}/agents/tabular/q_table_file.cpp
              LIBS rl::core)
