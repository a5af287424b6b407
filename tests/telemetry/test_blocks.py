"""The compact joint blocks: encode -> decode gives the samples back (float32 or float64)."""

from __future__ import annotations

import numpy as np
import pytest

from yori.exceptions import InvalidInputError
from yori.telemetry.blocks import BlockBuffer, decode_block


@pytest.mark.parametrize("width", [4, 8])
def test_block_round_trip(width: int, rng: np.random.Generator) -> None:
    buf = BlockBuffer(1, joints=3, ticks=5, width=width)
    rows = []
    for k in range(4):
        tau_ff = rng.normal(size=3)
        q = None if k == 2 else rng.normal(size=3)  # a tick without a position target
        full = buf.add(k * 1e-3 + 0.1, (tau_ff, q, None, None, None, tau_ff * 2))
        assert not full
        rows.append((tau_ff, q))
    block = decode_block(buf.encode())
    assert buf.n == 0 and block.kind == 1 and block.fresh is None
    np.testing.assert_array_equal(block.t, np.arange(4) * 1e-3 + 0.1)  # times stay exact
    assert set(block.fields) == {"tau_ff", "q", "tau_applied"}  # never given: left out
    dtype = np.float32 if width == 4 else np.float64
    expect = np.array([r[0] for r in rows]).astype(dtype).astype(float)
    np.testing.assert_array_equal(block.fields["tau_ff"], expect)
    np.testing.assert_array_equal(
        block.fields["tau_applied"],
        (2 * np.array([r[0] for r in rows])).astype(dtype).astype(float),
    )
    assert np.isnan(block.fields["q"][2]).all() and not np.isnan(block.fields["q"][[0, 1, 3]]).any()


def test_full_block_and_state_fields() -> None:
    buf = BlockBuffer(0, joints=2, ticks=3)
    assert [
        buf.add(k, (np.full(2, k), np.zeros(2), np.ones(2), None), fresh=k != 1) for k in range(3)
    ] == [False, False, True]
    block = decode_block(buf.encode())
    assert block.fresh is not None and block.fresh.tolist() == [True, False, True]
    np.testing.assert_array_equal(block.fields["q"], [[0, 0], [1, 1], [2, 2]])
    assert "temperature" not in block.fields


def test_bad_blocks_are_refused() -> None:
    buf = BlockBuffer(0, joints=2, ticks=3)
    with pytest.raises(InvalidInputError, match="q has 3 values for 2 joints"):
        buf.add(0.0, (np.zeros(3), np.zeros(2), np.zeros(2), None))
    with pytest.raises(InvalidInputError, match="not a yori joint block"):
        decode_block(b"NOPE" + bytes(20))
    buf = BlockBuffer(0, joints=2, ticks=3)
    buf.add(0.0, (np.zeros(2), np.zeros(2), np.zeros(2), None))
    with pytest.raises(InvalidInputError, match="ends inside"):
        decode_block(buf.encode()[:-3])
