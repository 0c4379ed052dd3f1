"""The console's progress bar counts the designs a study runs, not design-excitation pairs."""

from __future__ import annotations

import io

from workbench.studies.sensitivity.run import design_progress


def test_the_progress_total_is_the_number_of_designs_run():
    # 9728 designs at three excitations: 29184 work units of the evaluation, shown as 9728 designs
    buf = io.StringIO()
    with design_progress(9728, 29184, "j6h36_sobol: evaluating", True, file=buf) as advance:
        for _ in range(3):
            for k in range(0, 9728, 2048):
                advance(min(2048, 9728 - k))
        assert advance.bar.total == 9728 and round(advance.bar.n) == 9728
    text = buf.getvalue()
    assert "/9728 design" in text and "29184" not in text and "3 excitations" in text


def test_one_pass_counts_one_unit_per_design():
    buf = io.StringIO()
    with design_progress(40, 40, "x", True, file=buf) as advance:
        advance(25)
        assert advance.bar.n == 25 and advance.bar.total == 40
    assert "/40 design " in buf.getvalue()
