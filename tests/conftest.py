import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def bounds():
    from reports.thresholds import load

    return load()
