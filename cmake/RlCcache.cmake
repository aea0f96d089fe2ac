# Use ccache when it is installed: a rebuild after a clean clone then reuses the
# objects of the previous build on the same machine.
find_program(RL_CCACHE ccache)
if(RL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # Precompiled headers change the timestamps ccache keys on; these settings let
  # it cache objects built with them. They are passed at build time (an
  # environment variable set here would reach only the configure step), and
  # base_dir makes the keys independent of where the checkout lives.
  set(CMAKE_CXX_COMPILER_LAUNCHER
      "${CMAKE_COMMAND};-E;env;CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime;CCACHE_BASEDIR=${PROJECT_SOURCE_DIR};${RL_CCACHE}")
endif()
