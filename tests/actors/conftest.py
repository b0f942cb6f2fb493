"""One Ray for the session (small, quiet, temp dir under /tmp) and one test site."""

from __future__ import annotations

import os
import tempfile

import pytest

from tests.actors.support import WalkSite


@pytest.fixture(scope="session")
def ray_session():
    from actors.runtime import quiet_env

    quiet_env()
    import ray

    os.chdir(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    tmp = tempfile.mkdtemp(prefix="rw-ray-", dir="/tmp")
    ray.init(num_cpus=2, include_dashboard=False, object_store_memory=200 * 2**20, log_to_driver=False,
             _temp_dir=tmp)
    yield ray
    ray.shutdown()


@pytest.fixture(scope="session")
def walk_site():
    site = WalkSite().start()
    yield site
    site.stop()
