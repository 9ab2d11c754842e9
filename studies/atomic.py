"""Every output is written in a temporary folder beside it and renamed into place, so
that a crash leaves the old file or the new one, never half of one."""
import contextlib
import os
from pathlib import Path
import tempfile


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


def write_text(path, text):
    with replacing(path) as tmp:
        Path(tmp).write_text(text)
    return Path(path)
