"""The unit layer: no process, no DDS.  Every test here is marked ``unit``, and starting a process fails it (a
test that needs one belongs in tests/graph/), so ``python -m pytest tests/unit`` (or ``-m unit``) is the fast
layer a developer can run on every change."""
from __future__ import annotations

import subprocess

import pytest


def pytest_collection_modifyitems(config, items):
    for item in items:
        if "/tests/unit/" in str(item.path).replace("\\", "/"):
            item.add_marker(pytest.mark.unit)


@pytest.fixture(scope="session", autouse=True)
def _font_cache():
    """matplotlib builds its font cache (~/.cache/matplotlib) on first use by running fc-list: on a machine
    where nothing has drawn yet, the first unit test that draws would be refused for starting a process.  The
    cache is the environment's, not the test's: built once here, before the refusal below applies."""
    try:
        import matplotlib.font_manager  # noqa: F401 - importing it loads or builds the cache
    except ImportError:
        pass


@pytest.fixture(autouse=True)
def _no_process(monkeypatch, request):
    def refuse(self, *args, **kwargs):
        raise AssertionError(f"{request.node.nodeid} started a process ({(args or [kwargs.get('args')])[0]!r}): "
                             "a test that starts one belongs in tests/graph/")
    monkeypatch.setattr(subprocess.Popen, "__init__", refuse)
