# Looks, quietly, for what the Python module needs: a Python 3 interpreter with NumPy
# and its headers, and pybind11. Sets MIX_PYTHON_FOUND. When the first interpreter on
# PATH lacks NumPy (a pyenv or virtualenv shim) and none was named with
# -DPython3_EXECUTABLE=..., the system's /usr/bin/python3 (Debian's python3-numpy) is tried.
set(MIX_PYTHON_FOUND OFF)
set(_mix_python_given OFF)
if(DEFINED Python3_EXECUTABLE)
  set(_mix_python_given ON)
endif()
find_package(Python3 3.7 COMPONENTS Interpreter Development.Module NumPy QUIET)
if(NOT Python3_FOUND AND NOT _mix_python_given AND EXISTS /usr/bin/python3)
  foreach(v _Python3_EXECUTABLE _Python3_INCLUDE_DIR _Python3_NumPy_INCLUDE_DIR _Python3_INTERPRETER_PROPERTIES
            _Python3_INTERPRETER_SIGNATURE _Python3_DEVELOPMENT_MODULE_SIGNATURE)
    unset(${v} CACHE)
  endforeach()
  unset(Python3_EXECUTABLE)  # the first search set it
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the mixtool module" FORCE)
  find_package(Python3 3.7 COMPONENTS Interpreter Development.Module NumPy QUIET)
endif()
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(MIX_PYTHON_FOUND ON)
  endif()
endif()
# Off by default under the sanitizers: an ASan-instrumented extension cannot be loaded
# into an uninstrumented interpreter.
set(MIX_PYTHON_DEFAULT ${MIX_PYTHON_FOUND})
if(MIX_SANITIZE)
  set(MIX_PYTHON_DEFAULT OFF)
endif()
