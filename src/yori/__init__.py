"""YORI: a declarative recipe engine for a torque-controlled dual-arm cooking robot."""

from yori.exceptions import YoriError

__all__ = ["YoriError", "__version__"]
__version__ = "0.1.0"
