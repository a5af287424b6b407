"""The real keypoint detector (BlazePose in the mediapipe wheel) on a real photograph that a
package ships: matplotlib's sample image of Grace Hopper (head and shoulders, facing the
camera, 512 x 600)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.filterwarnings(
    "ignore:SymbolDatabase.GetPrototype:UserWarning"  # protobuf 4, as mediapipe 0.10.14 needs
)

mp = pytest.importorskip(
    "mediapipe", reason="the 'pose' extra (mediapipe 0.10.14) is not installed"
)
cv2 = pytest.importorskip("cv2")

import matplotlib  # noqa: E402

from yori.cli import main  # noqa: E402
from yori.exceptions import EXIT_OK  # noqa: E402

PHOTO = Path(matplotlib.__file__).parent / "mpl-data" / "sample_data" / "grace_hopper.jpg"


def test_blazepose_finds_the_shoulders_in_a_real_photo(tmp_path: Path) -> None:
    from yori.learning.receive.detect import BLAZEPOSE, detect_frames, frames_of

    frames = tmp_path / "frames"
    frames.mkdir()
    (frames / "0001.jpg").write_bytes(PHOTO.read_bytes())
    it, rate = frames_of(frames)
    xy, conf = detect_frames(it)
    assert xy.shape == (1, 5, 2) and rate == 100.0
    k = list(BLAZEPOSE).index("shoulder")
    # her right shoulder: the image's left side, at shoulder height, seen with confidence
    assert conf[0, k] > 0.9
    assert 40 < xy[0, k, 0] < 160 and 380 < xy[0, k, 1] < 470
    out = tmp_path / "kp.npz"
    assert main(["demo", "extract", str(frames), "--out", str(out)]) == EXIT_OK
    with np.load(out) as z:
        assert np.allclose(z["xy"], xy, atol=1e-6) and list(z["names"]) == list(BLAZEPOSE)
