"""The measure stage of the loop: what the controller and the coordinator see of the true poses.

A sensor model is any object with the :class:`Sensor` protocol: ``start(n, pose0)`` returns its
initial memory, ``measure(memory, k, x, y, theta)`` returns the next memory and the measured pose
at sample ``k``. The loop keeps the memory in its state, so a sensor holds no state of its own.

:class:`CameraSensor` is a camera localisation: Gaussian noise on position and heading, seeded,
and a latency of ``d`` whole samples. Noise is keyed by ``(seed, capture sample)`` through
counter-based Philox blocks, so the same seed gives the same bytes, and the measured series with a
latency of ``d`` is exactly the series without latency shifted by ``d`` samples:
``measured_d[k] = measured_0[max(k - d, 0)]``.

:class:`BoundedSensor` is a camera whose error is bounded (issue 35): uniform in the disc
``|delta_p| <= position_bound`` and in ``|delta_theta| <= heading_bound``, seeded like the camera (its own
Philox stream), plus the camera's Gaussian noise if one is declared, with the same latency. The robust
certificate (:mod:`toolkit.verify.robust_check`) is computed for these bounds. The compiled kernel does not
draw it: such a run is on the NumPy loop (:mod:`toolkit.fleet.kernel.eligible`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from toolkit._validate import nonnegative
from toolkit.errors import ParameterError

__all__ = ["Sensor", "PerfectSensor", "CameraSensor", "BoundedSensor", "noise_generator"]


def noise_generator(seed: int, block: int) -> np.random.Generator:
    """The generator of noise block ``block`` of stream ``seed``: Philox keyed by the seed, the block in word 1.

    Philox advances word 0 of its 256-bit counter once per four draws, so ``counter=b`` would start
    block ``b + 1`` four values into block ``b`` (consecutive blocks would repeat one sequence, shifted).
    With the block in word 1 the blocks are 2^66 values apart: independent streams.
    """
    return np.random.Generator(np.random.Philox(key=int(seed), counter=[0, int(block), 0, 0]))


@runtime_checkable
class Sensor(Protocol):
    """The measure stage: true poses at sample k -> measured poses (arrays of shape (n,))."""

    def start(self, n: int, pose0: tuple) -> object:
        """The sensor's memory before the first sample (``pose0``: the true initial pose)."""
        ...

    def measure(self, memory: object, k: int, x: np.ndarray, y: np.ndarray, theta: np.ndarray) -> tuple:
        """``(memory', (x_m, y_m, theta_m))`` at sample ``k`` from the true pose ``(x, y, theta)`` [m, m, rad]."""
        ...


class PerfectSensor:
    """The paper's assumption: the measured pose is the true pose (no copy, no cost)."""

    exact = True

    def start(self, n, pose0):
        return None

    def measure(self, memory, k, x, y, theta):
        return None, (x, y, theta)


def _per_robot(name, value, n):
    a = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()
    for v in a:
        nonnegative(name, float(v))
    return a


