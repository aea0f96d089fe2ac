# RL_SANITIZE=address: AddressSanitizer and UndefinedBehaviorSanitizer on
# everything this project compiles; RL_SANITIZE=fuzzer: the same, with
# libFuzzer's coverage instrumentation (clang); RL_SANITIZE=thread:
# ThreadSanitizer, for the code that runs threads (the study's heartbeat, a
# storage shared by threads) or forks (the study's workers), with the tests
# the tsan preset builds. All stop at the first report (no recovery), so a
# finding fails its test. The Debian libraries (LibTorch, OpenBLAS, Box2D,
# SQLite, libpqxx) stay uninstrumented: ASan still checks our reads and writes
# into their memory, and TSan sees their locks through the pthread calls it
# intercepts.
set(RL_SANITIZE "" CACHE STRING "Sanitizers to build with: empty, address, fuzzer or thread")
set_property(CACHE RL_SANITIZE PROPERTY STRINGS "" address fuzzer thread)
if(RL_SANITIZE STREQUAL "address" OR RL_SANITIZE STREQUAL "fuzzer")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # GCC's flow analysis misreads the sanitizers' checks as uninitialised reads
  # (in std::regex and std::function, deep in libstdc++): not a finding.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  if(RL_SANITIZE STREQUAL "fuzzer")
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
elseif(RL_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
elseif(NOT RL_SANITIZE STREQUAL "")
  message(FATAL_ERROR
          "RL_SANITIZE is '${RL_SANITIZE}': it takes address, fuzzer, thread or nothing")
endif()
