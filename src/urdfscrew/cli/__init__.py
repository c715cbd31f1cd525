"""The ``urdfscrew`` command line: one module per subcommand, what they share in ``common``.

``main`` builds the parser and maps errors to exit codes (0 success, 1 input or analysis
failure, 2 usage error); each ``*_command`` module registers its subcommand and formats the
library's results.
"""

from .main import get_argument_parser, main

__all__ = ["get_argument_parser", "main"]
