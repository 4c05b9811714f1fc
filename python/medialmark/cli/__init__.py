"""The ``medialmark`` command line.

Commands: ``landmark`` (groupwise landmarks of many shapes), ``match`` (two shapes), ``model``
(a point distribution model of landmark files), ``evaluate`` (the Table 1 comparison of medial
landmarks, the paper's method, even arc length and human landmarks) and ``demo`` (the whole path
on built-in synthetic shapes). ``--pose`` and ``--reflection`` (``landmark``, ``match``,
``evaluate``) are :func:`medialmark.match`'s ``pose`` and ``reflection``. ``--y-axis up|down``
(every command that draws) is the figures' ``y_axis``; by default masks and ``.pts`` files are
drawn y down (image coordinates) and outline and TPS files y up (``cli._common._y_axis_of_inputs``
and ``_y_axis_of_landmark_file`` hold the rule); it changes no landmark, model or saved number.

Exit status: 0 when everything worked, 1 on an error (nothing usable, bad arguments, unreadable
landmark file, ...), 2 when some inputs failed but the rest were processed (``landmark``,
``evaluate``), 130 when interrupted. Errors are one line on stderr,
``medialmark: error: <file>: <message>``, never a traceback.

Outputs are first written into a hidden staging folder inside ``--out`` and moved into place only
when the command succeeds, so an interrupted or failed run leaves no partial files behind.

``cli.main(argv) -> int`` runs the command line in-process.

One module per command (``_landmark``, ``_match``, ``_model``, ``_evaluate``, ``_demo``), the
parser in ``_parser``, what they share in ``_common`` (messages, inputs) and ``_output`` (files).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import medialmark as mm
from medialmark.cli._common import (
    EXIT_ERROR,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_PARTIAL,
    CliError,
    _eprint,
    _message,
    _show_warning,
)
from medialmark.cli._common import GAMMA_METHODS as GAMMA_METHODS  # cli.py's, kept importable
from medialmark.cli._common import METHODS as METHODS
from medialmark.cli._output import LANDMARK_FILES as LANDMARK_FILES
from medialmark.cli._parser import _parser

__all__ = ["EXIT_ERROR", "EXIT_INTERRUPTED", "EXIT_OK", "EXIT_PARTIAL", "main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default: ``sys.argv[1:]``); return the exit status."""
    args = _parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            warnings.showwarning = _show_warning
            return int(args.func(args))
    except KeyboardInterrupt:
        _eprint("error", "interrupted")
        return EXIT_INTERRUPTED
    except CliError as exc:
        _eprint("error", str(exc))
        return EXIT_ERROR
    except (mm.MedialmarkError, OSError, ValueError, ImportError) as exc:
        _eprint("error", _message(exc))
        return EXIT_ERROR
    except Exception as exc:  # last resort: still one line, never a traceback
        _eprint("error", f"{type(exc).__name__}: {exc}")
        return EXIT_ERROR
