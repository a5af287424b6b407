"""The friction estimator shipped with YORI: the dense U-Net the grasp uses, hash-checked.

``src/yori/data/friction/unet.pt`` holds the weights and ``MODEL_CARD.md`` beside it says what it
was trained on, how it was split and what it scores. :func:`load_shipped` refuses a file whose
SHA-256 is not the one recorded here (a damaged install or a swapped file), so nothing but those
weights answers for "the shipped estimator". Nothing is downloaded and no dataset is needed.
"""

from __future__ import annotations

import hashlib
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

from yori.exceptions import YoriError

if TYPE_CHECKING:
    from yori.learning.dense import DenseModel

__all__ = ["SHIPPED_SHA256", "file_sha256", "load_shipped", "shipped_path"]

SHIPPED_SHA256 = "e44f18b0949ef0331819d2da15346e7afc9b51c5599d6817d140edbba94241e6"
"""SHA-256 of ``unet.pt`` (benchmarks/friction_models.py --save, seed 0: see the model card)."""


def shipped_path() -> Path:
    return Path(str(resources.files("yori") / "data" / "friction" / "unet.pt"))


def file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


@lru_cache(maxsize=1)
def load_shipped() -> DenseModel:
    """The shipped estimator; a :class:`YoriError` when the file is missing or not the one
    whose hash is recorded."""
    from yori.learning.dense import DenseModel

    path = shipped_path()
    if not path.is_file():
        raise YoriError(f"the shipped friction weights are missing ({path.name}): reinstall yori")
    actual = file_sha256(path)
    if actual != SHIPPED_SHA256:
        raise YoriError(
            f"the shipped friction weights {path.name} fail their hash check (sha256 {actual[:12]}"
            f"..., expected {SHIPPED_SHA256[:12]}...): reinstall yori"
        )
    return DenseModel.load(path)
