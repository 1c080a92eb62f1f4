"""The divecore command line: `divecore COMMAND ...` or `python -m divecore COMMAND ...`."""

from __future__ import annotations

import argparse
import sys

from . import __version__
from .model import model_summary


def _model(args: argparse.Namespace) -> str:
    summary = model_summary()
    return summary.to_json() if args.format == "json" else summary.to_text()


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="divecore", description="Geometric mechanics of twisting somersaults.")
    parser.add_argument("--version", action="version", version=f"divecore {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    model = commands.add_parser(
        "model", help="print the body model's I_s, J_t, p, X, Y and a_0..a_7 (kg m^2, rad)"
    )
    model.add_argument("--format", choices=["text", "json"], default="text", help="output format (default: text)")
    model.set_defaults(run=_model)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        print(args.run(args))
    except (ValueError, TypeError) as error:
        print(f"divecore: error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
