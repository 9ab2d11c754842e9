"""An on-disk cache of the CPU backend's compiled loops, keyed by all they are compiled from.

Compiling a scene specification's loops costs 15-20 s on two cores, in every process
(each CLI call, test process and dask worker); loading them from this cache ~1 s. numba's
own `cache=True` cannot serve them: they are closures over the scene's bodies, its key
hashes the closure's contents, and a dispatcher pickles with a per-process uuid, so every
process would miss. Nor does numba notice a change in another file, and the loops compile
in code from bodies.py, kernels.py and physics.py. The key here is the scene's compile key,
the bytes of every module of this package, numba's version and the compile options read
from its config; numba adds the CPU and its features, and drops the entry when cpu.py's
own stamp changes.

Each key has an index file of its own: numba numbers a function's data files by counting
the entries of its index, so two processes saving different keys at once could take the
same data file, and a load would return the other scene's code. One key to a file, and
writers at once write the same thing (numba writes both files through a rename).
SPH_VERIFY_JIT_CACHE=0 turns it off; the files are in sph/__pycache__ (else numba's
user-wide cache directory) and safe to delete."""
import hashlib
import os
from functools import lru_cache
from pathlib import Path

import numba
from numba.core.caching import FunctionCache, IndexDataCacheFile


def sources_digest(folder):
    """A hash of the names and bytes of the modules in `folder`."""
    digest = hashlib.sha256()
    for path in sorted(Path(folder).glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()


@lru_cache(maxsize=1)
def _package_digest():
    return sources_digest(Path(__file__).parent)


def key_of(spec, name):
    """The cache key of the compiled function `name` for the scene specification `spec`."""
    c = numba.config
    parts = (spec, name, _package_digest(), numba.__version__, c.OPT, c.BOUNDSCHECK, c.DEBUGINFO_DEFAULT)
    return hashlib.sha256(repr(parts).encode()).hexdigest()


class _KeyedCache(FunctionCache):
    def __init__(self, py_func, key):
        super().__init__(py_func)
        self._key = key
        self._cache_file = IndexDataCacheFile(self._cache_path, f"{self._impl.filename_base}-{key[:24]}",
                                              self._impl.locator.get_source_stamp())

    def _index_key(self, sig, codegen):
        return (sig, codegen.magic_tuple(), self._key)


def enabled():
    return os.environ.get("SPH_VERIFY_JIT_CACHE", "1") != "0"


def install(dispatcher, spec):
    """Give `dispatcher` (not yet compiled) the keyed cache for `spec`."""
    if enabled():
        dispatcher._cache = _KeyedCache(dispatcher.py_func, key_of(spec, dispatcher.py_func.__qualname__))
