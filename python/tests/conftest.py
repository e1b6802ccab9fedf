"""Shared by the Python tests: where the build and the source are, and a DDS
domain of this test's own (the protocol of tests/support/test_domain.hpp:
an exclusive flock on /tmp/daf_test_domains/domain_N.lock, held for the life
of the process and inherited by its children)."""
import fcntl
import os
import random

import pytest

SOURCE = os.environ.get("DAF_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
DAFCTL = os.environ.get("DAFCTL", os.path.join(SOURCE, "build", "release", "bin", "dafctl"))
SIM_BRIDGE = os.environ.get("DAF_SIM_BRIDGE", os.path.join(SOURCE, "build", "release", "bin", "daf_sim_bridge"))
MAX_DOMAIN = 232

_held = []  # the lock files' descriptors, open until the process ends


def claim_domain():
    d = os.environ.get("DAF_TEST_DOMAIN_DIR") or "/tmp/daf_test_domains"
    os.makedirs(d, mode=0o1777, exist_ok=True)
    start = random.SystemRandom().randrange(MAX_DOMAIN)
    for i in range(MAX_DOMAIN):
        domain = 1 + (start + i) % MAX_DOMAIN
        fd = os.open(os.path.join(d, f"domain_{domain}.lock"), os.O_RDWR | os.O_CREAT, 0o666)
        os.set_inheritable(fd, True)  # children hold it too
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            continue
        _held.append(fd)
        return domain
    raise RuntimeError(f"every DDS domain 1..{MAX_DOMAIN} is held by a running test")


@pytest.fixture(scope="module")
def domain():
    """A domain no other test on this machine holds, exported for child processes."""
    d = claim_domain()
    os.environ["DAF_DOMAIN_ID"] = str(d)
    os.environ["DAF_TOPIC_PREFIX"] = f"py{os.getpid()}/"
    os.environ["DAF_TRANSPORT"] = "udp"  # loopback UDP: no shared-memory files to leave behind
    return d
