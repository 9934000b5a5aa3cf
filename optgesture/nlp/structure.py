"""What fixes the shape of the gesture NLP, and the named layout of its parameter vector.

The NLP is built once per :class:`Structure`; targets, weights, the rest posture and the
optional terms' data are parameters, packed by name into the vector
:func:`parameter_layout` declares (:mod:`optgesture.nlp.layout`).
"""

from __future__ import annotations

from dataclasses import dataclass

from optgesture.nlp.layout import Layout

WEIGHT_NAMES = ("position", "orientation", "velocity", "acceleration", "rest")


@dataclass(frozen=True)
class Structure:
    """What fixes the shape of the NLP (everything else is a parameter).

    Attributes:
        robot_key: identity of the robot model (config path).
        knots: number of knots K.
        n_effectors: number of end-effectors n.
        knot_of_tuple: knot index of each tuple, length M, strictly increasing.
        orientation: ``axis``, ``full`` or ``none``.
        step_limits: whether joint steps between knots are bounded (a duration is set).
        midpoints: whether the hand separation is also constrained half-way between knots
            (triples the Hessian's cost: used only when a dense check finds the hands too close).
        jit: whether the NLP's functions are compiled to C (cached on disk).
        collision_slots: linear constraint slots per knot segment, for linearized collision
            distances (``a . theta_k + b . theta_k+1 >= lower``; a, b, lower given per solve).
        image_plane: whether the viewers' image-plane term of the goals is in the cost
            (:mod:`optgesture.legibility.cost`; its matrices are parameters).
        image_chords: whether the mid-knot chord term is too (forward kinematics half-way
            between knots: about 3x the Hessian's cost).
        phase_guide: free knots P of each phase pulled to their guide
            (:mod:`optgesture.nlp.transitions`: the knots and the hand half-way between
            consecutive phase knots, their points are parameters); 0: no guide.

    """

    robot_key: str
    knots: int
    n_effectors: int
    knot_of_tuple: tuple[int, ...]
    orientation: str
    step_limits: bool = False
    midpoints: bool = False
    jit: bool = False
    collision_slots: int = 0
    image_plane: bool = False
    image_chords: bool = False
    phase_guide: int = 0

    @property
    def n_tuples(self) -> int:
        """Number of tuples M."""
        return len(self.knot_of_tuple)


def knot_map(n_tuples: int, knots: int) -> tuple[int, ...]:
    """Spread M tuples evenly over K knots, first on knot 0 and last on knot K-1."""
    if n_tuples == 1:
        return (0,)
    return tuple(int(round(m * (knots - 1) / (n_tuples - 1))) for m in range(n_tuples))


def parameter_layout(structure: Structure, nv: int) -> Layout:
    """The named blocks of the parameter vector of a structure, in the vector's order.

    Args:
        structure: the NLP's structure.
        nv: joint angles per knot.

    Returns:
        ``positions`` (3, M n) goal positions [m]; ``orientations`` (9 or 3, M n) goal
        rotations (column-major) or approach axes; ``weights`` the cost weights of
        :data:`WEIGHT_NAMES`; ``rest`` (nv,) [rad]; ``min_distance`` [m]; ``collision``
        (2 nv, S (K-1)) the collision slots' ``a, b`` (zero columns without slots); with the
        image-plane term ``image_goal_projectors`` (9, M n), ``image_mid_targets``
        (3, (K-1) n) [m], ``image_mid_projectors`` (9, (K-1) n) and ``image_weights``
        (goals, chords); with the phase guide ``guide_points`` (3, 2 (2P) n) [m] and
        ``guide_weight`` [1/m^2]. Goal columns run tuple by tuple, hand by hand.

    """
    s = structure
    K, n, goals = s.knots, s.n_effectors, s.n_tuples * s.n_effectors
    blocks: dict[str, int | tuple[int, ...]] = {
        "positions": (3, goals),
        "orientations": (9 if s.orientation == "full" else 3, goals),
        "weights": len(WEIGHT_NAMES),
        "rest": nv,
        "min_distance": (),
        "collision": (2 * nv, s.collision_slots * (K - 1)),
    }
    if s.image_plane:
        blocks["image_goal_projectors"] = (9, goals)
        blocks["image_mid_targets"] = (3, (K - 1) * n)
        blocks["image_mid_projectors"] = (9, (K - 1) * n)
        blocks["image_weights"] = 2
    if s.phase_guide:
        blocks["guide_points"] = (3, 2 * (2 * s.phase_guide) * n)
        blocks["guide_weight"] = ()
    return Layout.of("parameter", **blocks)
