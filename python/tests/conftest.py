"""Fixtures of the Python module's tests: the tfwarp command built beside the module (the
answers are checked against it), the project's media, and the shared captures."""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MEDIA = ROOT / "media"
SHARED_MOTION = ROOT.parent / "shared" / "media" / "motion"


@pytest.fixture
def cli():
    """Runs `tfwarp ARGS...` and returns its completed process (checked)."""
    exe = os.environ.get("TFWARP_CLI")
    if not exe:
        pytest.fail("TFWARP_CLI (the tfwarp binary to compare with) is not set; run through ctest")

    def run(*args):
        return subprocess.run([exe, *map(str, args)], check=True, capture_output=True, text=True)

    return run


@pytest.fixture
def shared_motion():
    """The shared captures' folder: missing, the test is skipped, or fails when CI is set."""
    if SHARED_MOTION.is_dir():
        return SHARED_MOTION
    if os.environ.get("CI"):
        pytest.fail(f"shared test data missing in CI: {SHARED_MOTION}")
    pytest.skip(f"shared test data not found at {SHARED_MOTION}")
