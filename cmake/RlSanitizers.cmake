# RL_SANITIZE=address: AddressSanitizer and UndefinedBehaviorSanitizer on
# everything this project compiles; RL_SANITIZE=fuzzer: the same, with
# libFuzzer's coverage instrumentation (clang). Both stop at the first report
# (no recovery), so a finding fails its test. The Debian libraries (LibTorch,
# OpenBLAS, Box2D) stay uninstrumented: ASan still checks our reads and writes
# into their memory.
set(RL_SANITIZE "" CACHE STRING "Sanitizers to build with: empty, address or fuzzer")
set_property(CACHE RL_SANITIZE PROPERTY STRINGS "" address fuzzer)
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
elseif(NOT RL_SANITIZE STREQUAL "")
  message(FATAL_ERROR "RL_SANITIZE is '${RL_SANITIZE}': it takes address, fuzzer or nothing")
endif()
