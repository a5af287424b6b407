"""One module per ``yori-cli`` subcommand; each exposes ``register(subparsers)``.

A module's ``register`` adds its parser and sets ``func`` (``args -> int`` exit code). Keep the
imports inside ``func`` lazy so ``yori-cli --help`` stays fast.
"""
