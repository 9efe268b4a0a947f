"""The printed summary warns when a membrane run ended with film through film, and only then."""

import pytest
from rich.console import Console

from seadeploy.summary import print_summary


@pytest.mark.parametrize("faces, warned", [(0, False), (None, False), (12, True)])
def test_inflation_summary_warns_on_penetrated_faces(faces, warned):
    res = {"scenario": {"name": "t", "scene": "inflation", "seed": 0},
           "inflation": {"model": "membrane", "deploy_time_s": 14.6, "penetrated_faces": faces},
           "timing": {"wall_s": 1.0}}
    c = Console(record=True, width=200)
    print_summary(res, c)
    text = c.export_text()
    assert ("film through film" in text) is warned
    if warned:
        assert "up to 12" in text
