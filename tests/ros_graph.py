"""Test infrastructure for node-level tests over a real DDS graph.

- `isolate_dds()` gives the test session its own ROS_DOMAIN_ID and keeps its DDS traffic on this
  host (`local_dds`: UDPv4 on the loopback, no shared memory), in this process and in every
  process it starts.
- `NodeProcess` starts a node from its entry script as a separate process (own process group,
  killed with the test process even if that one dies: PR_SET_PDEATHSIG), waits until the node is
  discoverable, and always ends it.
- `TestGraph` owns a private rclpy Context with one node and one executor for the test side.
"""

from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, MutableMapping, Sequence
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
INSTALL_DIR = REPO_ROOT / "ros_ws" / "install"
LOOPBACK_PROFILE = REPO_ROOT / "config" / "dds" / "loopback_udp.xml"  # Fast DDS: this host, UDPv4, no shared memory

_PR_SET_PDEATHSIG = 1


def isolate_dds() -> int:
    """Pick a ROS_DOMAIN_ID for this test session and keep its traffic on this host (`local_dds`).

    The domain is derived from the process id so that concurrent sessions on one machine do not
    see each other; an explicitly set ``WBC_TEST_DOMAIN_ID`` wins. Returns the domain id.
    """
    domain = int(os.environ.get("WBC_TEST_DOMAIN_ID", 1 + os.getpid() % 100))
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    os.environ.pop("ROS_STATIC_PEERS", None)
    os.environ.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    local_dds(os.environ)
    return domain


def local_dds(env: MutableMapping[str, str]) -> None:
    """DDS on this host only, in ``env`` (a mapping: ``os.environ`` or a child's environment).

    With rmw_fastrtps: UDPv4 on the loopback interface and no shared memory (LOOPBACK_PROFILE under
    the default discovery range; LOCALHOST would add Fast DDS's shared memory, in which a SIGKILLed
    process can block a live publisher: benchmarks/dds_kill_stall.py). Other RMWs: LOCALHOST.
    """
    env.pop("FASTDDS_BUILTIN_TRANSPORTS", None)
    if env.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp") == "rmw_fastrtps_cpp":
        env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SUBNET"
        env["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(LOOPBACK_PROFILE)
    else:
        env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"


def _die_with_parent() -> None:  # runs in the child between fork and exec
    libc = ctypes.CDLL("libc.so.6", use_errno=True)
    libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)


def entry_script(package: str, executable: str) -> Path:
    """Path of an installed node entry script (what `ros2 run package executable` would run)."""
    path = INSTALL_DIR / package / "lib" / package / executable
    if not path.exists():
        raise FileNotFoundError(
            f"entry script {path} does not exist; run scripts/setup.sh (colcon build) first"
        )
    return path


class NodeProcess:
    """One node started from its entry script as a separate OS process.

    Output goes to ``log_path``. Use as a context manager or call `stop()`; `stop()` is idempotent
    and escalates SIGINT -> SIGTERM -> SIGKILL on the whole process group.
    """

    def __init__(
        self,
        script: Path,
        args: Sequence[str] = (),
        *,
        log_path: Path,
        env: dict[str, str] | None = None,
    ) -> None:
        self.script = Path(script)
        self.log_path = Path(log_path)
        self.log_path.parent.mkdir(parents=True, exist_ok=True)
        self._log = open(self.log_path, "wb")  # noqa: SIM115 - closed in stop()
        full_env = dict(os.environ)
        full_env.update(env or {})
        full_env["PYTHONUNBUFFERED"] = "1"
        self.proc = subprocess.Popen(
            [sys.executable, str(self.script), *args],
            stdin=subprocess.DEVNULL,
            stdout=self._log,
            stderr=subprocess.STDOUT,
            env=full_env,
            start_new_session=True,
            preexec_fn=_die_with_parent,
        )

    @property
    def running(self) -> bool:
        return self.proc.poll() is None

    def output(self) -> str:
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors="replace")

    def stop(self, timeout: float = 5.0) -> int | None:
        """End the process (group); returns its exit code."""
        if self.proc.poll() is None:
            for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 2.0), (signal.SIGKILL, 2.0)):
                try:
                    os.killpg(self.proc.pid, sig)
                except ProcessLookupError:
                    break
                try:
                    self.proc.wait(wait)
                    break
                except subprocess.TimeoutExpired:
                    continue
        if not self._log.closed:
            self._log.close()
        return self.proc.poll()

    def __enter__(self) -> NodeProcess:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


class TestGraph:
    """The test's own participant: a private Context, one node, one executor."""

    __test__ = False  # not a pytest test class

    def __init__(self, name: str = "test_graph", signal_handlers: bool = True) -> None:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions

        self.context = Context()
        # without rclpy's handlers, Ctrl-C arrives as KeyboardInterrupt and the context stays usable
        options = SignalHandlerOptions.ALL if signal_handlers else SignalHandlerOptions.NO
        rclpy.init(context=self.context, signal_handler_options=options)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(0.0, end - time.monotonic())))

    def spin_until(self, predicate: Callable[[], bool], timeout: float, what: str) -> None:
        """Spin until `predicate()` is true; raise TimeoutError naming `what` otherwise."""
        end = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > end:
                raise TimeoutError(f"timed out after {timeout:.1f} s waiting for {what}")
            self.executor.spin_once(timeout_sec=0.05)

    def node_names(self) -> set[str]:
        return {
            (ns.rstrip("/") + "/" + n) for n, ns in self.node.get_node_names_and_namespaces()
        }

    def wait_for_node(self, name: str, timeout: float = 20.0, process: NodeProcess | None = None) -> None:
        """Wait until a node called `name` (fully qualified, e.g. '/interface_echo') is discovered."""

        def found() -> bool:
            if process is not None and not process.running:
                raise RuntimeError(
                    f"process {process.script.name} exited with {process.proc.returncode} before "
                    f"node {name} appeared; its output:\n{process.output()}"
                )
            return name in self.node_names()

        self.spin_until(found, timeout, f"node {name} to be discoverable")

    def close(self) -> None:
        import rclpy

        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