@dataclass(frozen=True)
class CameraSensor:
    """Seeded Gaussian pose noise and a latency in whole samples.

    Parameters
    ----------
    position_noise : float or ndarray, shape (n,)
        Standard deviation of each measured coordinate x, y [m].
    heading_noise : float or ndarray, shape (n,)
        Standard deviation of the measured heading [rad].
    latency : int or ndarray of int, shape (n,)
        The measurement used at sample k was captured at sample ``k - latency`` [samples].
    seed : int
        Seed of the noise (a non-negative integer).
    """

    position_noise: object = 0.0
    heading_noise: object = 0.0
    latency: object = 0
    seed: int = 0

    exact = False
    BLOCK_VALUES = 1 << 20  # noise values drawn per Philox block (bounded memory for large fleets)

    def __post_init__(self):
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise ParameterError(f"seed: must be a non-negative integer, got {self.seed!r}")
        lat = np.asarray(self.latency)
        if lat.dtype.kind not in "iu" or np.any(lat < 0):
            raise ParameterError(f"latency: must be a non-negative whole number of samples, got {self.latency!r}")
        for f in ("position_noise", "heading_noise"):
            for v in np.atleast_1d(np.asarray(getattr(self, f), dtype=float)):
                nonnegative(f, float(v))

    def start(self, n, pose0):
        sig_xy = _per_robot("position_noise", self.position_noise, n)
        sig_th = _per_robot("heading_noise", self.heading_noise, n)
        lat = np.broadcast_to(np.asarray(self.latency, dtype=np.intp), (n,)).copy()
        block = max(1, min(256, self.BLOCK_VALUES // (3 * n)))
        consts = (sig_xy, sig_th, lat, int(lat.max()), block, np.arange(n), bool(np.any(sig_xy) or np.any(sig_th)))
        # Memory: constants, the cached noise block (index, values), and the last d + 1 captures.
        return consts, (-1, None), ()

    def _noise(self, cache, k, n, block):
        b = k // block
        if cache[0] != b:
            # Counter-based: block b of the stream is a pure function of (seed, b).
            cache = (b, noise_generator(self.seed, b).standard_normal((block, 3, n)))
        return cache, cache[1][k - b * block]

    def measure(self, memory, k, x, y, theta):
        consts, cache, ring = memory
        sig_xy, sig_th, lat, d, block, cols, noisy = consts
        n = len(x)
        if noisy:
            cache, z = self._noise(cache, k, n, block)
            cap = (x + sig_xy * z[0], y + sig_xy * z[1], theta + sig_th * z[2])
        else:
            cap = (x, y, theta)
        ring, out = _delayed(ring, cap, lat, d, cols)
        return (consts, cache, ring), out


def _delayed(ring, cap, lat, d, cols):
    """``(ring', measured)``: the capture of sample ``max(k - lat, 0)`` of each robot, ``cap`` the one of sample k."""
    if d == 0:
        return ring, cap
    # The ring holds the captures of samples max(k - d, 0) .. k; before k = d the first capture is repeated.
    ring = (ring + (cap,))[-(d + 1) :] if ring else (cap,) * (d + 1)
    if np.all(lat == d):
        return ring, ring[0]
    stack = np.array(ring)  # (d + 1, 3, n), oldest first
    pick = stack[d - lat, :, cols]  # (n, 3)
    return ring, (pick[:, 0], pick[:, 1], pick[:, 2])


def bounded_generator(seed: int, block: int) -> np.random.Generator:
    """The generator of bounded-noise block ``block`` of stream ``seed``: Philox, the block in word 1, 1 in word 2.

    Word 2 set apart from :func:`noise_generator`'s streams: the uniform draws are independent of the Gaussian ones.
    """
    return np.random.Generator(np.random.Philox(key=int(seed), counter=[0, int(block), 1, 0]))


@dataclass(frozen=True)
class BoundedSensor:
    """Seeded bounded pose noise (uniform in the bound), optional Gaussian noise, and a latency in whole samples.

    Parameters
    ----------
    position_bound : float or ndarray, shape (n,)
        The position error is uniform in the disc ``|delta_p| <= position_bound`` [m] (Euclidean).
    heading_bound : float or ndarray, shape (n,)
        The heading error is uniform in ``[-heading_bound, heading_bound]`` [rad].
    position_noise, heading_noise : float or ndarray, shape (n,)
        Standard deviations of a Gaussian error added to the bounded one [m], [rad] (as :class:`CameraSensor`).
    latency : int or ndarray of int, shape (n,)
        The measurement used at sample k was captured at sample ``k - latency`` [samples].
    seed : int
        Seed of the noise (a non-negative integer).
    """

    position_bound: object = 0.0
    heading_bound: object = 0.0
    position_noise: object = 0.0
    heading_noise: object = 0.0
    latency: object = 0
    seed: int = 0

    exact = False

    def __post_init__(self):
        CameraSensor(self.position_noise, self.heading_noise, self.latency, self.seed)  # the same checks
        for f in ("position_bound", "heading_bound"):
            for v in np.atleast_1d(np.asarray(getattr(self, f), dtype=float)):
                nonnegative(f, float(v))

    @property
    def camera(self) -> CameraSensor:
        """The Gaussian part with the latency (the bounded part removed)."""
        return CameraSensor(self.position_noise, self.heading_noise, self.latency, self.seed)

    def start(self, n, pose0):
        cam = self.camera.start(n, pose0)
        bounds = (
            _per_robot("position_bound", self.position_bound, n),
            _per_robot("heading_bound", self.heading_bound, n),
        )
        return cam, bounds, (-1, None)

    def measure(self, memory, k, x, y, theta):
        cam, (b_p, b_th), cache = memory
        consts, g_cache, ring = cam
        sig_xy, sig_th, lat, d, block, cols, noisy = consts
        n = len(x)
        if noisy:
            g_cache, z = self.camera._noise(g_cache, k, n, block)
            x, y, theta = x + sig_xy * z[0], y + sig_xy * z[1], theta + sig_th * z[2]
        b = k // block
        if cache[0] != b:
            cache = (b, bounded_generator(self.seed, b).random((block, 3, n)))
        u = cache[1][k - b * block]
        r, phi = b_p * np.sqrt(u[0]), 2.0 * np.pi * u[1]  # uniform in the disc of radius b_p
        cap = (x + r * np.cos(phi), y + r * np.sin(phi), theta + b_th * (2.0 * u[2] - 1.0))
        ring, out = _delayed(ring, cap, lat, d, cols)
        return ((consts, g_cache, ring), (b_p, b_th), cache), out
