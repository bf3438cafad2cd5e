"""Session-wide fixtures: DDS isolation, node processes that are always ended, the test graph."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from ros_graph import NodeProcess, TestGraph, isolate_dds

DOMAIN_ID = isolate_dds()  # before any rclpy import in this process or its children


def pytest_report_header(config: pytest.Config) -> str:
    return (f"ROS_DOMAIN_ID={DOMAIN_ID}, ROS_AUTOMATIC_DISCOVERY_RANGE={os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE']}, "
            f"FASTRTPS_DEFAULT_PROFILES_FILE={os.environ.get('FASTRTPS_DEFAULT_PROFILES_FILE', '')}")


@pytest.fixture
def launch(tmp_path: Path) -> Iterator:
    """Factory: ``launch(script, *args)`` starts a node process; all are ended at teardown,
    also when the test fails or times out."""
    procs: list[NodeProcess] = []

    def start(script: Path, *args: str, env: dict[str, str] | None = None) -> NodeProcess:
        log = tmp_path / f"{Path(script).stem}_{len(procs)}.log"
        proc = NodeProcess(Path(script), args, log_path=log, env=env)
        procs.append(proc)
        return proc

    yield start
    for proc in reversed(procs):
        proc.stop()


@pytest.fixture
def graph() -> Iterator[TestGraph]:
    """The test's own ROS participant (private Context)."""
    g = TestGraph()
    yield g
    g.close()
