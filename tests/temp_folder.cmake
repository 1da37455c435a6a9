# The tests' temporary folder (tests/CMakeLists.txt): every test runs with TMPDIR=${TMP}, in
# the build tree. MODE setup empties it and stamps the suite's start; MODE check lists what
# the suite left in the system temporary folder ${SYSTEM_TMP} (seatbench's files and pytest's,
# newer than the stamp) and fails naming them.
if(MODE STREQUAL "setup")
  file(REMOVE_RECURSE "${TMP}")
  file(MAKE_DIRECTORY "${TMP}")
  file(TOUCH "${TMP}/.suite-started")
elseif(MODE STREQUAL "check")
  file(GLOB left LIST_DIRECTORIES true "${SYSTEM_TMP}/seatbench*" "${SYSTEM_TMP}/.seatbench*" "${SYSTEM_TMP}/pytest-of-*")
  set(new "")
  foreach(entry IN LISTS left)
    if("${entry}" IS_NEWER_THAN "${TMP}/.suite-started")
      list(APPEND new "${entry}")
    endif()
  endforeach()
  if(new)
    list(JOIN new "\n  " shown)
    message(FATAL_ERROR "the suite left these in the system temporary folder ${SYSTEM_TMP} (a test or a "
                        "command that ignores TMPDIR):\n  ${shown}")
  endif()
  message(STATUS "nothing left in ${SYSTEM_TMP}; the tests' own files are in ${TMP}")
else()
  message(FATAL_ERROR "MODE setup or check")
endif()
