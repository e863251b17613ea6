# Warning set shared by every ringguard target. No -ffast-math anywhere: models/ and rt/
# must give bit-reproducible, IEEE-conforming results (STYLE.md habit 7); a test in
# tests/unit/test_build_flags.cpp checks that the models and rt builds do not define
# __FAST_MATH__.
function(ringguard_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(RINGGUARD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
