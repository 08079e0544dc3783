"""Raising locus.InputError from the Python side with the same attributes as the C++ side."""

from ._locus import InputError


def input_error(message, input="", position=None, key="", text=""):
    """An InputError whose str() is '<input>[, position N][, key 'K'] (...): message'."""
    where = input
    if position is not None:
        where += f", position {position}"
    if key:
        where += f", key '{key}'"
    if text:
        where += f" ('{text}')"
    e = InputError(f"{where}: {message}" if where else message)
    e.message = message
    e.input = input
    e.position = position
    e.line = None
    e.column = None
    e.key = key
    e.text = text
    return e
