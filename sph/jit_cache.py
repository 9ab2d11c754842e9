"""An on-disk cache of the CPU backend's compiled loops, keyed by all they are compiled from.

Compiling a scene specification's loops costs 15-20 s on two cores, in every process
(each CLI call, test process and dask worker); loading them from this cache ~1 s. numba's
own `cache=True` cannot serve them: they are closures over the scene's bodies, its key
hashes the closure's contents, and a dispatcher pickles with a per-process uuid, so every
process would miss. Nor does numba notice a change in another file, and the loops compile
in code from the package's other modules (bodies, pairs, terms, kernels...). The key here is the scene's compile key,
the bytes of every module of this package, numba's version and the compile options read
from its config; numba adds the signature (so the precision), the CPU and its features,
and drops an entry when the stamp of the file defining the function changes.

Each key has an index file of its own: numba numbers a function's data files by counting
the entries of its index, so two processes saving different keys at once could take the
same data file, and a load would return the other scene's code. One key to a file, and
writers at once write the same thing (numba writes both files through a rename).
A save deletes the files of other engine sources or numba settings in its folder.
SPH_VERIFY_JIT_CACHE=0 turns it off; the files are in sph/__pycache__ (else numba's
user-wide cache directory) and safe to delete.

numba names each compiled function `qualname$N` (in its symbol too), N from a counter
that every process starts at 1. Code compiled in two processes, loaded into a third (or
loaded beside code compiled there), then defines one symbol twice with different bodies,
and the process's JIT links calls to whichever came first: a 1D scene's loops called a
2D scene's bodies and crashed, or ran and gave wrong numbers. This module starts the
counter at a random 40-bit offset instead, so that no two processes share names."""
import hashlib
import itertools
import os
import re
import secrets
from functools import lru_cache
from pathlib import Path

import numba
from numba.core.bytecode import FunctionIdentity
from numba.core.caching import FunctionCache, IndexDataCacheFile

FunctionIdentity._unique_ids = itertools.count(secrets.randbits(40) << 20)


def sources_digest(folder):
    """A hash of the names and bytes of the modules in `folder`."""
    digest = hashlib.sha256()
    for path in sorted(Path(folder).glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()


@lru_cache(maxsize=1)
def _package_digest():
    return sources_digest(Path(__file__).parent)


TAG_DIGITS, KEY_DIGITS = 12, 16  # of the tag and the key in a file's name


def build_tag():
    """What every key shares: the sources of this package, numba's version and the compile
    options read from its config. Part of the file names, so files of other tags can go."""
    c = numba.config
    parts = (_package_digest(), numba.__version__, c.OPT, c.BOUNDSCHECK, c.DEBUGINFO_DEFAULT)
    return hashlib.sha256(repr(parts).encode()).hexdigest()[:TAG_DIGITS]


def key_of(spec, name):
    """The cache key of the compiled function `name` for the scene specification `spec`."""
    return hashlib.sha256(repr((spec, name, build_tag())).encode()).hexdigest()


_FILE = re.compile(rf"-([0-9a-f]{{{TAG_DIGITS}}})-[0-9a-f]{{{KEY_DIGITS}}}\.(?:[0-9]+\.nbc|nbi)$")


def prune(folder, tag):
    """Delete this cache's files of other tags in `folder` (an edit to the engine would
    otherwise leave ~10 MB behind a suite run). A process still using one loses only a
    load: numba reads a missing index as empty and a missing data file as a miss."""
    for path in Path(folder).glob("*.nb[ic]"):
        match = _FILE.search(path.name)
        if match and match.group(1) != tag:
            path.unlink(missing_ok=True)


_PRUNED = set()


class _KeyedCache(FunctionCache):
    def __init__(self, py_func, spec):
        super().__init__(py_func)
        self._tag = build_tag()
        self._key = key_of(spec, py_func.__qualname__)
        self._cache_file = IndexDataCacheFile(self._cache_path, f"{self._impl.filename_base}-{self._tag}-{self._key[:KEY_DIGITS]}",
                                              self._impl.locator.get_source_stamp())

    def _index_key(self, sig, codegen):
        return (sig, codegen.magic_tuple(), self._key)

    def save_overload(self, sig, data):
        super().save_overload(sig, data)
        if self._cache_path not in _PRUNED:
            _PRUNED.add(self._cache_path)
            prune(self._cache_path, self._tag)


def enabled():
    return os.environ.get("SPH_VERIFY_JIT_CACHE", "1") != "0"


def install(dispatcher, spec):
    """Give `dispatcher` (not yet compiled) the keyed cache for `spec`; where numba finds
    no folder it can write to, it compiles as before."""
    if enabled():
        try:
            dispatcher._cache = _KeyedCache(dispatcher.py_func, spec)
        except RuntimeError as err:  # numba's "no locator available" (read-only install, no home)
            if "no locator available" not in str(err):
                raise
