"""Build the objects a scenario describes: the body, its configuration and the stance.

:func:`build_scenario` turns a validated :class:`~poise.scenario.schema.Scenario`
into a :class:`BuiltScenario` holding the mannequin (if any) and its configuration
``q``, the stance as written (site contacts attached to the mannequin's frames)
and the stance placed in the world, the mass and CoM, and the friction options of
the balance functions. Analyses and simulations start from it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from poise.contact.contact import Contact
from poise.contact.kinematics import build_stance_kinematics
from poise.contact.stance import Stance
from poise.errors import ContactError, ModelError, ScenarioError
from poise.scenario.document import locate_error
from poise.scenario.model_body import build_model_body
from poise.scenario.schema import (
    ContactDescription,
    MannequinBody,
    ModelBody,
    PointMassBody,
    Scenario,
)

__all__ = ["BuiltScenario", "build_contact", "build_scenario"]


@dataclass(frozen=True, eq=False)
class BuiltScenario:
    """The objects of a scenario, ready for analysis or simulation.

    Attributes:
        scenario: the description it was built from.
        stance: the contacts as written (site contacts attached to body frames).
        placed_stance: every contact in world coordinates (sites placed at ``q``).
        mass: body mass [kg]; com: CoM [m, world] (3,).
        com_velocity: CoM velocity [m/s] (3,) or ``None``; leg_length [m] or ``None``.
        mannequin: the mannequin (built, or loaded from a URDF/MJCF file), or ``None``
            for a point mass.
        configuration: its configuration q (nq,), or ``None``.
        friction_options: keyword arguments ``friction``, ``edges``, ``approximation``
            of the balance functions.
    """

    scenario: Scenario
    stance: Stance
    placed_stance: Stance
    mass: float
    com: np.ndarray
    com_velocity: np.ndarray | None
    leg_length: float | None
    mannequin: Any | None
    configuration: np.ndarray | None
    friction_options: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in ("com", "com_velocity", "configuration"):
            value = getattr(self, name)
            if value is not None:
                array = np.array(value, dtype=float)
                array.setflags(write=False)
                object.__setattr__(self, name, array)


def _number(description: ContactDescription, name: str) -> float:
    value = getattr(description, name)
    if value is None:
        raise ScenarioError(f"{description.path}.{name} is missing; add it")
    return float(value)


def build_contact(description: ContactDescription, mannequin: Any | None = None) -> Contact:
    """Return the contact an entry of ``contacts`` describes; errors name the entry."""
    kind = description.type
    mu = 0.0 if kind == "frictionless" else _number(description, "mu")
    try:
        if kind == "point":
            return Contact.point(description.position, description.normal, mu)
        if kind == "frictionless":
            return Contact.frictionless(description.position, description.normal)
        if kind == "soft_finger":
            return Contact.soft_finger(
                description.position, description.normal, mu, _number(description, "torsion")
            )
        if kind == "surface":
            return Contact.surface(description.vertices, description.normal, mu)
        if kind == "rectangle":
            return Contact.rectangle(
                description.center,
                description.normal,
                _number(description, "half_length"),
                _number(description, "half_width"),
                mu,
                tangent=description.length_axis,
            )
        if mannequin is None:
            raise ScenarioError(
                f"{description.path}.type must be a world contact for a point-mass body, "
                "got 'site'; use a mannequin body"
            )
        sites = sorted(mannequin.contact_sites)
        if description.site not in mannequin.contact_sites:
            loaded = mannequin.metadata.get("kind") == "loaded"
            raise ScenarioError(
                f"{description.path}.site must be one of the mannequin's sites {sites}, "
                f"got {description.site!r}; check the name"
                + (", or add the site to body.contact_sites" if loaded else "")
            )
        return Contact.at_site(mannequin, str(description.site), mu)
    except ContactError as error:
        raise ScenarioError(f"{description.path}: {error}") from error


def _friction_options(scenario: Scenario) -> dict[str, Any]:
    friction = scenario.friction
    if friction.model == "exact":
        return {"friction": "exact", "edges": None, "approximation": "inner"}
    return {
        "friction": "pyramid",
        "edges": friction.edges,
        "approximation": friction.approximation,
    }


def build_scenario(scenario: Scenario) -> BuiltScenario:
    """Build the body, configuration and stances of ``scenario`` (see the module).

    Errors name the field and, for a scenario read from a file, its line.
    """
    try:
        return _build_scenario(scenario)
    except ScenarioError as error:
        located = locate_error(error, scenario.source, scenario.lines)
        if located == str(error):
            raise
        raise ScenarioError(located) from error


def _build_scenario(scenario: Scenario) -> BuiltScenario:
    body = scenario.body
    mannequin: Any | None = None
    configuration: np.ndarray | None = None
    com_velocity: np.ndarray | None = None
    leg_length: float | None = None
    if isinstance(body, MannequinBody):
        from poise.model.builder import build_mannequin

        try:
            mannequin = build_mannequin(body.stature, body.mass, body.sex)
        except ModelError as error:
            raise ScenarioError(f"body.mannequin: {error}") from error
        try:
            if isinstance(body.posture, str):
                configuration = mannequin.posture(body.posture)
            else:
                configuration = mannequin.posture(dict(body.posture), degrees=True)
        except ModelError as error:
            raise ScenarioError(f"body.posture: {error}") from error
        data = mannequin.create_data()
        com = np.array(pin.centerOfMass(mannequin.model, data, configuration), dtype=float)
        mass = float(mannequin.mass)
    elif isinstance(body, ModelBody):
        mannequin, configuration = build_model_body(body)
        data = mannequin.create_data()
        com = np.array(pin.centerOfMass(mannequin.model, data, configuration), dtype=float)
        mass = float(mannequin.mass)
    elif isinstance(body, PointMassBody):
        com = np.array(body.com, dtype=float)
        mass = body.mass
        com_velocity = None if body.com_velocity is None else np.array(body.com_velocity)
        leg_length = body.leg_length
    contacts = [build_contact(entry, mannequin) for entry in scenario.contacts]
    stance = Stance(contacts)
    placed = stance
    if mannequin is not None and configuration is not None and stance.is_attached:
        attached = [index for index, contact in enumerate(contacts) if contact.is_attached]
        kinematics = build_stance_kinematics(
            mannequin, configuration, Stance([contacts[index] for index in attached])
        )
        world = list(contacts)
        for index, contact in zip(attached, kinematics.stance.contacts, strict=True):
            world[index] = contact
        placed = Stance(world)
    return BuiltScenario(
        scenario=scenario,
        stance=stance,
        placed_stance=placed,
        mass=mass,
        com=com,
        com_velocity=com_velocity,
        leg_length=leg_length,
        mannequin=mannequin,
        configuration=configuration,
        friction_options=_friction_options(scenario),
    )
