"""SIGINT and SIGTERM as a stop request that a node's loop polls, instead of rclpy's handlers.

rclpy's handlers let Python raise KeyboardInterrupt wherever the main thread happens to be. Inside
a subscription's take, the binding turns it into ``RuntimeError: Unable to convert call argument
'0' to Python object`` and the node exits with 1 instead of closing in order. With this handler the
loop finishes its current round, then the node is destroyed and rclpy shut down.
"""

from __future__ import annotations

import signal
import threading

import rclpy
from rclpy.signals import SignalHandlerOptions


def init_with_stop_event(args: list[str] | None = None) -> threading.Event:
    """``rclpy.init`` without its signal handlers; SIGINT and SIGTERM set the returned event."""
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda _signum, _frame: stop.set())
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    return stop
