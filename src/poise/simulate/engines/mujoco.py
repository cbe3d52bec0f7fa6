r"""Rigid frictional contacts in MuJoCo, the second, independent engine.

The body is the model layer's MJCF export (:func:`poise.model.mjcf.mjcf_string`:
one body per segment, a free joint and the hinges named as Pinocchio's joints)
with the environment added: an unbounded :class:`Plane` becomes a MuJoCo
``plane`` geom, a bounded one a thin ``box`` whose top face is the plane. With
``collision="points"`` (default) the body touches the environment only through
its contact points, as in :class:`~poise.simulate.engines.pinocchio.PinocchioEngine`:
each point carries a sphere of radius :data:`CONTACT_SPHERE_RADIUS` whose centre
is offset by that radius along the z axis of the point's frame (the contact
normal of a site frame), so the point itself touches the plane; the exported
segment geoms are disabled. With ``collision="geoms"`` the exported geoms
(capsules, boxes, sole boxes) touch the environment instead.

Contact model choices (MuJoCo's soft-constraint solver tuned stiff):

* ``cone="elliptic"``: the exact Coulomb cone :math:`\lVert f_t \rVert \le \mu f_n`
  (3.14), as in Pinocchio's solver, not a pyramid;
* ``impratio`` = :data:`IMPEDANCE_RATIO` makes friction as stiff as the normal
  direction allows (less creep while sticking);
* ``solref = (2 Δt, 1)``: a critically damped contact with time constant twice
  the time step, the stiffest MuJoCo recommends;
  ``solimp = (0.99, 0.999, 0.001, 0.5, 2)``: impedance near 1 from the first
  0.1 mm of penetration;
* ``margin`` = :data:`CONTACT_MARGIN` on the planes: MuJoCo makes no contact at a
  distance ≥ its margin, so a body placed exactly on the ground (a posture's soles
  at +4·10⁻¹⁷ m) fell freely for one step and landed at twice its weight; the
  margin lifts the resting body by at most 10 nm;
* Newton solver, tolerance :data:`SOLVER_TOLERANCE`, ``Euler`` (semi-implicit) integrator;
* the exported joint limits get the same ``solreflimit``/``solimplimit``.

Conventions are converted here only (:class:`MujocoStateMap`): Pinocchio's root
quaternion is ``(x, y, z, w)`` and its root linear velocity is in the root
frame; MuJoCo's free joint stores ``(w, x, y, z)`` and a linear velocity in the
world frame (the angular velocity is in the body frame in both). Joint
coordinates are matched by name. Torques are applied as ``qfrc_applied``.
Contact forces are read with ``mj_contactForce`` and turned into world forces
on the body at the contact points. Any MuJoCo warning, NaN or diverging state
raises :class:`~poise.errors.SimulationError` with the time and the cause.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping, Sequence
from typing import Final

import mujoco
import numpy as np
import pinocchio as pin

from poise.errors import ModelError, SimulationError
from poise.model.mannequin import Mannequin
from poise.model.mjcf import mjcf_string
from poise.simulate.engines.base import (
    FORCE_TOLERANCE,
    SLIP_SPEED_TOLERANCE,
    ContactReading,
    EngineStep,
    check_contact_setup,
    check_external_wrench,
    check_finite_state,
    check_time_step,
    check_torque,
)
from poise.simulate.engines.environment import Plane
from poise.simulate.engines.points import ContactPoint
from poise.simulate.state_checks import check_unit_quaternions

__all__ = [
    "COLLISION_MODES",
    "CONTACT_MARGIN",
    "CONTACT_SPHERE_RADIUS",
    "IMPEDANCE_RATIO",
    "MujocoEngine",
    "MujocoStateMap",
    "build_mujoco_xml",
]

COLLISION_MODES: Final[tuple[str, ...]] = ("points", "geoms")
CONTACT_SPHERE_RADIUS: Final[float] = 1e-3  # [m], sphere carried by each contact point
BOUNDED_PLANE_THICKNESS: Final[float] = 0.01  # [m], half thickness of a bounded plane's box
IMPEDANCE_RATIO: Final[float] = 10.0  # [-], frictional to normal impedance ratio
SOLVER_TOLERANCE: Final[float] = 1e-10  # [-], MuJoCo's Newton solver tolerance
SOLVER_ITERATIONS: Final[int] = 200  # MuJoCo's Newton solver iterations
SOLIMP: Final[tuple[float, ...]] = (0.99, 0.999, 0.001, 0.5, 2.0)  # MuJoCo solimp
CONTACT_MARGIN: Final[float] = 1e-8  # [m], a point this close to a plane touches it


def _format(values: Iterable[float]) -> str:
    return " ".join(f"{float(value):.17g}" for value in values)


def _quaternion_wxyz(rotation: np.ndarray) -> list[float]:
    x, y, z, w = pin.Quaternion(np.asarray(rotation, dtype=float)).coeffs()
    return [float(w), float(x), float(y), float(z)]


class MujocoStateMap:
    r"""Conversion of states between Pinocchio's ``(q, v)`` and MuJoCo's ``(qpos, qvel)``.

    Root: ``q[0:7] = (p, x, y, z, w)``, ``qpos[0:7] = (p, w, x, y, z)``;
    ``v[0:3]`` :math:`= R^\top \dot p` (root frame), ``qvel[0:3]`` :math:`= \dot p`
    (world frame), ``v[3:6] = qvel[3:6]`` :math:`= \omega` (root frame). The other
    coordinates are matched by joint name.
    """

    def __init__(self, model: pin.Model, mujoco_model: mujoco.MjModel) -> None:
        if model.njoints < 2 or model.joints[1].shortname() != "JointModelFreeFlyer":
            raise ModelError("model: the root joint must be a free flyer")
        root = int(mujoco_model.jnt_qposadr[0])
        if int(mujoco_model.jnt_type[0]) != int(mujoco.mjtJoint.mjJNT_FREE) or root != 0:
            raise ModelError("MuJoCo model: the first joint must be the free joint of the root")
        q_pinocchio: list[int] = []
        q_mujoco: list[int] = []
        v_pinocchio: list[int] = []
        v_mujoco: list[int] = []
        for joint_id in range(2, model.njoints):
            name = str(model.names[joint_id])
            mujoco_id = mujoco.mj_name2id(mujoco_model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if mujoco_id < 0:
                raise ModelError(
                    f"joint {name!r} of the Pinocchio model is not in the MuJoCo model"
                )
            q_pinocchio.append(int(model.joints[joint_id].idx_q))
            v_pinocchio.append(int(model.joints[joint_id].idx_v))
            q_mujoco.append(int(mujoco_model.jnt_qposadr[mujoco_id]))
            v_mujoco.append(int(mujoco_model.jnt_dofadr[mujoco_id]))
        if mujoco_model.nq != model.nq or mujoco_model.nv != model.nv:
            raise ModelError(
                f"MuJoCo model has nq = {mujoco_model.nq}, nv = {mujoco_model.nv}; the Pinocchio "
                f"model has nq = {model.nq}, nv = {model.nv}"
            )
        self.nq = int(model.nq)
        self.nv = int(model.nv)
        self.q_pinocchio = np.array(q_pinocchio, dtype=int)
        self.q_mujoco = np.array(q_mujoco, dtype=int)
        self.v_pinocchio = np.array(v_pinocchio, dtype=int)
        self.v_mujoco = np.array(v_mujoco, dtype=int)

    def to_mujoco(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(qpos, qvel)`` of Pinocchio's ``(q, v)``."""
        q = np.asarray(q, dtype=float)
        v = np.asarray(v, dtype=float)
        if q.shape != (self.nq,) or v.shape != (self.nv,):
            raise ModelError(
                f"q and v must have shapes ({self.nq},) and ({self.nv},), "
                f"got {q.shape} and {v.shape}"
            )
        qpos = np.zeros(self.nq)
        qvel = np.zeros(self.nv)
        x, y, z, w = q[3:7]
        qpos[0:3] = q[0:3]
        qpos[3:7] = (w, x, y, z)
        rotation = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
        qvel[0:3] = rotation @ v[0:3]
        qvel[3:6] = v[3:6]
        qpos[self.q_mujoco] = q[self.q_pinocchio]
        qvel[self.v_mujoco] = v[self.v_pinocchio]
        return qpos, qvel

    def to_pinocchio(self, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return Pinocchio's ``(q, v)`` of MuJoCo's ``(qpos, qvel)``."""
        qpos = np.asarray(qpos, dtype=float)
        qvel = np.asarray(qvel, dtype=float)
        q = np.zeros(self.nq)
        v = np.zeros(self.nv)
        w, x, y, z = qpos[3:7]
        q[0:3] = qpos[0:3]
        q[3:7] = (x, y, z, w)
        rotation = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
        v[0:3] = rotation.T @ qvel[0:3]
        v[3:6] = qvel[3:6]
        q[self.q_pinocchio] = qpos[self.q_mujoco]
        v[self.v_pinocchio] = qvel[self.v_mujoco]
        return q, v

    def to_mujoco_torque(self, tau: np.ndarray) -> np.ndarray:
        """Return MuJoCo's (nv,) generalized force of joint torques ``tau`` (nv − 6,), v order."""
        force = np.zeros(self.nv)
        force[self.v_mujoco] = np.asarray(tau, dtype=float)[self.v_pinocchio - 6]
        return force


def _point_bodies(
    mannequin: Mannequin, points: Sequence[ContactPoint], mujoco_model: mujoco.MjModel
) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """Return, per point, its MuJoCo body name, its position and its frame's z axis in that body."""
    model = mannequin.model
    data = model.createData()
    q = mannequin.neutral_configuration()
    pin.framesForwardKinematics(model, data, q)
    state_map = MujocoStateMap(model, mujoco_model)
    mujoco_data = mujoco.MjData(mujoco_model)
    mujoco_data.qpos[:], _ = state_map.to_mujoco(q, np.zeros(model.nv))
    mujoco.mj_kinematics(mujoco_model, mujoco_data)
    result = []
    for point in points:
        frame = model.frames[mannequin.frame_id(point.frame)]
        joint_name = str(model.names[frame.parentJoint])
        joint_id = mujoco.mj_name2id(mujoco_model, mujoco.mjtObj.mjOBJ_JOINT, joint_name)
        if joint_id < 0:
            raise ModelError(f"contact point {point.name!r}: joint {joint_name!r} is not in MuJoCo")
        body = int(mujoco_model.jnt_bodyid[joint_id])
        placement = data.oMf[mannequin.frame_id(point.frame)]
        world = placement.act(point.position)
        rotation = mujoco_data.xmat[body].reshape(3, 3)
        local = rotation.T @ (world - mujoco_data.xpos[body])
        normal = rotation.T @ placement.rotation[:, 2]
        name = mujoco.mj_id2name(mujoco_model, mujoco.mjtObj.mjOBJ_BODY, body)
        result.append((str(name), local, normal))
    return result


def build_mujoco_xml(
    mannequin: Mannequin,
    planes: Sequence[Plane],
    points: Sequence[ContactPoint],
    collision: str = "points",
    timestep: float = 1e-3,
) -> str:
    """Return the MJCF text of ``mannequin`` in the environment ``planes`` (module docstring)."""
    if collision not in COLLISION_MODES:
        raise SimulationError(f"collision must be one of {COLLISION_MODES}, got {collision!r}")
    if collision == "geoms" and not any(segment.collision for segment in mannequin.segments):
        raise SimulationError(
            f"collision='geoms': mannequin {mannequin.model.name!r} has no collision shapes "
            "(a model loaded from a file has none), so nothing would touch the planes; use "
            "collision='points' (its contact points)"
        )
    root = ET.fromstring(mjcf_string(mannequin))
    option = root.find("option")
    if option is None:
        option = ET.SubElement(root, "option")
    option.set("timestep", f"{timestep:.17g}")
    option.set("cone", "elliptic")
    option.set("impratio", f"{IMPEDANCE_RATIO:g}")
    option.set("solver", "Newton")
    option.set("iterations", str(SOLVER_ITERATIONS))
    option.set("tolerance", f"{SOLVER_TOLERANCE:g}")
    option.set("integrator", "Euler")
    solref = _format([2.0 * timestep, 1.0])
    solimp = _format(SOLIMP)
    worldbody = root.find("worldbody")
    if worldbody is None:
        raise ModelError("the MJCF export has no worldbody")
    for index, plane in enumerate(planes):
        rotation = plane.rotation()
        attributes = {
            "name": f"plane_{index}_{plane.name}",
            "friction": _format([plane.mu, 0.0, 0.0]),
            "contype": "0",
            "conaffinity": "1",
            "condim": "3",
            "priority": "1",
            "solref": solref,
            "solimp": solimp,
            "margin": f"{CONTACT_MARGIN:g}",
            "quat": _format(_quaternion_wxyz(rotation)),
        }
        if plane.is_bounded:
            centre = plane.point - BOUNDED_PLANE_THICKNESS * plane.normal
            sizes = [*plane.half_extents, BOUNDED_PLANE_THICKNESS]
            attributes.update(type="box", size=_format(sizes), pos=_format(centre))
        else:
            attributes.update(type="plane", size="0 0 1", pos=_format(plane.point))
        ET.SubElement(worldbody, "geom", attributes)
    for joint in worldbody.iter("joint"):
        joint.set("solreflimit", solref)  # joint limits as stiff as the contacts
        joint.set("solimplimit", solimp)
    if collision == "points":
        for geom in worldbody.iter("geom"):
            if not str(geom.get("name", "")).startswith("plane_"):
                geom.set("contype", "0")
                geom.set("conaffinity", "0")
        base = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
        bodies = {str(body.get("name")): body for body in worldbody.iter("body")}
        for point, (body_name, local, normal) in zip(
            points, _point_bodies(mannequin, points, base), strict=True
        ):
            centre = local + CONTACT_SPHERE_RADIUS * normal
            ET.SubElement(
                bodies[body_name],
                "geom",
                name=f"point_{point.name}",
                type="sphere",
                size=f"{CONTACT_SPHERE_RADIUS:.17g}",
                pos=_format(centre),
                contype="1",
                conaffinity="0",
                condim="3",
                friction="0 0 0",
                solref=solref,
                solimp=solimp,
            )
    else:
        for geom in worldbody.iter("geom"):
            if not str(geom.get("name", "")).startswith("plane_"):
                geom.set("solref", solref)
                geom.set("solimp", solimp)
    return ET.tostring(root, encoding="unicode")


class MujocoEngine:
    """Rigid contacts of a mannequin against planes, simulated by MuJoCo.

    Same arguments as :class:`~poise.simulate.engines.pinocchio.PinocchioEngine`
    plus ``collision`` (``"points"`` or ``"geoms"``, module docstring) and
    ``timestep`` [s], the step the contact stiffness (``solref``) is tuned for.
    """

    name = "mujoco"

    def __init__(
        self,
        mannequin: Mannequin,
        planes: Sequence[Plane] | None = None,
        contact_points: Iterable[ContactPoint] | None = None,
        collision: str = "points",
        timestep: float = 1e-3,
        mu: float = 0.8,
    ) -> None:
        self.mannequin = mannequin
        self.planes, points = check_contact_setup(mannequin, planes, contact_points, mu)
        self.contact_points: tuple[ContactPoint, ...] = points
        self.collision = collision
        self.xml = build_mujoco_xml(
            mannequin, self.planes, points, collision, check_time_step(timestep)
        )
        try:
            self._mujoco_model = mujoco.MjModel.from_xml_string(self.xml)
        except ValueError as error:
            raise ModelError(f"MuJoCo cannot compile the exported model: {error}") from error
        self._mujoco_data = mujoco.MjData(self._mujoco_model)
        self.state_map = MujocoStateMap(mannequin.model, self._mujoco_model)
        self._pinocchio_data = mannequin.model.createData()
        self._actuated = int(mannequin.model.nv) - 6
        model = self._mujoco_model
        self._plane_geoms = {
            mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"plane_{index}_{plane.name}"): index
            for index, plane in enumerate(self.planes)
        }
        self._point_geoms: dict[int, int] = {}
        self._point_local: list[tuple[int, np.ndarray]] = []
        locations = _point_bodies(mannequin, points, model)
        for index, (point, (body_name, local, _)) in enumerate(zip(points, locations, strict=True)):
            body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body_name)
            self._point_local.append((int(body), local))
            if collision == "points":
                geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"point_{point.name}")
                self._point_geoms[int(geom)] = index
        self._warnings = np.zeros(int(mujoco.mjtWarning.mjNWARNING), dtype=int)
        self._force = np.zeros(6)
        # The contact points and the planes as arrays, for readings computed all at once.
        self._point_bodies = np.array([body for body, _ in self._point_local], dtype=int)
        self._point_offsets = np.array([local for _, local in self._point_local]).reshape(-1, 3)
        self._point_names = tuple(point.name for point in self.contact_points)
        self._plane_normals = np.array([plane.normal for plane in self.planes]).reshape(-1, 3)
        self._plane_offsets = np.einsum(
            "pi,pi->p", self._plane_normals, np.array([plane.point for plane in self.planes])
        )
        self._plane_names = tuple(plane.name for plane in self.planes)
        self._jacobians = np.zeros((len(self._point_local), 3, self._mujoco_model.nv))

    @property
    def mujoco_model(self) -> mujoco.MjModel:
        """The compiled ``MjModel`` (inspect it; do not modify it)."""
        return self._mujoco_model

    @property
    def mujoco_data(self) -> mujoco.MjData:
        """The ``MjData`` of the current state (inspect it; do not modify it)."""
        return self._mujoco_data

    @property
    def time(self) -> float:
        """Simulated time [s] since the last :meth:`reset`."""
        return float(self._mujoco_data.time)

    @property
    def q(self) -> np.ndarray:
        """Current configuration, Pinocchio's conventions."""
        return self.state_map.to_pinocchio(self._mujoco_data.qpos, self._mujoco_data.qvel)[0]

    @property
    def v(self) -> np.ndarray:
        """Current velocity, Pinocchio's conventions."""
        return self.state_map.to_pinocchio(self._mujoco_data.qpos, self._mujoco_data.qvel)[1]

    def reset(self, q: np.ndarray, v: np.ndarray) -> None:
        """Set the state (Pinocchio's conventions) and the time to zero."""
        q_array = np.asarray(q, dtype=float)
        model_nq = self.mannequin.model.nq
        if q_array.shape == (model_nq,) and np.all(np.isfinite(q_array)):
            check_unit_quaternions(self.mannequin.model, q_array)
        qpos, qvel = self.state_map.to_mujoco(q_array, v)
        check_finite_state(0.0, qpos, qvel, self.name)
        model, data = self._mujoco_model, self._mujoco_data
        mujoco.mj_resetData(model, data)
        data.qpos[:] = qpos
        data.qvel[:] = qvel
        mujoco.mj_forward(model, data)
        self._warnings[:] = [data.warning[index].number for index in range(len(self._warnings))]

    def _apply_external(self, external_wrenches: Mapping[str, np.ndarray] | None) -> None:
        model, data = self._mujoco_model, self._mujoco_data
        if not external_wrenches:
            return
        pinocchio_model = self.mannequin.model
        q = self.q
        pin.framesForwardKinematics(pinocchio_model, self._pinocchio_data, q)
        for frame_name, wrench in external_wrenches.items():
            wrench_array = check_external_wrench(frame_name, wrench)
            frame_id = self.mannequin.frame_id(frame_name)
            joint_name = str(pinocchio_model.names[pinocchio_model.frames[frame_id].parentJoint])
            joint_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint_name)
            body = int(model.jnt_bodyid[joint_id])
            origin = np.array(self._pinocchio_data.oMf[frame_id].translation)
            mujoco.mj_applyFT(
                model,
                data,
                wrench_array[0:3].copy(),
                wrench_array[3:6].copy(),
                origin,
                body,
                data.qfrc_applied,
            )

    def step(
        self,
        tau: np.ndarray,
        dt: float,
        external_wrenches: Mapping[str, np.ndarray] | None = None,
    ) -> EngineStep:
        """Advance by ``dt`` [s] under joint torques ``tau`` (nv − 6,) [N·m]."""
        dt = check_time_step(dt)
        torque = check_torque(tau, self._actuated)
        model, data = self._mujoco_model, self._mujoco_data
        model.opt.timestep = dt
        data.qfrc_applied[:] = self.state_map.to_mujoco_torque(torque)
        self._apply_external(external_wrenches)
        mujoco.mj_step(model, data)
        time = float(data.time)
        for index in range(len(self._warnings)):
            count = int(data.warning[index].number)
            if count > self._warnings[index]:
                self._warnings[index] = count
                kind = mujoco.mjtWarning(index).name
                raise SimulationError(
                    f"mujoco engine: warning {kind} at t = {time:.6g} s "
                    f"({mujoco.mju_warningText(index, int(data.warning[index].lastinfo))})"
                )
        q, v = self.state_map.to_pinocchio(data.qpos, data.qvel)
        check_finite_state(time, q, v, self.name)
        return EngineStep(time=time, q=q, v=v, contacts=self._readings())

    def _readings(self) -> tuple[ContactReading, ...]:
        model, data = self._mujoco_model, self._mujoco_data
        count = len(self.contact_points)
        forces = np.zeros((count, 3))
        touched = np.full(count, -1)  # index of the plane each point touches, -1 if none
        for contact_index in range(data.ncon):
            contact = data.contact[contact_index]
            geoms = (int(contact.geom1), int(contact.geom2))
            if geoms[0] in self._plane_geoms:
                body_side, plane_index = 1, self._plane_geoms[geoms[0]]
            elif geoms[1] in self._plane_geoms:
                body_side, plane_index = 0, self._plane_geoms[geoms[1]]
            else:
                continue  # not a contact with the environment
            point = self._point_geoms.get(geoms[body_side])
            if point is None:
                point = self._nearest_point(np.array(contact.pos))
            mujoco.mj_contactForce(model, data, contact_index, self._force)
            # mj_contactForce: the force of geom1 on geom2, in the contact frame (rows).
            world = self._force[0:3] @ contact.frame.reshape(3, 3)
            forces[point] += world if body_side == 1 else -world
            touched[point] = plane_index
        # Every point at once: p = x_B + R_B p_local; n · (p − o) to every plane.
        positions = data.xpos[self._point_bodies] + np.einsum(
            "kij,kj->ki", data.xmat[self._point_bodies].reshape(-1, 3, 3), self._point_offsets
        )
        distances = (positions @ self._plane_normals.T) - self._plane_offsets  # (k, planes)
        normal_force = np.einsum("ki,ki->k", forces, self._plane_normals[np.maximum(touched, 0)])
        loaded = (touched >= 0) & (normal_force > FORCE_TOLERANCE)
        # A loaded point reads the plane it touches; any other the nearest plane.
        plane_of = np.where(loaded, touched, np.argmin(np.abs(distances), axis=1))
        slips = np.zeros((count, 3))
        for index in np.flatnonzero(loaded):
            # The body point's velocity, J_p(point) qvel (world frame).
            body = self._point_bodies[index]
            mujoco.mj_jac(model, data, self._jacobians[index], None, positions[index], body)
        if loaded.any():
            velocities = self._jacobians[loaded] @ data.qvel
            normals = self._plane_normals[plane_of[loaded]]
            normal_speed = np.einsum("ki,ki->k", velocities, normals)
            slips[loaded] = velocities - normal_speed[:, None] * normals
        forces[~loaded] = 0.0
        sliding = np.einsum("ki,ki->k", slips, slips) > SLIP_SPEED_TOLERANCE**2
        own_distance = distances[np.arange(count), plane_of]
        for array in (positions, forces, slips):
            array.setflags(write=False)
        return tuple(
            ContactReading(
                name=self._point_names[index],
                state=("sliding" if sliding[index] else "active") if loaded[index] else "separated",
                plane=self._plane_names[plane_of[index]],
                position=positions[index],
                force=forces[index],
                slip_velocity=slips[index],
                distance=float(own_distance[index]),
            )
            for index in range(count)
        )

    def _nearest_point(self, position: np.ndarray) -> int:
        """Index of the contact point nearest a MuJoCo contact position (``collision="geoms"``)."""
        data = self._mujoco_data
        distances = [
            float(
                np.linalg.norm(data.xpos[body] + data.xmat[body].reshape(3, 3) @ local - position)
            )
            for body, local in self._point_local
        ]
        return int(np.argmin(distances))
