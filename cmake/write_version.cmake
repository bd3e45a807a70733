# Run at every build (the slump_version target of common/CMakeLists.txt), not
# only when the build is configured: writes the version of the source tree
# as it is when the executables are linked (git describe --always --dirty;
# the project's version outside a git checkout) into OUTPUT. configure_file
# leaves OUTPUT untouched when the text is the same, so an unchanged tree
# recompiles nothing.
#
#   cmake -DSOURCE_DIR=... -DPROJECT_VERSION=... -DINPUT=... -DOUTPUT=...
#         -P write_version.cmake
set(SLUMP_VERSION_TEXT ${PROJECT_VERSION})
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS ${SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
    WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE _git_describe
    RESULT_VARIABLE _git_result OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_git_result EQUAL 0 AND _git_describe)
    set(SLUMP_VERSION_TEXT "${PROJECT_VERSION} (git ${_git_describe})")
  endif()
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)
