# write_if_changed(FILE TEXT): FILE holds TEXT afterwards, rewritten only when it held something
# else, so that what depends on a generated file rebuilds only when its contents changed.
# Included by the build-time scripts cmake/Version.cmake and cmake/EmbedText.cmake.
function(write_if_changed file text)
  set(old "")
  if(EXISTS "${file}")
    file(READ "${file}" old)
  endif()
  if(NOT old STREQUAL text)
    file(WRITE "${file}" "${text}")
  endif()
endfunction()
