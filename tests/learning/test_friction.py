"""Friction estimation for grasping (seed chapter 4) on the real SMDRA dataset.

A seeded two-core training run (600 steps, ~15 s) of the patch regressor must beat the
constant baseline (every surface at the training mean) by a wide margin on held-out scenes,
per material, and the grip the friction-aware law asks for with the estimate (safety factor 3)
must hold every held-out surface's true friction -- which the constant does not (sand's 0.057
against the mean's ~0.2).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.learning.smdra import available, load_patches

pytest.importorskip("torch")

if available() is None:
    pytest.skip(
        "SMDRA is not here: set YORI_SMDRA to a copy (https://github.com/donghunnoh/SMDRA)",
        allow_module_level=True,
    )


@pytest.fixture(scope="module")
def patches():  # type: ignore[no-untyped-def]
    return load_patches()


def test_the_patches_carry_each_samples_own_measured_friction(patches) -> None:  # type: ignore[no-untyped-def]
    assert patches.images.shape[1:] == (4, 32, 32) and len(patches) > 500
    assert "plastic" not in set(patches.material)  # never measured
    means = {m: patches.friction[patches.material == m].mean() for m in set(patches.material)}
    # the dataset README's per-material means (its rig): sand lowest, rubber highest
    assert means["sand"] == pytest.approx(0.057, abs=0.005)
    assert means["rubber"] == pytest.approx(0.467, abs=0.005)
    assert means["wood"] == pytest.approx(0.233, abs=0.005)
    train, val, test = patches.split(seed=0)
    assert len(train) + len(val) + len(test) == len(patches)
    assert not set(train.scene) & set(test.scene) and not set(val.scene) & set(test.scene)


@pytest.mark.slow
def test_the_learned_estimate_beats_a_constant_and_every_grip_holds(
    patches, tmp_path: Path
) -> None:  # type: ignore[no-untyped-def]
    from yori.learning.friction import FrictionModel, train_friction

    train, _val, test = patches.split(seed=0)
    model, losses = train_friction(train)
    assert np.mean(losses[-50:]) < 0.5 * np.mean(losses[:50])
    score = model.evaluate(test)
    assert score.baseline_mae > 0.07  # one mu for all surfaces is far off
    assert score.mae < 0.5 * score.baseline_mae, score.per_material
    assert score.holds == 1.0 and score.baseline_holds < 0.95
    # the same answers after a save / load round trip
    model.save(tmp_path / "friction.pt")
    again = FrictionModel.load(tmp_path / "friction.pt")
    np.testing.assert_allclose(again.estimate(test.images), model.estimate(test.images))
    assert float(model.estimate(test.images[0])) == pytest.approx(model.estimate(test.images)[0])
