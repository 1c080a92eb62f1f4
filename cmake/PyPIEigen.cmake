# Eigen from PyPI (cmeel-eigen) keeps its CMake config under <site>/cmeel.prefix/share/eigen3/cmake,
# where CMake does not look. Put every cmeel.prefix folder on the sys.path of the Python that runs
# the build on CMAKE_PREFIX_PATH. In an isolated pip build that Python sees the build environment
# (where the build requirement cmeel-eigen lives) on its sys.path, unlike sysconfig's purelib.
# Without Python_EXECUTABLE it is the first python3 on PATH (an active virtual environment's). The
# search result is a cache variable of its own: find_program skips the search when its variable is
# already set, even to "".
if(DEFINED Python_EXECUTABLE)
  set(_divecore_python "${Python_EXECUTABLE}")
elseif(DEFINED Python3_EXECUTABLE)
  set(_divecore_python "${Python3_EXECUTABLE}")
else()
  find_program(DIVECORE_EIGEN_PYTHON NAMES python3 python DOC "The Python whose cmeel.prefix folders may hold Eigen")
  set(_divecore_python "${DIVECORE_EIGEN_PYTHON}")
endif()
if(_divecore_python)
  execute_process(
    COMMAND "${_divecore_python}" -c
      "import os, sys; print(';'.join(p for p in (os.path.join(s, 'cmeel.prefix') for s in sys.path if s) if os.path.isdir(p)))"
    OUTPUT_VARIABLE _divecore_cmeel OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _divecore_rc)
  if(_divecore_rc EQUAL 0 AND _divecore_cmeel)
    list(REMOVE_DUPLICATES _divecore_cmeel)
    message(STATUS "divecore: PyPI Eigen prefixes: ${_divecore_cmeel}")
    list(PREPEND CMAKE_PREFIX_PATH ${_divecore_cmeel})
  endif()
endif()
