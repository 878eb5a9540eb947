"""The two kinds of failure the entry points report on one line (see cli.run_main)."""


class InputError(Exception):
    """Bad input: the message names the file (and row) and is shown as is; exit status 2."""


class SetupError(Exception):
    """formsim's own data is missing or broken (the palette); shown as is, exit status 1."""
