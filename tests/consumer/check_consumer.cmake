# Builds the consumer project against the mipwarp build at BUILD_DIR as the
# README tells a user to, then runs it. FROM=install: `cmake --install` into
# WORK_DIR/prefix, found through CMAKE_PREFIX_PATH; FROM=build-tree: the build
# tree itself, -Dmipwarp_DIR=BUILD_DIR/modules/mipwarp. Either way the consumer
# must have found mipwarp where it was pointed, not elsewhere on the machine.
# TOOLCHAIN and EMULATOR: a cross build's (its CMAKE_TOOLCHAIN_FILE, and its
# CMAKE_CROSSCOMPILING_EMULATOR as one string), empty for a native one.
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}")
  endif()
endfunction()
if(FROM STREQUAL "install")
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix --component Unspecified)
  set(where -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
  set(expected ${WORK_DIR}/prefix/lib/cmake/mipwarp)
elseif(FROM STREQUAL "build-tree")
  set(where -Dmipwarp_DIR=${BUILD_DIR}/modules/mipwarp)
  set(expected ${BUILD_DIR}/modules/mipwarp)
else()
  message(FATAL_ERROR "FROM must be install or build-tree, not '${FROM}'")
endif()
if(TOOLCHAIN)
  list(APPEND where --toolchain ${TOOLCHAIN})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -G Ninja ${where})
file(STRINGS ${WORK_DIR}/build/CMakeCache.txt found REGEX "^mipwarp_DIR:")
string(REGEX REPLACE "^mipwarp_DIR:[A-Z]+=" "" found "${found}")
file(REAL_PATH "${found}" found)
file(REAL_PATH "${expected}" expected)
if(NOT found STREQUAL expected)
  message(FATAL_ERROR "the consumer found mipwarp at ${found}, not at ${expected}")
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
run(${emulator} ${WORK_DIR}/build/consumer)
