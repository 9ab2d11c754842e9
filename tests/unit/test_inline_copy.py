"""The inliner's shared-memo copy (sph.inline_copy): one scope for the blocks of one copy,
a fresh one for each inlining."""
import copy

import numba
from numba.core import compiler

from sph import inline_copy


@numba.njit(inline="always")
def _clipped(x, lo, hi):
    if x < lo:
        y = lo
    elif x > hi:
        y = hi
    else:
        y = x
    for k in range(2):
        y += 0.0 * k
    return y


@numba.njit
def _twice(a, b):
    return _clipped(a, 0.0, 1.0) + 10.0 * _clipped(b, -1.0, 0.0)


def test_installed_on_the_numba_it_was_written_for():
    assert inline_copy.install() == numba.__version__.startswith(inline_copy.VERSION)


def test_the_blocks_of_one_copy_share_one_scope():
    blocks = list(compiler.run_frontend(_clipped.py_func).blocks.values())
    assert len(blocks) > 3 and len({id(b.scope) for b in blocks}) == 1
    numbas = [copy.deepcopy(b) for b in blocks]  # held: a freed copy's id can come back for the next
    assert len({id(c.scope) for c in numbas}) == len(blocks)  # numba's own copy: one scope a block
    stack = inline_copy._memos()
    stack.append({})
    try:
        copies = [inline_copy._BlockCopy.deepcopy(b) for b in blocks]
    finally:
        stack.pop()
    assert len({id(c.scope) for c in copies}) == 1 and copies[0].scope is not blocks[0].scope
    assert sorted(copies[0].scope.localvars._con) == sorted(blocks[0].scope.localvars._con)


def test_a_function_inlined_twice_keeps_each_copy_its_own():
    assert _twice(2.0, -3.0) == 1.0 - 10.0
    assert _twice(0.5, -0.5) == 0.5 - 5.0
    assert _twice(-1.0, 2.0) == 0.0
