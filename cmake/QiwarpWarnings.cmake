# Warnings as errors for the project's own code only (third-party headers are SYSTEM includes).
function(qiwarp_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()
