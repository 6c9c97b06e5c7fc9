"""Learning-curve figures: read from a run's CSV, smoothed as documented, written as PNG."""

from __future__ import annotations

import numpy as np
import pytest

from hiprl.artifacts import CurveWriter
from hiprl.learning.a3c import CURVE_FIELDS
from hiprl.runner.figures import Curve, learning_curve_figure, main, trailing_mean


def write_run(run_dir, scores):
    writer = CurveWriter(run_dir, CURVE_FIELDS, "hierarchical_steps")
    for index, score in enumerate(scores):
        writer.write({"hierarchical_steps": 100 * (index + 1), "episodes": 20 * (index + 1), "success": score,
                      "return": 2 * score - 1})
    return run_dir


def test_trailing_mean_averages_each_value_with_those_before_it():
    np.testing.assert_allclose(trailing_mean(np.array([0.0, 1.0, 2.0, 3.0]), 2), [0.0, 0.5, 1.5, 2.5])


def test_a_run_reaches_a_level_where_its_smoothed_score_first_does(tmp_path):
    curve = Curve.read(write_run(tmp_path / "run", [0.1, 0.2, 0.9, 0.2, 0.9, 0.9]))
    assert curve.name == "run" and list(curve.steps) == [100, 200, 300, 400, 500, 600]
    assert curve.first_reaching(0.5, window=1) == 300
    assert curve.first_reaching(0.7, window=2) == 600  # 0.55 at 300 and 400, 0.55 at 500, 0.9 at 600
    assert curve.first_reaching(0.95, window=1) is None


def test_the_figure_is_a_png_with_levels_and_marks(tmp_path):
    curve = Curve.read(write_run(tmp_path / "run", list(np.linspace(0, 0.8, 40))))
    out = learning_curve_figure([curve], tmp_path / "figures" / "curve.png", {"Planner Only": 0.5}, "accuracy",
                                marks={1000: "1k"})
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_command_line_reports_when_each_level_is_reached(tmp_path, capsys):
    run = write_run(tmp_path / "run", [0.1, 0.6, 0.7])
    main([str(run), "--out", str(tmp_path / "c.png"), "--level", "Planner Only=0.5", "--smooth", "1"])
    assert "run: reaches Planner Only (50.0%) at 200 steps" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main([str(run), "--out", str(tmp_path / "c.png"), "--level", "0.5"])
