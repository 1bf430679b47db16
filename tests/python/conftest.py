# The pytest suites of the Python module (python/). ctest runs each file with PYTHONPATH
# on the build's module, PINPOINT_BIN the build's pinpoint command and PINPOINT_TEST_OUT
# a folder of the build for what a test writes (nothing outside the repository is read).
import os
import pathlib

import pytest


@pytest.fixture(scope="session")
def out_dir():
    root = os.environ.get("PINPOINT_TEST_OUT")
    if not root:
        pytest.fail("PINPOINT_TEST_OUT is not set: run the suites through ctest (-R python)")
    path = pathlib.Path(root)
    path.mkdir(parents=True, exist_ok=True)
    return path


@pytest.fixture(scope="session")
def pinpoint_bin():
    path = os.environ.get("PINPOINT_BIN")
    if not path or not os.access(path, os.X_OK):
        pytest.fail("PINPOINT_BIN does not name the build's pinpoint command: run the suites through ctest (-R python)")
    return path


@pytest.fixture(scope="session", autouse=True)
def default_world():
    """An environment of the embedded defaults held for the whole session: the world
    (terrain, radiance map) is built once per configuration while one holder keeps it
    (the module's world cache), instead of once per test."""
    import pinpoint

    return pinpoint.Env()
