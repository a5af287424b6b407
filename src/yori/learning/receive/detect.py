"""2-D human keypoints from images or video, offline: BlazePose as shipped in mediapipe 0.10.14.

The seed used RTMPose (MMPose); YORI's detector is BlazePose through mediapipe's legacy
``solutions.pose`` API, whose model files (pose detection and the "full" landmark model) come
inside the mediapipe wheel, so nothing is downloaded at run time. The right-side landmarks the
pipeline needs are taken (hip 24, shoulder 12, elbow 14, wrist 16, index finger 20) with their
visibility as the confidence; a frame without a person gives confidence 0 (gated later).
The box is not detected here (the seed segments it separately).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from yori._optional import require
from yori.exceptions import InvalidInputError
from yori.learning.receive.keypoints import KeypointStream

__all__ = ["BLAZEPOSE", "detect_frames", "frames_of", "to_stream"]

BLAZEPOSE = {"hip": 24, "shoulder": 12, "elbow": 14, "wrist": 16, "finger": 20}
"""BlazePose landmark index of each keypoint the pipeline uses (the right side)."""
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp")


def frames_of(source: str | Path, fps: float | None = None) -> tuple[Iterator[Any], float]:
    """RGB frames of a video file or of a directory of images (sorted by name), and the rate."""
    cv2 = require("cv2")
    src = Path(source)
    if src.is_dir():
        files = sorted(p for p in src.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
        if not files:
            raise InvalidInputError(f"no images ({', '.join(IMAGE_SUFFIXES)}) in {src}")

        def images() -> Iterator[Any]:
            for f in files:
                img = cv2.imread(str(f))
                if img is None:
                    raise InvalidInputError(f"cannot read image {f}")
                yield cv2.cvtColor(img, cv2.COLOR_BGR2RGB)

        return images(), float(fps or 100.0)
    if not src.is_file():
        raise InvalidInputError(f"no video or frame directory at {src}")
    cap = cv2.VideoCapture(str(src))
    if not cap.isOpened():
        raise InvalidInputError(f"cannot open video {src}")
    rate = float(fps or cap.get(cv2.CAP_PROP_FPS) or 0.0)
    if rate <= 0.0:
        raise InvalidInputError(f"{src} does not say its frame rate: give --fps")

    def video() -> Iterator[Any]:
        while True:
            ok, img = cap.read()
            if not ok:
                cap.release()
                return
            yield cv2.cvtColor(img, cv2.COLOR_BGR2RGB)

    return video(), rate


def detect_frames(frames: Iterator[Any]) -> tuple[Any, Any]:
    """Run BlazePose on every frame: pixel positions (T, 5, 2) and confidences (T, 5) of the
    arm keypoints (:data:`BLAZEPOSE` order); a frame without a person has confidence 0."""
    mp = require("mediapipe")
    xy, conf = [], []
    with mp.solutions.pose.Pose(static_image_mode=False, model_complexity=1) as pose:
        for img in frames:
            h, w = img.shape[:2]
            res = pose.process(img)
            if res.pose_landmarks is None:
                xy.append(np.zeros((len(BLAZEPOSE), 2)))
                conf.append(np.zeros(len(BLAZEPOSE)))
                continue
            lm = res.pose_landmarks.landmark
            xy.append(np.array([[lm[i].x * w, lm[i].y * h] for i in BLAZEPOSE.values()]))
            conf.append(np.array([lm[i].visibility for i in BLAZEPOSE.values()]))
    if not xy:
        raise InvalidInputError("no frames to detect keypoints in")
    return np.array(xy, dtype=float), np.array(conf, dtype=float)


def to_stream(xy: Any, conf: Any, rate: float, pixel_size: float) -> KeypointStream:
    """The detections as a :class:`KeypointStream` (at least 8 frames)."""
    t = np.arange(xy.shape[0], dtype=float) / rate
    return KeypointStream(t, xy, conf, tuple(BLAZEPOSE), pixel_size)
