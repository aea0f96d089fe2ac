# Use ccache when it is installed: a rebuild after a clean clone then reuses the
# objects of the previous build on the same machine.
find_program(RL_CCACHE ccache)
if(RL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${RL_CCACHE}")
  # Precompiled headers change the timestamps ccache keys on; these settings let
  # it cache objects built with them.
  set(ENV{CCACHE_SLOPPINESS} "pch_defines,time_macros,include_file_mtime,include_file_ctime")
endif()
