"""The kitchen layout model: validation, frames, world poses."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from yori.exceptions import InvalidInputError, UnknownNameError
from yori.hardware.appliances.catalog import CATALOG
from yori.kitchen import (
    MODULE_TYPES,
    FrameKind,
    KitchenLayout,
    KitchenLayoutError,
    default_layout_path,
    load_default_layout,
    load_layout,
    parse_layout,
    site_name,
)


@pytest.fixture(scope="module")
def layout() -> KitchenLayout:
    return load_default_layout()


def _raw() -> dict:
    return yaml.safe_load(default_layout_path().read_text())


def test_module_types_match_the_appliance_catalog() -> None:
    assert set(MODULE_TYPES) == set(CATALOG)


def test_default_layout_has_every_module_type_once(layout: KitchenLayout) -> None:
    types = sorted(m.type for m in layout.appliances().values())
    assert types == sorted(MODULE_TYPES)


def test_frames_needed_by_the_dishes_exist(layout: KitchenLayout) -> None:
    frames = layout.frames()
    for name in (
        "deep_fryer.basket_mount",
        "deep_fryer.drop",
        "pasta_cooker.basket_mount",
        "cooktop.pan_mount",
        "spice_dispenser.outlet",
        "rotating_pot.mount",
        "oven.tray_slot",
        "tool_rack.tongs",
        "trolley.plate_1",
        "shelf.slot_1",
        "fry_basket.grasp",
        "box.grasp",
    ):
        assert name in frames


def test_ring_placement_puts_front_edges_on_the_ring(layout: KitchenLayout) -> None:
    for m in layout.appliances().values():
        T = layout.module_pose(m.name)
        assert m.pose.ring is not None
        angle = m.pose.ring * 2 * math.pi / layout.ring.count
        assert np.hypot(T[0, 3], T[1, 3]) == pytest.approx(layout.ring.radius, abs=1e-12)
        assert math.atan2(T[1, 0], T[0, 0]) == pytest.approx(math.remainder(angle, 2 * math.pi))


def test_frame_world_pose_is_module_pose_times_local(layout: KitchenLayout) -> None:
    # deep_fryer on ring 1 (36 deg): local (0.22, 0, 0.78) -> world by hand
    a = math.radians(36.0)
    r = layout.ring.radius + 0.22
    f = layout.frame("deep_fryer.basket_mount")
    assert f.position == pytest.approx((r * math.cos(a), r * math.sin(a), 0.78), abs=1e-12)
    # default approach: radial (away from the waist axis), 60 deg from straight down
    t = math.radians(60.0)
    expected = [math.cos(a) * math.sin(t), math.sin(a) * math.sin(t), -math.cos(t)]
    assert f.approach == pytest.approx(expected, abs=1e-12)
    T = f.matrix()
    assert T[:3, :3] @ T[:3, :3].T == pytest.approx(np.eye(3), abs=1e-12)
    assert np.linalg.det(T[:3, :3]) == pytest.approx(1.0)
    # x axis in the vertical plane through the waist axis, pointing outward
    assert T[:3, 0] @ np.array([-math.sin(a), math.cos(a), 0.0]) == pytest.approx(0.0, abs=1e-12)
    assert T[:3, 0] @ np.array([math.cos(a), math.sin(a), 0.0]) > 0.0


def test_horizontal_approach_points_into_the_module(layout: KitchenLayout) -> None:
    f = layout.frame("oven.tray_slot")
    a = 7 * 2 * math.pi / 10
    assert f.approach == pytest.approx([math.cos(a), math.sin(a), 0.0], abs=1e-5)
    assert f.kind is FrameKind.SLOT


def test_explicit_approach_vector_is_in_the_module_frame() -> None:
    data = _raw()
    data["modules"][0]["frames"][0]["approach"] = [0.0, 0.0, -1.0]
    layout = parse_layout(yaml.safe_dump(data))
    assert layout.frame("cooktop.pan_mount").approach == pytest.approx([0, 0, -1], abs=1e-12)


def test_body_rests_at_its_frame(layout: KitchenLayout) -> None:
    T = layout.body_pose("steak")
    assert T[:3, 3] == pytest.approx(layout.frame("shelf.slot_2").position)
    g = layout.frame("steak.grasp")
    assert g.position[2] == pytest.approx(T[2, 3] + 0.025)
    assert g.movable


def test_site_name_is_one_to_one(layout: KitchenLayout) -> None:
    sites = [site_name(n) for n in layout.frames()]
    assert len(set(sites)) == len(sites)
    assert site_name("deep_fryer.drop") == "deep_fryer__drop"
    assert all("." not in s for s in sites)


def test_unknown_frame_lists_choices(layout: KitchenLayout) -> None:
    with pytest.raises(UnknownNameError, match=r"did you mean 'deep_fryer\.drop'"):
        layout.frame("deep_fryer.dorp")


def _error(data: dict) -> KitchenLayoutError:
    with pytest.raises(KitchenLayoutError) as info:
        parse_layout(yaml.safe_dump(data, sort_keys=False), source="cell.yaml")
    assert isinstance(info.value, InvalidInputError)
    return info.value


def test_unknown_key_is_named_with_position() -> None:
    data = _raw()
    data["modules"][2]["colour"] = "red"
    err = _error(data)
    assert err.key == "modules.2.colour"
    assert err.line is not None and err.line > 1
    assert str(err).startswith(f"cell.yaml:{err.line}:")


def test_unknown_module_type_rejected() -> None:
    data = _raw()
    data["modules"][0]["type"] = "microwave"
    assert _error(data).key == "modules.0.type"


def test_duplicate_bus_id_rejected() -> None:
    data = _raw()
    data["modules"][1]["bus_id"] = data["modules"][0]["bus_id"]
    assert "bus_id" in str(_error(data))


def test_bad_at_reference_suggests_a_frame() -> None:
    data = _raw()
    data["objects"][0]["at"] = "deep_fryer.basket_mnt"
    err = _error(data)
    assert "did you mean 'deep_fryer.basket_mount'" in str(err)
    assert err.key == "objects.0.at"
    assert err.line is not None and err.line > 100


def test_two_bodies_at_one_frame_rejected() -> None:
    data = _raw()
    data["objects"][1]["at"] = data["objects"][0]["at"]
    assert "both start at" in str(_error(data))


def test_ring_index_out_of_range_rejected() -> None:
    data = _raw()
    data["modules"][0]["pose"] = {"ring": 10}
    assert "ring index" in str(_error(data))


def test_ring_and_xy_are_exclusive() -> None:
    data = _raw()
    data["modules"][0]["pose"] = {"ring": 0, "x": 1.0, "y": 0.0}
    assert _error(data).key.startswith("modules.0.pose")


def test_explicit_xy_placement_faces_the_robot() -> None:
    data = _raw()
    data["modules"][0]["pose"] = {"x": 0.0, "y": -0.9}
    layout = parse_layout(yaml.safe_dump(data))
    T = layout.module_pose("cooktop")
    assert T[:3, 0] == pytest.approx([0.0, -1.0, 0.0], abs=1e-12)


def test_wrong_version_and_kind_rejected() -> None:
    data = _raw()
    data["yori"] = 2
    assert _error(data).key == "yori"
    data = _raw()
    data["kind"] = "recipe"
    assert _error(data).key == "kind"


def test_yaml_syntax_error_has_line(tmp_path) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text("yori: 1\nkind: kitchen\nmodules: [\n")
    with pytest.raises(KitchenLayoutError) as info:
        load_layout(p)
    assert info.value.line is not None
    assert str(p) in str(info.value)


def test_non_mapping_empty_binary_and_python_tags_rejected(tmp_path) -> None:
    cases = {
        "list.yaml": b"- 1\n",
        "empty.yaml": b"",
        "bin.yaml": b"\xff\xfe\x00kind",
        "tag.yaml": b"yori: !!python/object:os.system ls\n",
    }
    for name, content in cases.items():
        p = tmp_path / name
        p.write_bytes(content)
        with pytest.raises(KitchenLayoutError):
            load_layout(p)


def test_missing_file_is_invalid_input(tmp_path) -> None:
    with pytest.raises(KitchenLayoutError, match="cannot read"):
        load_layout(tmp_path / "nope.yaml")


def test_json_schema_has_descriptions() -> None:
    schema = KitchenLayout.model_json_schema()
    assert schema["additionalProperties"] is False
    assert set(schema["properties"]) >= {"yori", "kind", "modules", "tools", "objects", "ring"}
    for name, definition in schema["$defs"].items():
        for field, prop in definition.get("properties", {}).items():
            assert "description" in prop, f"{name}.{field} has no description"
