# SCR_BUILD_FUZZ: the libFuzzer targets of the readers (tests/fuzz). libFuzzer is clang's, so the option
# needs clang; it builds without LibTorch and the GUI (the readers need neither). Every target is compiled
# with libFuzzer's coverage instrumentation and AddressSanitizer + UndefinedBehaviorSanitizer (clang's
# `undefined` includes float-cast-overflow), no recovery: a report ends the run as a finding. Debug build
# type (assertions of Eigen and nlohmann::json on) at -O1. scripts/fuzz.sh configures it.
if(NOT SCR_BUILD_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SCR_BUILD_FUZZ needs clang (libFuzzer is part of clang), found C++ compiler "
                      "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}: configure a fresh build folder with "
                      "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++, or run scripts/fuzz.sh")
endif()
if(SCR_WITH_TORCH OR SCR_BUILD_GUI)
  message(FATAL_ERROR "SCR_BUILD_FUZZ builds without LibTorch and the GUI: add -DSCR_WITH_TORCH=OFF -DSCR_BUILD_GUI=OFF")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                    -g -O1)
add_link_options(-fsanitize=address,undefined)
message(STATUS "SCR_BUILD_FUZZ: libFuzzer targets with ASan + UBSan (${CMAKE_CXX_COMPILER})")
