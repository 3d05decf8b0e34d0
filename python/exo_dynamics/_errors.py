"""The package's own argument errors, with the attributes every exception of the package has
(those the native module's carry): ``argument``, ``code``, ``errors`` and the file's place."""

from . import _native


def argument_error(argument: str, message: str) -> _native.ArgumentError:
    """An :class:`ArgumentError` for the keyword ``argument``."""
    text = f"{argument}: {message}"
    error = _native.ArgumentError(text)
    error.argument = argument
    error.code = "argument"
    error.file = error.line = error.column = error.hint = None
    error.errors = [
        {
            "code": "argument",
            "message": text,
            "file": None,
            "line": None,
            "column": None,
            "hint": None,
            "flag": argument,
        }
    ]
    return error
