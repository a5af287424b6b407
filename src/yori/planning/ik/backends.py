"""Imports every built-in IK backend so that it registers (heavy packages load lazily)."""

from __future__ import annotations

from yori.planning.ik.analytic_ik import AnalyticIK
from yori.planning.ik.mink_ik import MinkIK
from yori.planning.ik.placo_ik import PlacoIK
from yori.planning.ik.wdls_ik import WDLSIK

__all__ = ["WDLSIK", "AnalyticIK", "MinkIK", "PlacoIK"]
