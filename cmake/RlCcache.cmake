# Use ccache when it is installed: a rebuild after a clean clone then reuses the
# objects of the previous build on the same machine.
find_program(RL_CCACHE ccache)
if(RL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # Precompiled headers change the timestamps ccache keys on; these settings let
  # it cache objects built with them. They are passed at build time (an
  # environment variable set here would reach only the configure step), and
  # base_dir makes the keys independent of where the checkout lives. With -g
  # (the sanitizer and fuzz builds) ccache also keys on the working folder,
  # because the debug information records it; nohashdir drops that, so a fresh
  # clone's sanitizer builds reuse this machine's objects. Their debug
  # information may then name the other checkout's folder, which only changes
  # the paths a sanitizer report prints.
  set(CMAKE_CXX_COMPILER_LAUNCHER
      "${CMAKE_COMMAND};-E;env;CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime;CCACHE_BASEDIR=${PROJECT_SOURCE_DIR};CCACHE_NOHASHDIR=1;${RL_CCACHE}")
endif()
