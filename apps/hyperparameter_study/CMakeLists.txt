# Exercise 5: the study's modes as a library (the tests drive them too), and the executable.
add_library(rl_app_hyperparameter_study STATIC workers.cpp workshop_mode.cpp study_mode.cpp
  study_report.cpp)
target_link_libraries(rl_app_hyperparameter_study PUBLIC rl_app_runs PRIVATE yaml-cpp)
rl_target_warnings(rl_app_hyperparameter_study)

add_executable(hyperparameter_study main.cpp)
target_link_libraries(hyperparameter_study PRIVATE rl_app_hyperparameter_study)
rl_target_warnings(hyperparameter_study)
