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
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${_san})
endif()
