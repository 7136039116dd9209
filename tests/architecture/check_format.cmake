# cmake -DROOT=<repo> -P check_format.cmake: every C++ file of engine/, ui/, app/ and tests/ is formatted as
# the repository's .clang-format says (clang-format --dry-run -Werror); fails listing the files that are not,
# with the command that formats them. Where clang-format is not installed it says so and ctest counts the
# test as skipped (SKIP_REGULAR_EXPRESSION in CMakeLists.txt).
find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
if(NOT CLANG_FORMAT)
  message("clang-format not found (Debian: clang-format, installed by scripts/install-deps.sh): skipped")
  return()
endif()
file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/engine/*.cpp ${ROOT}/engine/*.h ${ROOT}/ui/*.cpp ${ROOT}/ui/*.h
     ${ROOT}/app/*.cpp ${ROOT}/app/*.h ${ROOT}/tests/*.cpp ${ROOT}/tests/*.h)
set(bad "")
foreach(f ${files})
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${f} WORKING_DIRECTORY ${ROOT}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    list(APPEND bad ${f})
  endif()
endforeach()
list(LENGTH files n)
if(bad)
  list(JOIN bad "\n  " listing)
  message(FATAL_ERROR "not formatted as .clang-format says (clang-format -i FILE):\n  ${listing}")
endif()
message("${n} files formatted as .clang-format says")
