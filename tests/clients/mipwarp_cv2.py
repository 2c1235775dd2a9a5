"""A pytest plugin that runs a cv2 client's tests on mipwarp's warps.

    pytest -p mipwarp_cv2 --warps=mipwarp --warp-results=out.json [--only-reaching=cv2.json]

Loaded with -p, it replaces cv2.warpPerspective and cv2.warpAffine before any
conftest or test module is imported (so before the client imports cv2's
functions), with mipwarp's (--warps=mipwarp: a mipwarp.patch_cv2 block open for
the session) or with cv2's own (--warps=cv2), each behind a wrapper that counts
the calls. It writes every test's outcome
and whether it reached a warp to --warp-results; --only-reaching runs only the
tests that reached a warp in an earlier results file. Works under pytest-xdist.
"""

import functools
import json
import sys

import pytest

WARPS = ("warpPerspective", "warpAffine")

_calls = 0  # warp calls since the current test started (one test at a time per process)
_session = None  # the mipwarp.patch_cv2 block of --warps=mipwarp


def pytest_addoption(parser):
    group = parser.getgroup("mipwarp_cv2")
    group.addoption("--warps", choices=("cv2", "mipwarp"), default="cv2",
                    help="whose warpPerspective / warpAffine cv2's names call")
    group.addoption("--warp-results", metavar="PATH", help="write each test's outcome and warp calls here (JSON)")
    group.addoption("--only-reaching", metavar="PATH", help="run only the tests that reached a warp in this results file")


def _counted(function):
    @functools.wraps(function)
    def counted(*args, **kwargs):
        global _calls
        _calls += 1
        return function(*args, **kwargs)

    return counted


@pytest.hookimpl(tryfirst=True)
def pytest_load_initial_conftests(early_config, parser, args):
    """Replaces the warps before the first conftest, and so the client, is imported."""
    import cv2

    assert not any(m.split(".")[0] in ("albumentations", "albucore") for m in sys.modules), \
        "mipwarp_cv2 must be loaded (-p) before the client is imported"
    if early_config.known_args_namespace.warps == "mipwarp":
        import mipwarp

        # The session's block, open until pytest_unconfigure, in the main thread that runs the tests.
        global _session
        _session = mipwarp.patch_cv2()
        _session.__enter__()
    for name in WARPS:
        setattr(cv2, name, _counted(getattr(cv2, name)))


def pytest_unconfigure(config):
    if _session is not None:
        _session.__exit__(None, None, None)


def pytest_report_header(config):
    import cv2
    import mipwarp

    return [f"mipwarp_cv2: cv2.{WARPS[0]} and cv2.{WARPS[1]} are {config.getoption('warps')}'s "
            f"(cv2 {cv2.__version__}, mipwarp {mipwarp.__version__} from {mipwarp.__file__})"]


def pytest_collection_modifyitems(config, items):
    path = config.getoption("only_reaching")
    if not path:
        return
    with open(path) as f:
        reaching = {test for test, r in json.load(f)["tests"].items() if r["warp_calls"]}
    keep = [item for item in items if item.nodeid in reaching]
    config.hook.pytest_deselected(items=[item for item in items if item.nodeid not in reaching])
    items[:] = keep


def pytest_runtest_setup(item):
    global _calls
    _calls = 0


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    # The count travels to the xdist controller with the report.
    report = (yield).get_result()
    report.user_properties = [*report.user_properties, ("warp_calls", _calls)]


class _Results:
    """Each test's outcome (failed if any phase failed) and warp calls, gathered where reports arrive."""

    def __init__(self, config):
        self.config = config
        self.tests = {}

    def pytest_runtest_logreport(self, report):
        r = self.tests.setdefault(report.nodeid, {"outcome": "passed", "warp_calls": 0, "message": ""})
        calls = dict(report.user_properties).get("warp_calls", 0)
        r["warp_calls"] = max(r["warp_calls"], calls)
        if report.failed and r["outcome"] != "failed":
            r["outcome"] = "failed"
            r["message"] = _summary(report)
        elif report.skipped and r["outcome"] == "passed":
            r["outcome"] = "skipped"

    def pytest_sessionfinish(self, session):
        import cv2
        import mipwarp

        with open(self.config.getoption("warp_results"), "w") as f:
            json.dump({"warps": self.config.getoption("warps"), "cv2": cv2.__version__,
                       "mipwarp": mipwarp.__version__, "tests": self.tests}, f, indent=0, sort_keys=True)


def _summary(report):
    """The failure's last exception line, which names its cause."""
    crash = getattr(report.longrepr, "reprcrash", None)
    text = crash.message if crash else str(report.longrepr)
    return text.strip().splitlines()[0][:300] if text.strip() else ""


def pytest_configure(config):
    # Only where the reports are gathered: the controller under xdist, or a plain run.
    if config.getoption("warp_results") and not hasattr(config, "workerinput"):
        config.pluginmanager.register(_Results(config), "mipwarp_cv2_results")
