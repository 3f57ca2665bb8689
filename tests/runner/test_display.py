"""Progress: a bar redrawn in place on a terminal, a line per tenth of the way elsewhere."""

from __future__ import annotations

import io

from gracelang.experiments.sweep import ProgressPrinter
from gracelang.runner.display import Display, progress_text


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_text_has_the_count_the_bar_and_the_time_left() -> None:
    assert progress_text("x", 0, 4, 0.0) == "x [------------------------] 0/4, …"
    half = progress_text("x", 2, 4, 10.0, "best U = -1")
    assert "[############------------] 2/4, ~10 s left: best U = -1" in half
    assert progress_text("x", 4, 4, 12.34).endswith("4/4, 12.3 s")


def test_a_file_gets_the_first_step_and_a_line_per_tenth() -> None:
    stream = io.StringIO()
    display = Display(stream)
    for k in range(1, 101):
        display.progress("steps", k, 100)
    lines = stream.getvalue().splitlines()
    assert [line.split("] ")[1].split(",")[0] for line in lines] == [
        f"{k}/100" for k in (1, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100)
    ]  # the first step (an early ETA), then each tenth
    assert lines[-1].startswith("steps [" + "#" * 24 + "] 100/100")
    assert "\r" not in stream.getvalue()


def test_a_terminal_redraws_one_line_and_keeps_the_last() -> None:
    stream = Terminal()
    display = Display(stream)
    with display.stage("optimization", "optimizing"):
        for t in range(1, 4):
            display.iteration(t, 3, -1.5)
    text = stream.getvalue()
    assert text.count("\r\x1b[2K") >= 5 and text.count("\n") == 2  # bar done, stage done
    assert "iterations [" + "#" * 24 + "] 3/3" in text and "optimizing ... " in text


def test_sweep_progress_prints_each_trial_through_the_same_display() -> None:
    stream = io.StringIO()
    printer = ProgressPrinter(2, stream)
    assert printer.display.stream is stream
    assert stream.getvalue() == "2 trials to run\n"
