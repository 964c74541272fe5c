"""Statics checked by physics (issue 25): the pymunk scene with friction on the chain-obstacle contacts.

1. **Capstan.**  A cable runs from its winch over a 24-gon "pulley" to the robot, which slides in a
   groove along the cable's free segment, pulled away by a constant force ``F``.  While the winch
   hauls in slowly the chain slides over the corners and kinetic friction holds it back: the winch
   pulls ``F e^(mu theta)``; paying out it pulls ``F e^(-mu theta)`` -- the ends of the hold range
   ``core.wraps`` predicts, with ``theta`` the planner's wrap angle over the corners.  The servo lags
   the moving spool by a few units of force (measured with ``mu = 0``: about 2 % of ``F``); that
   offset is subtracted, the same for every ``mu``.
2. **A held load.**  Two winches hold a robot with a mass under gravity (on the robot only, so the
   chains' own weight does not count); one cable wraps a corner.  Two cables in the plane carry a
   load with unique tensions, so the robot-side forces the pivots measure must equal the planner's
   (``min_norm_tensions`` on the directions to each cable's temporary control point, §V-B).

Measured agreement (CPython 3.11, pymunk 7): the capstan pulls within 4.0 % of ``F e^(+-mu theta)``
after the offset (theta 75 and 119 degrees, mu 0.4: -2.0 %, +3.4 %, -4.0 %, +3.7 %); the held-load
tensions within 6.8 % (mass 2: -6.8 %, +2.0 %; mass 15 with mu 0.4: -3.6 %, +1.0 %; the straight cable
always reads low, the wrapped one high: pymunk's iterative solver, 60 iterations, vibrating chains).
The tolerances below are those measurements rounded up (6 % and 8 %).
"""

from __future__ import annotations

import math

import numpy as np
import pymunk
import pytest

from cablebot.core import Environment, Obstacle, VisibilityGraph, cable_wraps, min_norm_tensions, shortest_in_class
from cablebot.core.search import successive_classes
from cablebot.sandbox.physics.scene import PhysicsConfig, Scene, buffered

F = 100.0


def pulley(n: int = 24, c=(100.0, 100.0), r: float = 20.0):
    return [(c[0] + r * math.cos(2 * math.pi * k / n + 0.01), c[1] + r * math.sin(2 * math.pi * k / n + 0.01))
            for k in range(n)]


def capstan_run(mu: float, anchor, direction: int, *, v: float = 1.0, seconds: float = 10.0):
    """Winch tension (median over the last two thirds) and the planner's wrap angle; ``direction``
    -1 hauls in, +1 pays out."""
    cfg = PhysicsConfig(friction=mu)
    env = Environment(200, 200, (Obstacle.make("p", pulley(), (100.0, 100.0)),))
    robot = (20.0, 125.0)
    g = VisibilityGraph(env, [anchor])
    over = next(p for p in successive_classes(g, robot, anchor, limit=500)
                if len(p.points) > 2 and p.points[1][1] > 100)  # the cable over the top of the pulley
    grown = VisibilityGraph(buffered(env, cfg.radius, quad_segs=4), [anchor])
    layout = shortest_in_class(grown, robot, anchor, over.word).points
    scene = Scene(env, [anchor], robot, [layout], cfg, pinned=False)
    r0, c1 = np.array(layout[0]), np.array(layout[1])
    u = (r0 - c1) / np.linalg.norm(r0 - c1)
    scene.space.add(pymunk.GrooveJoint(scene.space.static_body, scene.robot, tuple(r0 + 30 * u), tuple(r0 - 30 * u),
                                       (0, 0)))
    m = scene.robot.mass

    def pulled(body, gravity, damping, dt):  # F along the groove, no damping on the robot
        pymunk.Body.update_velocity(body, tuple(F / m * u), 1.0, dt)

    scene.robot.velocity_func = pulled
    start = scene.winches[0].length_paid()
    frames = round(seconds * cfg.fps)
    pulls = []
    for f in range(frames):
        scene.set_lengths([start + direction * v * f / cfg.fps], [direction * v])
        scene.step(1)
        if f > frames // 3:
            pulls.append(scene.winches[0].end_forces()[0])
    here = scene.snapshot().robot
    theta = cable_wraps(env, shortest_in_class(g, here, anchor, over.word).points[::-1]).wrap_angle
    return float(np.median(pulls)), theta


