# Project code is warning-free: warnings are errors on our targets only
# (system headers of Debian's packages come in through -isystem and are not judged).
function(pinpoint_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endfunction()
