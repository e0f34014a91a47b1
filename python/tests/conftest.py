import os
import pathlib

import pytest

SPECS = pathlib.Path(os.environ.get("TWTLKIT_SPECS", pathlib.Path(__file__).resolve().parents[2] / "specs"))


@pytest.fixture
def specs():
    return SPECS
