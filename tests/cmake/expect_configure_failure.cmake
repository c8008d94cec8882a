# cmake -DSOURCE=<dir> -DBINARY=<dir> -DFG_SOURCE_DIR=<dir> -DEXPECT=<text> [-DCASE=<name>]
#       -P expect_configure_failure.cmake
# Configures SOURCE, which must fail with EXPECT in its output: mistakes in a pass family's
# CMakeLists stop the build at configure time, with a message that names them. CASE, when given,
# reaches SOURCE as FG_CASE, for a folder that holds several mistakes.
file(REMOVE_RECURSE ${BINARY})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BINARY} -DFG_SOURCE_DIR=${FG_SOURCE_DIR} -DFG_CASE=${CASE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "configuring ${SOURCE} succeeded; it should have failed with: ${EXPECT}")
endif()
# CMake wraps long messages: compare with every run of white space made one space.
string(REGEX REPLACE "[ \t\r\n]+" " " text "${out}${err}")
string(FIND "${text}" "${EXPECT}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "configuring ${SOURCE} failed, but without '${EXPECT}':\n${out}${err}")
endif()
message(STATUS "failed as expected: ${EXPECT}")
