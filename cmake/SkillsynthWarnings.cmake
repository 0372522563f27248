# Warnings and sanitizers for every skillsynth target: call skillsynth_target(<name>).
function(skillsynth_target target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(SKILLSYNTH_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(SKILLSYNTH_SANITIZE)
  string(REPLACE ";" "," _san "${SKILLSYNTH_SANITIZE}")
  # -fno-sanitize-recover: a UBSan finding ends the test (a failure), instead
  # of a line in the log that a passing run hides.
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_san})
endif()
