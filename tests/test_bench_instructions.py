"""The callgrind reader of benchmarks/bench_instructions.py: self cost per shared object."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

from bench_instructions import _group, self_cost_by_object

pytestmark = pytest.mark.timeout(60)

# callgrind's format: compressed names "(id) name" on first use, "(id)" after; the cost line after
# calls= is the call's inclusive cost, which belongs to the callee and must not count for the caller
SAMPLE = """\
version: 1
creator: callgrind-3.19.0
positions: line
events: Ir
summary: 1175

ob=(1) /usr/bin/python3.11
fl=(1) ???
fn=(1) _PyEval_EvalFrameDefault
0 400
+2 100
cob=(2) /venv/numpy/_core/_multiarray_umath.cpython-311-x86_64-linux-gnu.so
cfi=(2) ???
cfn=(2) PyArray_MatrixProduct2
calls=3 0
* 700
-1 25

ob=(2)
fl=(2)
fn=(2)
0 300
cob=(3) /lib/x86_64-linux-gnu/libc.so.6
cfn=(3) malloc
calls=1 0
0 200

ob=(3)
fn=(3)
0 150
ob=(4) /venv/cmeel.prefix/lib/libeigenpy.so
fn=(4) eigenpy::convert
0 200

totals: 1175
"""


def test_cost_lines_count_for_the_current_object_and_calls_are_not_counted_twice(tmp_path):
    f = tmp_path / "cg.out"
    f.write_text(SAMPLE)
    cost, total = self_cost_by_object(f)
    assert total == 1175
    assert cost == {"/usr/bin/python3.11": 525,
                    "/venv/numpy/_core/_multiarray_umath.cpython-311-x86_64-linux-gnu.so": 300,
                    "/lib/x86_64-linux-gnu/libc.so.6": 150, "/venv/cmeel.prefix/lib/libeigenpy.so": 200}
    assert sum(cost.values()) == total
    assert [_group(o) for o in cost] == ["python", "numpy", "libc, libm", "eigenpy"]


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind not installed")
def test_a_real_callgrind_file_adds_up_to_its_total(tmp_path):
    out = tmp_path / "cg.%p"
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", sys.executable, "-S", "-c",
                    "sum(i * i for i in range(20000))"], check=True, capture_output=True, timeout=50)
    (f,) = tmp_path.glob("cg.*")
    cost, total = self_cost_by_object(f)
    assert total > 1_000_000  # the interpreter's start-up alone is millions of instructions
    assert sum(cost.values()) == total
    python = sum(v for o, v in cost.items() if _group(o) == "python")
    assert python > 0.5 * total  # a pure-Python loop runs in the interpreter
