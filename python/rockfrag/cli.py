"""The ``rockfrag`` command line: one sub-command module per task, each with ``register``."""
from __future__ import annotations

import argparse
import importlib
import sys

from rockfrag import __version__

#: Modules that add sub-commands: each defines ``register(subparsers)`` which adds its
#: parser(s) and sets ``func`` (called with the parsed args, returns an exit code).
COMMAND_MODULES: list[str] = ["rockfrag.model_cli", "rockfrag.analysis.cli", "rockfrag.dropweight_cli",
                              "rockfrag.cli_run", "rockfrag.cli_sweep"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rockfrag",
        description="Simulate rock blocks breaking on a rock bed, analyse sweeps, "
        "and use the engineering breakage model.")
    parser.add_argument("--version", action="version", version=f"rockfrag {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
