"""The Python tests' hypothesis profiles and fixtures (their helpers are in
helpers.py).

The default profile gives the same verdict on every run of a commit: the
examples are derived from each test's code (derandomize), their number is
fixed, and no database is read or written. `pytest --hypothesis-profile=explore`
draws fresh examples, 20 times as many, and keeps what fails in a database
outside the work tree, like the patch files a failure writes (run it before a
release, and pin what it finds with @example).
"""

import os

# Read on hypothesis' first use of its storage, which comes after this import.
os.environ.setdefault("HYPOTHESIS_STORAGE_DIRECTORY", os.path.join(
    os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "mipwarp", "hypothesis"))

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402
from hypothesis.database import DirectoryBasedExampleDatabase  # noqa: E402
from helpers import random_image  # noqa: E402

_PROPERTY = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("default", derandomize=True, max_examples=300, database=None, **_PROPERTY)
settings.register_profile("explore", derandomize=False, max_examples=6000, **_PROPERTY, database=
                          DirectoryBasedExampleDatabase(os.path.join(os.environ["HYPOTHESIS_STORAGE_DIRECTORY"],
                                                                     "examples")))
settings.load_profile("default")  # --hypothesis-profile replaces it after this file is read


@pytest.fixture
def image():
    return random_image((48, 64, 3), np.uint8)
