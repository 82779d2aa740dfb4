"""Concurrent test runs never share a ROS domain: a claimed id is skipped by the next claimant."""
import os
import subprocess
import sys
import textwrap

import pytest

import ros_domain


def test_this_run_owns_its_domain():
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert int(os.environ["ROS_DOMAIN_ID"]) in ros_domain.DOMAINS


@pytest.mark.skipif(ros_domain.claimed is None, reason="ROS_DOMAIN_ID was set from outside")
def test_another_process_asking_for_our_domain_gets_another():
    script = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {os.path.dirname(ros_domain.__file__)!r})
        import ros_domain
        print(ros_domain.claim_domain(first={ros_domain.claimed})[0])
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         timeout=60, check=True).stdout
    assert int(out) in ros_domain.DOMAINS and int(out) != ros_domain.claimed


def domain_of_a_child(**env: str) -> int:
    """The ROS_DOMAIN_ID a child test process ends up with after claim_for_this_run."""
    script = textwrap.dedent(f"""
        import os, sys
        sys.path.insert(0, {os.path.dirname(ros_domain.__file__)!r})
        import ros_domain
        ros_domain.claim_for_this_run()
        print(os.environ["ROS_DOMAIN_ID"])
    """)
    child_env = {k: v for k, v in os.environ.items()
                 if k not in (ros_domain.MARK, "PYTEST_XDIST_WORKER")}
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         timeout=60, check=True, env={**child_env, **env}).stdout
    return int(out)


@pytest.mark.skipif(ros_domain.claimed is None, reason="ROS_DOMAIN_ID was set from outside")
def test_an_xdist_worker_claims_its_own_domain_but_keeps_one_set_from_outside():
    mine = str(ros_domain.claimed)
    worker = {"ROS_DOMAIN_ID": mine, ros_domain.MARK: mine, "PYTEST_XDIST_WORKER": "gw0"}
    assert domain_of_a_child(**worker) != ros_domain.claimed
    assert domain_of_a_child(ROS_DOMAIN_ID=mine, PYTEST_XDIST_WORKER="gw0") == ros_domain.claimed