@pytest.mark.parametrize("anchor", [(140.0, 0.0), (60.0, 0.0)])
def test_capstan_ratio_across_the_wrapped_corners_is_e_to_the_mu_theta(anchor):
    mu = 0.4
    offset = {d: capstan_run(0.0, anchor, d)[0] - F for d in (-1, 1)}  # the servo's lag, no friction
    assert abs(offset[-1]) < 0.04 * F and abs(offset[1]) < 0.04 * F
    for d in (-1, 1):
        pull, theta = capstan_run(mu, anchor, d)
        predicted = F * math.exp(-d * mu * theta)
        assert theta > math.radians(70)
        assert (pull - offset[d]) == pytest.approx(predicted, rel=0.06), (d, pull, predicted)


def held_load(mass: float, robot, anchors, mu: float = 0.0, iterations: int = 60):
    """Settle a robot of ``mass`` under gravity on two cables holding their lengths; the measured
    robot-side forces (mean over 6 s) and the planner's tensions at the mean point.  The pivot
    impulses are read from pymunk's iterative solver: at its default 10 iterations they fall short
    by up to 18 % under the heavier loads (a 90-link chain), at 60 by under 4 %."""
    cfg = PhysicsConfig(friction=mu, robot_mass=mass, iterations=iterations)
    env = Environment(200, 200, (Obstacle.make("a", [(110, 60), (150, 60), (150, 100), (110, 100)], (130, 80)),))
    g = VisibilityGraph(env, anchors)
    grown = VisibilityGraph(buffered(env, 2 * cfg.radius, quad_segs=2), anchors)
    words = [next(iter(successive_classes(g, robot, a, limit=600))).word for a in anchors]
    layouts = [shortest_in_class(grown, robot, a, w).points for a, w in zip(anchors, words)]
    scene = Scene(env, anchors, robot, layouts, cfg, pinned=True)
    scene.set_lengths([w.length_paid() - 1.0 for w in scene.winches])  # taut: a unit shorter than laid out
    scene.step(60)
    scene.pin(False)
    weight = (0.0, -9.81 * mass)

    def heavy(body, gravity, damping, dt):  # gravity on the robot alone (an acceleration)
        pymunk.Body.update_velocity(body, (0.0, -9.81), damping, dt)

    scene.robot.velocity_func = heavy
    scene.step(180)
    forces, where = [], []
    for _ in range(360):  # the chains vibrate a little: average over 6 s
        scene.step(1)
        forces.append([w.end_forces()[1] for w in scene.winches])
        where.append(scene.snapshot().robot)
    here = tuple(np.mean(where, axis=0))
    cables = [shortest_in_class(g, here, a, w) for a, w in zip(anchors, words)]
    e = np.array([np.subtract(c.points[1], here) / math.dist(c.points[1], here) for c in cables])
    predicted = min_norm_tensions(e, [0, 0], [np.inf, np.inf], -np.asarray(weight))
    return np.mean(forces, axis=0), predicted, cables


@pytest.mark.parametrize(("mass", "mu"), [(2.0, 0.0), (15.0, 0.4)])
def test_a_held_load_matches_the_predicted_tensions(mass, mu):
    """Friction on the wrapped corner leaves the robot-side tensions to the statics (``mu`` 0.4)."""
    measured, predicted, cables = held_load(mass, (100.0, 50.0), [(0.0, 200.0), (200.0, 200.0)], mu)
    assert len(cables[1].points) == 3  # the right cable wraps the box's corner (110, 100)
    assert predicted is not None
    assert measured == pytest.approx(predicted, rel=0.08)
