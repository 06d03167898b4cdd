"""Mutants of controller (32): each changes the law and must make claim (20) fail."""

from toolkit import Kostic2009
from toolkit.model.ops import NUMPY

PAPER = dict(k_y=11.0, k_xy=20.0, c_x=20.0, c_theta=0.5, v_max=0.1, omega_max=2.0)


class DroppedYTerm(Kostic2009):
    """omega without the y_e term of (15b)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        k_x, k_th = self.gains(v_ref, omega_ref, ops)
        v = v_ref * ops.cos(theta_e) + self.saturation_x(k_x, self.c_x * x_e, ops)
        return v, omega_ref + self.saturation_theta(k_th, self.c_theta * theta_e, ops)


class FlippedSign(Kostic2009):
    """The y_e term of (15b) with the wrong sign."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        return v, w - 2 * self.k_y * self.k_xy * y_e * v_ref / root * ops.sinc(theta_e)


class ExtraTerm(Kostic2009):
    """An extra feedback term 0.01 y_e in v."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return v + 0.01 * y_e, w


class NoCosine(Kostic2009):
    """v_ref instead of v_ref cos(theta_e) in (15a)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        return v - v_ref * ops.cos(theta_e) + v_ref, w


class CosInsteadOfSinc(Kostic2009):
    """cos(theta_e) where (15b) has sin(theta_e)/theta_e (equal at 0, wrong elsewhere)."""

    def __call__(self, x_e, y_e, theta_e, v_ref, omega_ref, ops=NUMPY):
        v, w = super().__call__(x_e, y_e, theta_e, v_ref, omega_ref, ops)
        root = ops.sqrt(1 + (self.k_xy * x_e) ** 2 + (self.k_xy * y_e) ** 2)
        term = self.k_y * self.k_xy * y_e * v_ref / root
        return v, w - term * ops.sinc(theta_e) + term * ops.cos(theta_e)


def dropped_y_term():
    return DroppedYTerm(**PAPER)


def flipped_sign():
    return FlippedSign(**PAPER)


def extra_term():
    return ExtraTerm(**PAPER)


def no_cosine():
    return NoCosine(**PAPER)


def cos_instead_of_sinc():
    return CosInsteadOfSinc(**PAPER)


paper = Kostic2009(**PAPER)
MUTANTS = ["dropped_y_term", "flipped_sign", "extra_term", "no_cosine", "cos_instead_of_sinc"]
