"""Keypoint streams and their clean-up: confidence gating and a zero-lag low-pass filter.

A :class:`KeypointStream` is what a 2-D pose estimator gives for one video (seed 5.2.2): per
frame, per keypoint, an image position (pixels, x right, y down) and a confidence in [0, 1].
The seed keeps the right hip, shoulder, elbow, wrist and finger (:data:`ARM_KEYPOINTS`) and the
box, seen from the side so that the throw lies in the image plane.

:func:`clean` drops detections below a confidence threshold, fills the gaps by linear
interpolation in time (a gap longer than ``max_gap`` s is an error: the arm was not seen) and
low-passes each coordinate with a Butterworth filter run forwards and backwards
(``scipy.signal.filtfilt``): zero phase lag, so velocities and accelerations taken from the
filtered angles are not delayed against the box's flight (a causal filter would delay them by
its group delay, tens of ms at a 6 Hz cut-off).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import InvalidInputError

__all__ = ["ARM_KEYPOINTS", "KeypointStream", "clean", "lowpass"]

FloatArray = NDArray[np.float64]

ARM_KEYPOINTS = ("hip", "shoulder", "elbow", "wrist", "finger", "box")
"""The keypoints the pipeline uses (right side of the body, and the box's centre)."""


@dataclass(frozen=True)
class KeypointStream:
    """Image keypoints of one demonstration (see module docstring)."""

    times: FloatArray
    """Frame times, s, shape (T,)."""
    xy: FloatArray
    """Pixel positions, shape (T, K, 2): x right, y down."""
    confidence: FloatArray
    """Detector confidence, shape (T, K), in [0, 1]."""
    names: tuple[str, ...]
    pixel_size: float
    """Metres per pixel in the plane of the throw (from the RGB-D camera's depth)."""

    def __post_init__(self) -> None:
        t, xy, c = self.times, self.xy, self.confidence
        if t.ndim != 1 or t.size < 8:
            raise InvalidInputError(f"a keypoint stream needs at least 8 frames, got {t.size}")
        if xy.shape != (t.size, len(self.names), 2) or c.shape != (t.size, len(self.names)):
            raise InvalidInputError(
                f"keypoint arrays must be (T, K, 2) and (T, K) with T={t.size}, "
                f"K={len(self.names)}; got {xy.shape} and {c.shape}"
            )
        if np.any(np.diff(t) <= 0.0):
            raise InvalidInputError("keypoint frame times must be strictly increasing")
        if not self.pixel_size > 0.0:
            raise InvalidInputError(f"pixel_size must be positive, got {self.pixel_size}")

    @property
    def rate(self) -> float:
        """Mean frame rate, Hz."""
        return float((self.times.size - 1) / (self.times[-1] - self.times[0]))

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise InvalidInputError(
                f"keypoint {name!r} is not in the stream (has: {', '.join(self.names)})"
            ) from None

    def metres(self, name: str) -> FloatArray:
        """Positions of ``name`` in metres, (T, 2): u = image x, w = up (image y flipped)."""
        p = self.xy[:, self.index(name)] * self.pixel_size
        return np.column_stack([p[:, 0], -p[:, 1]])


def lowpass(x: FloatArray, rate: float, cutoff: float, order: int = 2) -> FloatArray:
    """Zero-lag Butterworth low-pass of ``x`` along axis 0 (``filtfilt``)."""
    from scipy.signal import butter, filtfilt

    if not 0.0 < cutoff < rate / 2.0:
        raise InvalidInputError(
            f"low-pass cut-off must be in (0, {rate / 2:g}) Hz at {rate:g} Hz, got {cutoff}"
        )
    b, a = butter(order, cutoff / (rate / 2.0))
    pad = min(3 * max(len(a), len(b)), x.shape[0] - 1)
    return np.asarray(filtfilt(b, a, x, axis=0, padlen=pad), dtype=float)


def _fill(
    t: FloatArray, x: FloatArray, ok: NDArray[np.bool_], name: str, max_gap: float
) -> FloatArray:
    if ok.sum() < 2:
        raise InvalidInputError(f"keypoint {name!r} is confidently detected in < 2 frames")
    good = np.flatnonzero(ok)
    gaps = np.diff(t[good])
    if gaps.size and gaps.max() > max_gap + 1e-9:
        at = float(t[good[int(np.argmax(gaps))]])
        raise InvalidInputError(
            f"keypoint {name!r} is missing for {gaps.max():.3f} s from t={at:.3f} s "
            f"(longest gap allowed: {max_gap} s)"
        )
    return np.column_stack([np.interp(t, t[good], x[good, k]) for k in range(x.shape[1])])


def clean(
    stream: KeypointStream,
    threshold: float = 0.3,
    cutoff: float = 8.0,
    max_gap: float = 0.1,
) -> KeypointStream:
    """Gate detections below ``threshold``, interpolate the gaps, low-pass at ``cutoff`` Hz."""
    xy = np.empty_like(stream.xy)
    for k, name in enumerate(stream.names):
        ok = stream.confidence[:, k] >= threshold
        filled = _fill(stream.times, stream.xy[:, k], ok, name, max_gap)
        xy[:, k] = lowpass(filled, stream.rate, cutoff)
    conf = np.ones_like(stream.confidence)
    return KeypointStream(stream.times, xy, conf, stream.names, stream.pixel_size)
