"""Planners written in Python: subclass :class:`Planner`, register it, then name it in ``run`` and
``bench`` like a built-in planner (docs/python.md).

A planner gets ``reset(setup)`` once per run and ``plan(state)`` whenever its last plan has run
out, exactly as a C++ planner does (src/model/planner.h). ``plan`` returns the arm-joint reference
from ``state.time`` on, on the simulation tick: either ``setup.plan_to_next_step(state, law)``,
which integrates an acceleration law ``qdd = law(point)`` to the next planner step as the built-in
rollout planners do, or a tuple ``(q, qd, qdd)`` of arrays (knots x joints).
"""

import math

from . import _core


class Setting:
    """A declared setting of a Python planner (``[planners.NAME] key = value`` in a scenario, or
    ``set={"planners.NAME.key": value}``): its type follows the default (float, int, bool, str);
    numbers and integers may have a range ``[min, max]``."""

    def __init__(self, default, unit="", doc="", min=-math.inf, max=math.inf):
        if not isinstance(default, (bool, int, float, str)):
            raise TypeError("a setting's default is a float, int, bool or str")
        self.default, self.unit, self.doc = default, unit, doc
        self.min, self.max = float(min), float(max)


class Planner:
    """The base of a planner written in Python.

    Class attributes: ``name`` (as scenarios and bench name it), ``summary`` (one line for
    ``list_planners``), ``settings`` (``{key: Setting or default}``).

    In a run, ``self.settings`` holds this run's values (a dict) and ``self.setup`` the run's
    :class:`PlannerSetup` (set before ``reset`` is called).
    """

    name = None
    summary = "a planner written in Python"
    settings = {}

    def reset(self, setup):
        """Prepares for a run (``setup``: basereact.PlannerSetup). Raise basereact.InputError
        when the settings do not fit the model or task."""

    def plan(self, state):
        """The reference from ``state.time`` on (``state``: basereact.PlannerState): a
        basereact.JointPlan or a tuple (q, qd, qdd) of arrays (knots x joints)."""
        raise NotImplementedError(f"{type(self).__name__}.plan")


_registered = {}


def register_planner(cls, name=None):
    """Registers the Planner subclass ``cls`` under ``name`` (default ``cls.name``); registering
    a name again (a notebook cell run again) replaces it. Returns ``cls`` (a class decorator
    too). Raises basereact.InputError for the name of a built-in planner."""
    if not (isinstance(cls, type) and issubclass(cls, Planner)):
        raise TypeError("register_planner: give a subclass of basereact.Planner")
    name = name or cls.name
    if not name:
        raise ValueError(f"register_planner: {cls.__name__} has no name (set `name = ...`)")
    declared = []
    for key, s in cls.settings.items():
        s = s if isinstance(s, Setting) else Setting(s)
        declared.append((key, s.default, s.unit, s.doc, s.min, s.max))
    _core.register_planner(name, cls.summary or "", declared)
    _registered[name] = cls
    return cls


def _make(name, settings):
    """Called by the core to make the planner ``name`` with this run's ``settings``."""
    planner = _registered[name]()
    planner.settings = dict(settings)
    return planner
