add_subdirectory(common)
add_subdirectory(rl_env)
add_subdirectory(frozen_lake)
add_subdirectory(workshop)
