"""The command line: ``saygrasp <subcommand>``; one module per group of subcommands."""

from saygrasp.cli.main import main

__all__ = ["main"]
