"""``python -m railwind``: the command line of :mod:`railwind.cli`."""

from railwind.cli import main

main()
