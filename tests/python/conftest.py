import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))  # helpers such as symbolic_model


import pytest  # noqa: E402


@pytest.fixture
def rig_apps():
    """softgrip-rig and softgrip-virtual-rig, or a failure saying how to get them."""
    from rig_harness import require_apps

    return require_apps()

