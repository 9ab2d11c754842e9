import os

import pytest

from studies.atomic import replacing, write_text


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = write_text(tmp_path / "out" / "result.json", "old")
    with pytest.raises(ZeroDivisionError):
        with replacing(path) as tmp:
            with open(tmp, "w") as f:
                f.write("half")
            1 / 0
    assert path.read_text() == "old"
    assert sorted(p.name for p in path.parent.iterdir()) == ["result.json"]


def test_a_finished_write_replaces_the_file(tmp_path):
    path = write_text(tmp_path / "result.json", "old")
    with replacing(path) as tmp:
        assert os.path.basename(tmp) == "result.json" and os.path.dirname(os.path.dirname(tmp)) == str(tmp_path)
        assert sorted(p.name for p in tmp_path.glob("*.json")) == ["result.json"]
        with open(tmp, "w") as f:
            f.write("new")
    assert path.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result.json"]
