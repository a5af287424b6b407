"""The recipe language: file models, units, positioned YAML loading, diagnostics, JSON Schema.

Nothing here imports MuJoCo, torch or the planning stack; compiling files into plans lives in
:mod:`yori.engine.compiler.compile`.
"""

from __future__ import annotations

from yori.schemas.diagnostics import CODES, Diagnostic, DiagnosticsError, Position, Severity
from yori.schemas.files import (
    FILE_VERSION,
    BearBackendConfig,
    MotionFile,
    MotionParam,
    RecipeFile,
    RobotFile,
    SimBackendConfig,
    StepPolicy,
)
from yori.schemas.search_path import SearchPath, package_data_dir
from yori.schemas.source import Node, SourceError, load_source, parse_text
from yori.schemas.units import Dimension, QuantityOf, parse_quantity
from yori.schemas.world import WorldIndex, index_layout

__all__ = [
    "CODES",
    "FILE_VERSION",
    "BearBackendConfig",
    "Diagnostic",
    "DiagnosticsError",
    "Dimension",
    "MotionFile",
    "MotionParam",
    "Node",
    "Position",
    "QuantityOf",
    "RecipeFile",
    "RobotFile",
    "SearchPath",
    "Severity",
    "SimBackendConfig",
    "SourceError",
    "StepPolicy",
    "WorldIndex",
    "index_layout",
    "load_source",
    "package_data_dir",
    "parse_quantity",
    "parse_text",
]
