"""The one error type for bad input: its message names the field and the value."""


class InputError(ValueError):
    pass
