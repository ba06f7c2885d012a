# swicp_sweep's tests are pytest files run by an interpreter that has pytest (python3 on PATH may be a
# build without it; Debian's /usr/bin/python3 has python3-pytest). No such interpreter = a failing test,
# never a silent pass.
set(_sweep_python "")
foreach(_candidate /usr/bin/python3 python3)
  find_program(_sweep_probe NAMES ${_candidate} NO_CACHE)
  if(_sweep_probe AND NOT _sweep_python)
    execute_process(COMMAND "${_sweep_probe}" -c "import pytest" RESULT_VARIABLE _sweep_rc OUTPUT_QUIET ERROR_QUIET)
    if(_sweep_rc EQUAL 0)
      set(_sweep_python "${_sweep_probe}")
    endif()
  endif()
  unset(_sweep_probe)
endforeach()

set(_sweep_suites plan_stats local parallel slurm report tune)
foreach(_suite IN LISTS _sweep_suites)
  if(_sweep_python)
    add_test(NAME test_sweep_${_suite}
             COMMAND "${_sweep_python}" -m pytest -q -rs -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/test_${_suite}.py")
    set_tests_properties(test_sweep_${_suite} PROPERTIES
      ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;SWICP_SWEEP_BIN_DIR=${CMAKE_BINARY_DIR}/apps;SWICP_SWEEP_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp"
      TIMEOUT 300)
  else()
    add_test(NAME test_sweep_${_suite}
             COMMAND sh -c "echo 'test_sweep: no python3 with pytest found (install python3-pytest)' >&2; exit 1")
  endif()
endforeach()
set_tests_properties(test_sweep_slurm PROPERTIES RUN_SERIAL ON)
