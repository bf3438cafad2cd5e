"""Analysis of recorded runs (rosbag2 bags read with rosbags): summary numbers and plots. ROS-free."""

from .metrics import ActivationSummary, RunSummary, StorageSummary, convergence_time, format_summary, intervals, summarize
from .plots import write_plots
from .series import RunSeries, read_run

__all__ = [
    "ActivationSummary",
    "RunSeries",
    "RunSummary",
    "StorageSummary",
    "convergence_time",
    "format_summary",
    "intervals",
    "read_run",
    "summarize",
    "write_plots",
]
