# Sanitizer and fuzzing builds (the asan, fuzz and tsan presets). Included from the top level,
# before any target, so that every library, test and FMU is instrumented alike.

if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # libstdc++ 12 defines std::expected only when __cpp_concepts >= 202002L. Clang implements
  # what <expected> needs (P0848, conditionally trivial special members) from version 16 on but
  # announces 202002L only from 19 on; 14 and 15 cannot compile <expected> at all.
  if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 16)
    message(FATAL_ERROR "clang ${CMAKE_CXX_COMPILER_VERSION} cannot compile libstdc++'s <expected>; "
                        "use clang-16 (scripts/setup installs it) or GCC")
  elseif(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 19)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-U__cpp_concepts> $<$<COMPILE_LANGUAGE:CXX>:-D__cpp_concepts=202002L>)
  endif()
endif()

if(IMP_SANITIZE AND IMP_TSAN)
  message(FATAL_ERROR "IMP_SANITIZE (ASan) and IMP_TSAN exclude each other")
endif()
if(IMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(IMP_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(IMP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "IMP_FUZZ needs clang (libFuzzer); the fuzz preset selects clang-16")
  endif()
  # Coverage feedback in everything; only the harnesses link libFuzzer's main (-fsanitize=fuzzer),
  # so the ordinary tests of this build run as an ASan + UBSan suite.
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=fuzzer-no-link)
endif()
