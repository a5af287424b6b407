"""``receive``: catch a thrown box (seed chapter 5), in simulation.

The throw: in simulation the skill launches the box itself from a fixed point 1.6 m in front of
the robot on a ballistic arc through a point of the catch envelope (the catch-zone frame plus a
seeded offset within ``radius``); on hardware the launch state would come from perception.
Intercept planning: the box's flight is predicted in closed form (projectile, g = 9.81); the
intercept is where the flight crosses the catch height, the tool point waits there palm-up
(tool axis pointing up, under the box) before the box arrives, with low stiffness to absorb the
impact; when the box is within the capture distance of the tool point the gripper latches it.
Success: caught, and still held ``hold`` seconds later.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from yori.engine.context import PlanContext, Runtime
from yori.exceptions import InfeasibleError
from yori.skills.base import Action, ControlMode, Skill, SkillPlan
from yori.skills.builtin.motions import hold, move_tcp
from yori.skills.params.receive import ReceiveParams

__all__ = ["Receive", "Throw", "plan_throw"]

GRAVITY = 9.81
FLIGHT_TIME = 0.9
CAPTURE_DISTANCE = 0.09
_STIFFNESS = {"soft": 200.0, "medium": 600.0}


@dataclass(frozen=True)
class Throw:
    """A ballistic throw: launch position/velocity (world) and when it crosses the catch point."""

    launch: np.ndarray
    velocity: np.ndarray
    catch_point: np.ndarray
    flight_time: float

    def position(self, t: float) -> np.ndarray:
        return self.launch + self.velocity * t + 0.5 * np.array([0.0, 0.0, -GRAVITY]) * t * t


def plan_throw(
    catch_point: np.ndarray, robot_xy: np.ndarray, flight_time: float = FLIGHT_TIME
) -> Throw:
    """The throw that passes ``catch_point`` after ``flight_time`` from 1.6 m in front of it."""
    direction = catch_point[:2] - robot_xy
    direction /= max(np.linalg.norm(direction), 1e-9)
    launch = np.array([*(catch_point[:2] + 1.6 * direction), catch_point[2] + 0.1])
    v = (catch_point - launch - 0.5 * np.array([0, 0, -GRAVITY]) * flight_time**2) / flight_time
    return Throw(launch, v, catch_point.copy(), flight_time)


class Receive(Skill):
    name = "receive"
    params: ReceiveParams

    def __init__(self, params: ReceiveParams, offset: np.ndarray | None = None) -> None:
        super().__init__(params)
        self.offset = offset
        """Catch-point offset from the zone centre (world, m); default: seeded within the radius."""

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state.q = q_start.copy()
        zone = ctx.frame(p.catch_zone)[:3, 3]
        offset = self.offset
        if offset is None:
            rng = np.random.default_rng(abs(hash(p.catch_zone)) % 2**32)
            direction = rng.normal(size=3)
            offset = direction / np.linalg.norm(direction) * p.radius * 0.5 * rng.random()
        catch = zone + offset
        throw = plan_throw(catch, ctx.world_T_body[:2, 3])
        box_half = 0.06
        T_catch = np.eye(4)
        T_catch[:3, 3] = catch - np.array([0.0, 0.0, box_half + 0.01])
        # palm up: tool axis pointing up under the box, x towards the robot
        T_catch[:3, :3] = np.array([[-1.0, 0, 0], [0, 1.0, 0], [0, 0, -1.0]]) @ np.diag(
            [1.0, -1.0, -1.0]
        )
        stiffness = p.stiffness if isinstance(p.stiffness, float) else _STIFFNESS[p.stiffness]
        try:
            wait_pose = move_tcp(ctx, p.arm, T_catch, f"intercept at {np.round(catch, 2).tolist()}")
        except InfeasibleError as exc:
            raise InfeasibleError(
                f"receive: the box's intercept point is out of reach of the {p.arm} arm: {exc}"
            ) from exc
        if wait_pose.duration > throw.flight_time + 1.0:
            raise InfeasibleError(
                f"receive: the {p.arm} arm needs {wait_pose.duration:.2f} s to reach the intercept, "
                f"the box flies {throw.flight_time:.2f} s"
            )
        launch = Action(
            "throw", target=p.object, args={"position": throw.launch, "velocity": throw.velocity}
        )
        arm, name = p.arm, p.object

        def near(rt: Runtime) -> bool:
            box = rt.backend.object_pose(name)[:3, 3]  # type: ignore[attr-defined]
            tcp = rt.ctx.tcp(arm, rt.state.q)[:3, 3]
            return bool(np.linalg.norm(box - tcp) < CAPTURE_DISTANCE + box_half)

        def missed(rt: Runtime) -> str | None:
            return (
                None if near(rt) else f"{name} was not caught (never within {CAPTURE_DISTANCE} m)"
            )

        soft = ControlMode.compliant(stiffness)
        # wait for the throw: the box is launched when the arm is in place
        catch_seg = replace(
            hold(ctx, (arm,), throw.flight_time + 0.5, "catch"),
            modes={arm: soft},
            start=(launch,),
            until=near,
            check=missed,
        )
        latch = Action("attach", arm=arm, target=name)
        ctx.state.poses[name] = T_catch.copy()
        ctx.state.poses[name][:3, 3] = catch
        from yori.engine.context import Held

        spec = ctx.layout.objects().get(name)
        tcp_T_box = np.linalg.solve(ctx.tcp(arm), ctx.state.poses[name])
        ctx.state.held[arm] = Held(name, tcp_T_box, float(spec.mass) if spec else 0.2)

        def still_held(rt: Runtime) -> str | None:
            box = rt.backend.object_pose(name)[:3, 3]  # type: ignore[attr-defined]
            tcp = rt.ctx.tcp(arm, rt.state.q)[:3, 3]
            if np.linalg.norm(box - tcp) > 0.2:
                return f"{name} dropped after the catch"
            return None

        hold_seg = replace(
            hold(ctx, (arm,), p.hold, "hold box"),
            modes={arm: soft},
            start=(latch,),
            check=still_held,
        )
        return SkillPlan(
            (wait_pose, catch_seg, hold_seg),
            ctx.state.q.copy(),
            {"intercept_lead_s": throw.flight_time + 1.0 - wait_pose.duration},
        )
