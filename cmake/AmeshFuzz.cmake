# AMESH_FUZZ=ON: every target is compiled for libFuzzer (coverage without libFuzzer's main) with
# AddressSanitizer and UndefinedBehaviorSanitizer; tests/fuzz links its harnesses with
# -fsanitize=fuzzer. Needs clang (CMAKE_CXX_COMPILER=clang++, preset `fuzz`).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AMESH_FUZZ needs clang++ (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                      "configure with -DCMAKE_CXX_COMPILER=clang++ or use `cmake --preset fuzz`")
endif()
set(AMESH_FUZZ_SANITIZERS "address,undefined" CACHE STRING "Sanitizers of the fuzz build")
add_compile_options(-fsanitize=fuzzer-no-link,${AMESH_FUZZ_SANITIZERS} -fno-omit-frame-pointer
                    -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=${AMESH_FUZZ_SANITIZERS})
