# ctest python_install: `cmake --install --component python` into a fresh prefix, then
# the installed package imported from there (PYTHONPATH=PREFIX/SITE) computes a one-way
# ANOVA whose F the check recomputes from its definition.
# -DBUILD=<build dir> -DPREFIX=<scratch prefix> -DSITE=<site dir relative to it> -DPYTHON=<python3>
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX} --component python
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install --component python failed (${rc})")
endif()
set(check [=[
import os, sys
import mixtool
assert mixtool.__file__.startswith(os.environ["PREFIX"]), mixtool.__file__
x = {"B34": [5.1, 4.9, 5.3], "A44": [6.2, 6.0, 6.4], "C44": [5.6, 5.5, 5.9]}
r = mixtool.anova(x)
mean = lambda v: sum(v) / len(v)
grand = mean([v for g in x.values() for v in g])
ssb = sum(len(g) * (mean(g) - grand) ** 2 for g in x.values())
ssw = sum((v - mean(g)) ** 2 for g in x.values() for v in g)
f = (ssb / 2) / (ssw / 6)
assert abs(r.f - f) <= 1e-12 * f, (r.f, f)
print("installed mixtool", mixtool.__version__, "in", os.path.dirname(mixtool.__file__), "F =", r.f)
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PREFIX}/${SITE} PREFIX=${PREFIX} ${PYTHON} -c "${check}"
                WORKING_DIRECTORY ${PREFIX} RESULT_VARIABLE rc)  # not the build tree's mixtool/
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed package failed (${rc})")
endif()
