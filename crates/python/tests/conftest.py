"""Shared fixtures of the Python package's tests: the repository's files,
the external conformance data (skipped with a note on a clone without it,
required when FUZZYNAV_CONFORMANCE names its folder, as in the Rust tests),
the command-line binary, and one local Ray for the whole session."""

import os
import pathlib
import shutil

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
ENV = "FUZZYNAV_CONFORMANCE"


def conformance(sub: str) -> pathlib.Path:
    """``$FUZZYNAV_CONFORMANCE/sub`` (default ``../shared/conformance/sub``
    beside the repository): skip when absent and not required, fail when
    the variable names a folder without it."""
    var = os.environ.get(ENV)
    root = pathlib.Path(var) if var else REPO.parent / "shared" / "conformance"
    d = root / sub
    if d.is_dir():
        return d
    if var:
        pytest.fail(f"conformance data missing: {d} does not exist ({ENV} names the folder that must hold {sub}/)")
    pytest.skip(f"skipped: set {ENV} to the folder holding {sub}/ (looked in {d})")


def optional_conformance(sub: str):
    """As :func:`conformance`, but None (after a note) where a test can go
    on without the data."""
    var = os.environ.get(ENV)
    root = pathlib.Path(var) if var else REPO.parent / "shared" / "conformance"
    if (root / sub).is_dir() or var:
        return conformance(sub)
    print(f"note: {root / sub} absent; going on without it")
    return None


@pytest.fixture
def barn_dir() -> pathlib.Path:
    return conformance("barn/worlds")


@pytest.fixture(scope="session")
def fuzzynav_bin() -> str:
    """The command-line binary: $FUZZYNAV_BIN, else target/debug/fuzzynav
    (scripts/test has just built it), else the one on PATH."""
    for cand in (os.environ.get("FUZZYNAV_BIN"), REPO / "target" / "debug" / "fuzzynav"):
        if cand and os.access(cand, os.X_OK):
            return str(cand)
    found = shutil.which("fuzzynav")
    if not found:
        pytest.skip("skipped: no fuzzynav binary (cargo build -p fuzzynav, or set FUZZYNAV_BIN)")
    return found


@pytest.fixture(scope="session")
def local_ray():
    """One local Ray of two CPUs for every test that needs it."""
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
             configure_logging=False)
    yield ray
    ray.shutdown()
