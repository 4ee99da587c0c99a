"""python3 -m adrcert: the Python package's own commands (docs/python.md). The analyses
themselves are the program `adrcert` (docs/cli.md) or the package's functions."""
from __future__ import annotations

import argparse
import math
import sys
import time
from typing import Optional, Sequence


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python3 -m adrcert",
        description="The adrcert Python package's commands. The analyses (certify, bandwidth, "
        "simulate, crosscheck, region, tune) are the program adrcert and the functions "
        "adrcert.certify(...) etc.",
    )
    p.add_argument("--version", action="store_true", help="print the version and exit")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    r = sub.add_parser(
        "report",
        help="write the certification report of a scenario: one self-contained HTML file",
        description="Runs certify, bandwidth, crosscheck and simulate on SCENARIO and writes "
        "their results as one self-contained HTML page (figures inline as SVG, no scripts, "
        "nothing loaded from the network): docs/python.md \"The certification report\".",
    )
    r.add_argument("scenario", metavar="SCENARIO", nargs="?", default=None,
                   help="scenario file (JSON, docs/json.md); omitted: the built-in default")
    r.add_argument("-o", "--output", metavar="FILE", default="report.html",
                   help="the HTML file to write (default: report.html)")
    r.add_argument("--max-seconds", type=float, default=None, metavar="S",
                   help="time budget of each analysis (checked between its stages)")
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    import adrcert

    if args.version:
        print(adrcert.__version__)
        return 0
    if args.command is None:
        parser.print_help()
        return 2
    if args.command == "report":
        if args.max_seconds is not None and not math.isfinite(args.max_seconds):
            args.max_seconds = -1.0
        if args.max_seconds is not None and not args.max_seconds > 0:
            print("error: --max-seconds = %r: expected a positive number of seconds"
                  % args.max_seconds, file=sys.stderr)
            return 2
        start = time.monotonic()
        try:
            adrcert.report(args.scenario, args.output, max_seconds=args.max_seconds)
        except ValueError as e:
            print("error: %s" % e, file=sys.stderr)
            return 2
        except OSError as e:
            print("error: -o = %s: cannot write the report (%s)" % (args.output, e.strerror),
                  file=sys.stderr)
            return 2
        print("wrote %s (%.1f s)" % (args.output, time.monotonic() - start), file=sys.stderr)
        return 0
    return 2


if __name__ == "__main__":
    sys.exit(main())
