"""What the Python tests share: the `hysim` command of the same build (HYSIM_CLI, set by ctest), to
compare the module's numbers with the command's for the same run."""
import json
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("HYSIM_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("HYSIM_CLI is not set to the hysim command (ctest sets it)")

    def run(*args):
        done = subprocess.run([path, *args, "--json"], capture_output=True, text=True, timeout=120)
        return done.returncode, json.loads(done.stdout)

    return run
