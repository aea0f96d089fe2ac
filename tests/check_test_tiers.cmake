# Fails, naming them, when a GoogleTest program holds tests that are in no tier:
# whose suite name ends with "_" and none of TIERS (the rule is at the top of
# tests/CMakeLists.txt). Run after each link of a test program:
#   cmake -DTEST_EXECUTABLE=<program> "-DTIERS=Unit Reference Learning App" -P check_test_tiers.cmake
separate_arguments(tiers UNIX_COMMAND "${TIERS}")
set(patterns "")
foreach(tier IN LISTS tiers)
  list(APPEND patterns "*_${tier}.*")
endforeach()
list(JOIN patterns ":" filter)

# The tiers' own TEST_FILTER patterns, negated: the tests that no tier picks up.
execute_process(COMMAND "${TEST_EXECUTABLE}" --gtest_list_tests "--gtest_filter=-${filter}"
                OUTPUT_VARIABLE listing ERROR_VARIABLE errors RESULT_VARIABLE result TIMEOUT 60)
get_filename_component(program "${TEST_EXECUTABLE}" NAME)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "${program} --gtest_list_tests failed (${result}):\n${listing}${errors}")
endif()

# Suite lines end with '.' (and maybe "# TypeParam = ..."); test lines are indented.
string(REGEX REPLACE "[][;]" "_" listing "${listing}")
string(REPLACE "\n" ";" lines "${listing}")
set(untiered "")
foreach(line IN LISTS lines)
  if(line MATCHES "^([^ ]+)\\.( +#.*)?$")
    set(suite "${CMAKE_MATCH_1}")
  elseif(line MATCHES "^  ([^ ]+)")
    string(APPEND untiered "  ${suite}.${CMAKE_MATCH_1}\n")
  endif()
endforeach()
if(untiered)
  list(JOIN tiers ", _" names)
  message(FATAL_ERROR "${program}: these tests are in no test tier:\n${untiered}"
                      "End each suite name with its tier, one of _${names} "
                      "(e.g. TEST(ReplayBuffer_Unit, ...)); the rule is at the top of "
                      "tests/CMakeLists.txt.")
endif()
