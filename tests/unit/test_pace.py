"""A long run's progress lines (studies.run.resume.Pace)."""
from studies.run.resume import Pace


def test_a_line_says_where_the_run_is_and_how_long_is_left():
    lines = []
    pace = Pace("[1/1] spheric-test2 n = 145", lines.append, every=0.0)
    pace(0.5, 6.0, 1000)  # the first report: the pace is taken from here
    pace.start -= 50.0  # as if the run (its compile included) began 50 s ago
    pace.first = (0.5, pace.first[1] - 30.0)  # and its first report came 30 s ago
    pace(1.5, 6.0, 4200)
    assert lines == ["[1/1] spheric-test2 n = 145: t = 1.5 of 6 (25%), 4200 steps, 50 s, about 135 s left"]


def test_lines_come_at_most_once_a_period_and_not_at_the_end():
    lines = []
    pace = Pace("run", lines.append, every=3600.0)
    pace(0.1, 1.0, 1)
    pace.last -= 3600.0
    pace(1.0, 1.0, 10)  # the end: the study's own line follows
    assert lines == []
    pace(0.1, 1.0, 1)  # no progress since the first report: no pace to give
    assert lines == []
    pace(0.5, 1.0, 5)
    pace(0.6, 1.0, 6)  # within the hour of the last line
    assert len(lines) == 1
