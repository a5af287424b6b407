"""A run log carries the cell for Foxglove's 3D panel: ``/scene`` and ``/tf`` in Foxglove's
protobuf schemas, frames named as the URDF's links, and the shipped layout parses."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from yori.kitchen.loader import load_default_layout
from yori.robot.description import RobotDescription
from yori.robot.model import RobotModel
from yori.robot.paths import model_dir
from yori.telemetry.foxglove_wire import TransformEncoder
from yori.telemetry.scene import CellScene, cell_scene

from .synthetic import DT, START_NS, TICKS, write_run

pytest.importorskip("foxglove")
pb = pytest.importorskip("google.protobuf")


@pytest.fixture(scope="module")
def scene(description: RobotDescription) -> CellScene:
    return cell_scene(load_default_layout(), description)


@pytest.fixture(scope="module")
def scene_log(
    tmp_path_factory: pytest.TempPathFactory,
    description: RobotDescription,
    robot: RobotModel,
    scene: CellScene,
) -> Path:
    path = tmp_path_factory.mktemp("scene") / "scene.mcap"
    write_run(path, description, robot, scene=scene, digits=17)
    return path


def _decoder(schema: Any) -> Any:
    """The protobuf message class of an MCAP schema record (a FileDescriptorSet)."""
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

    files = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
    pool = descriptor_pool.DescriptorPool()
    for f in files.file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema.name))


def _messages(path: Path, topic: str) -> Iterator[tuple[Any, Any, Any]]:
    from mcap.reader import make_reader

    with path.open("rb") as f:
        yield from make_reader(f).iter_messages(topics=[topic])


def _urdf_links() -> set[str]:
    root = ET.parse(model_dir() / "robot.urdf").getroot()
    return {link.get("name", "") for link in root.iter("link")}


def test_scene_entities_in_foxglove_schema(scene_log: Path, scene: CellScene) -> None:
    (schema, channel, message), *rest = list(_messages(scene_log, "/scene"))
    assert not rest and schema.name == "foxglove.SceneUpdate"
    assert schema.encoding == "protobuf" and channel.message_encoding == "protobuf"
    update = _decoder(schema).FromString(message.data)
    ids = {e.id for e in update.entities}
    layout = load_default_layout()
    assert {f"module/{m.name}" for m in layout.module_specs} <= ids
    assert {f"tool/{t.name}" for t in layout.tool_specs} <= ids
    assert {f"object/{o.name}" for o in layout.object_specs} <= ids
    robot = {e.frame_id for e in update.entities if e.id.startswith("robot/")}
    assert {"base", "waist_link", "left_link6", "right_link6"} <= robot <= _urdf_links()
    for e in update.entities:
        assert e.frame_id in scene.frame_ids, e.id
        assert len(e.cubes) + len(e.cylinders) > 0, e.id
        for prim in [*e.cubes, *e.cylinders]:
            assert min(prim.size.x, prim.size.y, prim.size.z) > 0, e.id
            o = prim.pose.orientation
            assert abs(o.x**2 + o.y**2 + o.z**2 + o.w**2 - 1) < 1e-9, e.id
    fryer = next(e for e in update.entities if e.id == "module/deep_fryer")
    z = [c.pose.position.z + c.size.z / 2 for c in fryer.cubes]
    assert 0.5 < max(z) < 1.5  # a counter-height module standing on the floor


def test_link_transforms_at_30_hz_match_the_urdf(
    scene_log: Path, scene: CellScene, robot: RobotModel
) -> None:
    found = list(_messages(scene_log, "/tf"))
    schema = found[0][0]
    assert schema.name == "foxglove.FrameTransforms" and schema.encoding == "protobuf"
    decode = _decoder(schema)
    times = np.array([m.log_time for _, _, m in found]) * 1e-9
    per_second = np.sum(times - times[0] < 1.0)
    assert 29 <= per_second <= 31
    assert len(found) == pytest.approx(TICKS * DT * 30, abs=2)
    links = _urdf_links()
    last = decode.FromString(found[-1][2].data)
    children = {t.child_frame_id for t in last.transforms}
    assert links - {"base"} <= children
    assert children - links - {"base"} == set(scene.bodies)
    parents = {t.parent_frame_id for t in last.transforms}
    assert parents <= links | {"world"}
    assert all(
        t.timestamp.seconds * 10**9 + t.timestamp.nanos == found[-1][2].log_time
        for t in last.transforms
    )
    # the chain base -> left_tcp composed from the logged transforms is the model's FK
    from yori.telemetry import read_log

    log = read_log(scene_log)
    q = log.joints.q[_tick_at(log.joints.t, log.start_ns, found[-1][2].log_time)]
    poses = {t.child_frame_id: t for t in last.transforms}
    T = np.eye(4)
    chain = []
    frame = "left_tcp"
    while frame != "base":
        chain.append(poses[frame])
        frame = poses[frame].parent_frame_id
    for t in reversed(chain):
        M = np.eye(4)
        r = t.rotation
        M[:3, :3] = Rotation.from_quat([r.x, r.y, r.z, r.w]).as_matrix()
        M[:3, 3] = (t.translation.x, t.translation.y, t.translation.z)
        T = T @ M
    np.testing.assert_allclose(T, robot.fk(q, "left_tcp"), atol=1e-9)


def _tick_at(t: np.ndarray, start_ns: int | None, log_time: int) -> int:
    assert start_ns is not None
    return int(np.argmin(np.abs(t - (log_time - start_ns) * 1e-9)))


def test_object_frames_follow_their_logged_poses(scene_log: Path) -> None:
    decode = _decoder(next(_messages(scene_log, "/tf"))[0])
    basket, t = [], []
    for _, _, m in list(_messages(scene_log, "/tf"))[1:]:  # the first precedes any logged pose
        tf = {t.child_frame_id: t for t in decode.FromString(m.data).transforms}
        basket.append(tf["fry_basket"].translation.y)
        t.append((m.log_time - START_NS) * 1e-9)
    # the synthetic run logs the basket at y = 0.1 sin(t), 100 Hz: /tf holds the latest sample
    assert len(basket) > 40
    np.testing.assert_allclose(basket, 0.1 * np.sin(t), atol=0.1 * 0.0101)


def test_transform_encoder_decodes_with_the_sdk_schema() -> None:
    import foxglove.messages as fx

    schema = fx.FrameTransforms.get_schema()
    enc = TransformEncoder([("world", "base"), ("base", "left_link2")])
    values = np.array([[1.5, -2.0, 3.0, 0.0, 0.0, 0.6, 0.8], [0.0, 0.1, 0.0, 1.0, 0.0, 0.0, 0.0]])
    for ns in (0, 999_999_999, 1_765_000_000_123_456_789):
        message = _decoder(schema).FromString(enc.encode(ns, values))
        assert [(t.parent_frame_id, t.child_frame_id) for t in message.transforms] == list(
            enc.pairs
        )
        for t, v in zip(message.transforms, values, strict=True):
            assert divmod(ns, 10**9) == (t.timestamp.seconds, t.timestamp.nanos)
            got = [t.translation.x, t.translation.y, t.translation.z]
            got += [t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w]
            assert got == list(v)


def test_shipped_layout_parses_and_names_logged_topics(
    scene_log: Path, description: RobotDescription
) -> None:
    from mcap.reader import make_reader

    text = resources.files("yori.telemetry").joinpath("foxglove_layout.json").read_text()
    layout = json.loads(text)
    panels = layout["configById"]
    assert {k.split("!")[0] for k in panels} >= {"3D", "Plot", "StateTransitions"}
    with scene_log.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    topics = {c.topic for c in summary.channels.values()}
    three_d = next(v for k, v in panels.items() if k.startswith("3D!"))
    assert set(three_d["topics"]) <= topics
    plotted = [p["value"] for k, v in panels.items() if k.startswith("Plot!") for p in v["paths"]]
    assert {p.split(".")[0] for p in plotted} <= topics
    labels = [
        p["label"] for p in next(v for k, v in panels.items() if k.startswith("Plot!"))["paths"]
    ]
    assert labels == list(description.joint_names)

    def leaves(node: Any) -> Iterator[str]:
        if isinstance(node, str):
            yield node
        else:
            yield from leaves(node["first"])
            yield from leaves(node["second"])

    assert sorted(leaves(layout["layout"])) == sorted(panels)


def test_render_draws_the_logged_frames(scene_log: Path, tmp_path: Path, robot: RobotModel) -> None:
    pytest.importorskip("matplotlib")
    from mcap.reader import make_reader

    from yori.telemetry.scene_render import frame_poses, render_scene

    with scene_log.open("rb") as f:
        schema, _, message = next(make_reader(f).iter_messages(topics=["/tf"]))
    poses = frame_poses(_decoder(schema).FromString(message.data))
    base = poses["base"]
    layout = load_default_layout()
    np.testing.assert_allclose(base[:3, 3], layout.robot.position)
    from yori.telemetry import read_log

    q0 = read_log(scene_log).joints.q[0]
    np.testing.assert_allclose(poses["right_tcp"], base @ robot.fk(q0, "right_tcp"), atol=1e-9)
    out = render_scene(scene_log, 0.5, tmp_path / "cell.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20_000
