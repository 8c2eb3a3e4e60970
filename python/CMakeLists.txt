# The Python package hydroservo: hydroservo/__init__.py (the Python side: result classes, docs) and
# the compiled hydroservo._core, built for Debian's interpreter (Python3_EXECUTABLE).
pybind11_add_module(_core MODULE NO_EXTRAS
  module.cc
  convert.cc
  scenario_binding.cc
  simulate_binding.cc
  linear_binding.cc
  identify_binding.cc
  sweep_binding.cc
)
target_link_libraries(_core PRIVATE hydroservo_core)
target_compile_definitions(_core PRIVATE HYDROSERVO_VERSION="${PROJECT_VERSION}")
set_target_properties(_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The build tree holds an importable package: PYTHONPATH=<build>/python.
set(HYDROSERVO_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/hydroservo)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HYDROSERVO_PYTHON_PACKAGE_DIR})
set(HYDROSERVO_PYTHON_FILES hydroservo/__init__.py hydroservo/__init__.pyi hydroservo/py.typed)
foreach(f ${HYDROSERVO_PYTHON_FILES})
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/${f} COPYONLY)
endforeach()

# cmake --install: where that interpreter installs packages itself (Debian: the site-packages of
# /usr/local, /usr/local/lib/python3.X/dist-packages; Python3_SITEARCH would be apt's own folder).
# A STRING, not a PATH: the .deb passes lib/python3/dist-packages, relative to its prefix /usr,
# which a PATH would turn into a folder of the current directory.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE python_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(HYDROSERVO_PYTHON_INSTALL_DIR ${python_platlib} CACHE STRING
    "Where cmake --install puts the hydroservo package")
install(TARGETS _core LIBRARY DESTINATION ${HYDROSERVO_PYTHON_INSTALL_DIR}/hydroservo)
install(FILES ${HYDROSERVO_PYTHON_FILES} DESTINATION ${HYDROSERVO_PYTHON_INSTALL_DIR}/hydroservo)

if(HYDROSERVO_BUILD_TESTS)
  set(python_test_env
      PYTHONPATH=${CMAKE_BINARY_DIR}/python
      PYTHONDONTWRITEBYTECODE=1
      HYDROSERVO_CLI=$<TARGET_FILE:hydroservo>
      HYDROSERVO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      MPLBACKEND=Agg)
  if(HYDROSERVO_SANITIZE)
    # The interpreter is not instrumented: ASan's runtime must be loaded first, before the module,
    # and libstdc++ with it (the interpreter does not link it, and ASan's __cxa_throw interceptor
    # finds no real one to call when the first C++ exception is thrown). CPython's own
    # allocations at exit are not leaks of ours, so leak checking is off here.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND python_test_env "LD_PRELOAD=${asan_runtime}:${cxx_runtime}"
         ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
  endif()
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                               ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES ENVIRONMENT "${python_test_env}" TIMEOUT 600)
endif()

if(HYDROSERVO_BUILD_TESTS)
  # The README's Python script, run as a user runs it (python/tests/test_readme.py checks that the
  # README holds this file's text), in a folder of its own for the figure it writes.
  set(quickstart_dir ${CMAKE_CURRENT_BINARY_DIR}/quickstart)
  file(MAKE_DIRECTORY ${quickstart_dir})
  add_test(NAME python_quickstart
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python_quickstart.py
           WORKING_DIRECTORY ${quickstart_dir})
  set_tests_properties(python_quickstart PROPERTIES ENVIRONMENT "${python_test_env}" TIMEOUT 300)
endif()
