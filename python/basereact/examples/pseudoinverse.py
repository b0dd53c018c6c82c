"""``py-pseudoinverse``: the built-in ``pseudoinverse`` planner written in Python (NumPy).

Moore-Penrose at the acceleration level over the free (unlocked) joints,

    qdd = A^+ (xdd_cmd - h) - null_damping (I - A^+ A) qd,

with A, h the task acceleration model (rows x n; the base eliminated on a floating base) and
xdd_cmd the path acceleration with feedback, planned one paper planner step at a time from the
measured state: the same law as planners/pseudoinverse (minus its sigma_min diagnostic), so a
bench of both gives the same rows (docs/python.md measures it, and its cost per call).

    import basereact
    from basereact.examples.pseudoinverse import PyPseudoInverse
    basereact.register_planner(PyPseudoInverse)
    basereact.bench(["example1"], planners=["pseudoinverse", "py-pseudoinverse"])
"""

import numpy as np

import basereact


class PyPseudoInverse(basereact.Planner):
    name = "py-pseudoinverse"
    summary = "pseudoinverse written in Python (NumPy): minimum-norm joint motion"
    settings = {
        "null_damping": basereact.Setting(
            20.0, unit="1/s", min=0,
            doc="damping of the self-motion velocity; 0 = the pure minimum-norm acceleration"),
    }

    def reset(self, setup):
        self.free = np.array(setup.free_joints, dtype=int)
        if len(self.free) < len(setup.task_rows):
            raise basereact.InputError(
                f"{self.name}: fewer free joints than task coordinates")

    def plan(self, state):
        return self.setup.plan_to_next_step(state, self.law)

    def law(self, point):
        free = self.free
        A = point.A[:, free]
        qd = point.qd[free]
        A_pinv = np.linalg.pinv(A)
        N = np.eye(len(free)) - A_pinv @ A
        qdd = np.zeros(len(point.qd))
        qdd[free] = (A_pinv @ (point.xdd_cmd - point.h)
                     - self.settings["null_damping"] * (N @ qd))
        return qdd
