"""SIGINT/SIGTERM reach the nodes as a stop request, never as an exception inside their work.

With rclpy's own handlers a KeyboardInterrupt is raised wherever the main thread is; inside a
subscription's take rclpy turns it into a RuntimeError and the node exits with 1 (it happened to
the sim in CI). ``init_with_stop_event`` (and the sim's copy of it) must let the work finish.
"""

from __future__ import annotations

import signal
import time
from pathlib import Path

import pytest

CHILD = """
import time
from wbc_controller.stop_signals import init_with_stop_event
import rclpy

stop = init_with_stop_event()
print("ready", flush=True)
t_end, n = time.monotonic() + 1.5, 0
while time.monotonic() < t_end:  # pure-Python work, like a message conversion inside a take
    n += 1
print(f"work finished: stop={stop.is_set()} ok={rclpy.ok()}", flush=True)
rclpy.try_shutdown()
"""


@pytest.mark.timeout(60)
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_sets_the_stop_event_and_lets_the_work_finish(launch, tmp_path: Path, sig) -> None:
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    proc = launch(script)
    deadline = time.monotonic() + 30.0
    while "ready" not in proc.output():
        assert proc.running and time.monotonic() < deadline, proc.output()
        time.sleep(0.02)
    time.sleep(0.3)
    proc.proc.send_signal(sig)
    assert proc.proc.wait(20) == 0, proc.output()
    assert "work finished: stop=True ok=True" in proc.output(), proc.output()
    assert "Traceback" not in proc.output()
