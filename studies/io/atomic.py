"""Every output is written in a temporary folder beside it and renamed into place, so
that a crash leaves the old file or the new one, never half of one."""
import contextlib
import os
from pathlib import Path
import tempfile

from studies.io.errors import InputError


@contextlib.contextmanager
def replacing(path):
    """A path of the same name in a new hidden folder beside `path`, renamed to `path`
    when the block ends; the folder goes either way. The same name, because matplotlib
    and Pillow pick the format by the suffix, and a glob for finished files (`*.nc`)
    must not find an unfinished one."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp") as folder:
        tmp = os.path.join(folder, path.name)
        yield tmp
        os.replace(tmp, path)


@contextlib.contextmanager
def replacing_folder(path):
    """A new empty folder beside `path`, which takes its place when the block ends; an
    older folder there is moved aside first and removed after, so a reader finds the old
    folder or the new one whole."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp") as folder:
        new = os.path.join(folder, "new")
        os.mkdir(new)
        yield new
        if path.exists():
            os.replace(path, os.path.join(folder, "old"))
        os.replace(new, path)


def write_text(path, text):
    with replacing(path) as tmp:
        Path(tmp).write_text(text)
    return Path(path)


def check_writable(path, field):
    """An InputError naming `field` unless a file or folder can be made at `path`, asked
    before the work starts, so that a long run does not end on a path it cannot write:
    a trial folder goes in the nearest folder that exists, and is removed."""
    path = Path(path)
    there = path
    while not there.exists() and there != there.parent:
        there = there.parent
    if there == path and not path.is_dir():
        there = path.parent
    if not there.is_dir():
        raise InputError(f"{field} = {str(path)!r}: {there} is not a folder")
    try:
        tempfile.TemporaryDirectory(dir=there, prefix=".sph-verify-probe.").cleanup()
    except OSError as err:
        raise InputError(f"{field} = {str(path)!r}: cannot write in {there} ({err.strerror})") from None
