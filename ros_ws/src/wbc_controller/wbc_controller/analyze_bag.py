"""analyze_bag: the summary table, JSON and PNG plots of a recorded run.

    analyze_bag bags/20261213_101500_window_demo [--json out.json] [--plots DIR] [--force-limit 10 [--force-axis x]]

A bag whose recorder was killed is reindexed first. Exit code 1 if the bag cannot be read.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .analysis import format_summary, read_run, summarize, write_plots
from .analysis.metrics import FORCE_AXES
from .recording import reindex


def _readable(bag: Path) -> bool:
    from mcap.reader import make_reader

    files = sorted(bag.glob("*.mcap"))
    try:
        with open(files[0], "rb") as fh:
            make_reader(fh).get_summary()
        return True
    except Exception:  # any failure to read the summary means: reindex
        return False


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="analyze_bag", description=__doc__.split("\n\n")[0])
    parser.add_argument("bag", type=Path, help="rosbag2 directory (metadata.yaml + .mcap)")
    parser.add_argument("--json", type=Path, help="write the summary as JSON here")
    parser.add_argument("--plots", type=Path, help="write PNG plots into this directory (default: <bag>/plots)")
    parser.add_argument("--no-plots", action="store_true", help="skip the plots")
    parser.add_argument("--fraction", type=float, default=0.01, help="storage convergence threshold [-]")
    parser.add_argument("--tolerance", type=float, default=1e-6, help="allowed storage rise [J]")
    parser.add_argument("--force-limit", type=float, help="contact-force limit to check the peaks against [N]")
    parser.add_argument("--force-axis", choices=list(FORCE_AXES), default="norm",
                        help="peaks of the force's norm or of one component, in the frame the wrench topic reports in")
    args = parser.parse_args(argv)
    if not (args.bag / "metadata.yaml").is_file() or not list(args.bag.glob("*.mcap")):
        print(f"analyze_bag: {args.bag} is not a rosbag2 directory (metadata.yaml and a .mcap file)", file=sys.stderr)
        return 1
    if not _readable(args.bag):
        print(f"analyze_bag: {args.bag} was not closed properly; reindexing: {reindex(args.bag)} messages kept")
    run = read_run(args.bag)
    summary = summarize(run, fraction=args.fraction, tolerance=args.tolerance, force_limit=args.force_limit,
                        force_axis=args.force_axis)
    print(format_summary(summary))
    if args.json:
        args.json.write_text(json.dumps(summary.to_dict(), indent=2))
        print(f"\nJSON: {args.json}")
    if not args.no_plots:
        files = write_plots(run, args.plots or args.bag / "plots")
        print("plots: " + (", ".join(str(f) for f in files) if files else "none (no plottable topics)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
