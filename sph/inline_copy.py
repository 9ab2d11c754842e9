"""One copy of an inlined function's scope, not one a block: numba 0.68's inliner deep-copies
each block of an `inline="always"` callee with a memo of its own, so every block copies
the callee's whole scope (every variable of the function) again, and a copy costs blocks
times variables. The bodies' helpers are large (the forces' pair sums 113 blocks), so
these copies were some 9 s of each scene specification's ~40 s compile.

`install()` gives the inliner's `copy` a deepcopy that shares one memo among the blocks
of one scope for the length of one inlining: the blocks then share one copied scope, as
the blocks of the function they copy share one. Other versions of numba, whose inliner
may copy differently, are left as they are."""
import copy
import threading

import numba
from numba.core import inline_closurecall, ir

VERSION = "0.68."
_local = threading.local()


def _memos():
    if not hasattr(_local, "stack"):
        _local.stack = []
    return _local.stack


class _BlockCopy:
    """Stands in for the `copy` module inside numba's inliner (its one use: deepcopy of
    the callee's blocks)."""

    @staticmethod
    def deepcopy(x, memo=None):
        stack = _memos()
        if memo is None and stack and isinstance(x, ir.Block):
            memo = stack[-1].setdefault(id(x.scope), {})
        return copy.deepcopy(x, memo)

    def __getattr__(self, name):
        return getattr(copy, name)


def _scoped(inline_ir):
    def wrapped(*args, **kwargs):
        stack = _memos()
        stack.append({})
        try:
            return inline_ir(*args, **kwargs)
        finally:
            stack.pop()
    wrapped.__wrapped__ = inline_ir
    return wrapped


def install():
    """Install the shared-memo copy once, on numba 0.68 only; True where it is in place."""
    worker = inline_closurecall.InlineWorker
    if hasattr(worker.inline_ir, "__wrapped__"):
        return True
    if not numba.__version__.startswith(VERSION) or inline_closurecall.copy is not copy:
        return False
    inline_closurecall.copy = _BlockCopy()
    worker.inline_ir = _scoped(worker.inline_ir)
    return True
