"""Rigid links as constraints: the free coordinates q = P d + N z of C q = G d."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg

from seislvl.errors import ConfigError
from seislvl.model import (
    LVLConfig,
    constrained_reduction,
    constraint_matrix,
    eigenmodes,
    mass_matrix,
    stiffness_matrix,
)
from seislvl.model.matrices import constraint_ground_input, foot_operator

RIGID = LVLConfig(kv_g=math.inf, kh_p=math.inf, c_g=(math.inf, 2e4, 3e4))


def test_basis_spans_the_null_space_and_the_particular_solution_meets_the_ground():
    c, g = constraint_matrix(RIGID), constraint_ground_input(RIGID)
    red = constrained_reduction(c, g)
    n = red.basis
    assert np.allclose(c @ n, 0.0, atol=1e-12)
    assert np.allclose(n.T @ n, np.eye(red.n_free), atol=1e-12)
    assert red.n_free == 21 - np.linalg.matrix_rank(c)
    assert np.allclose(c @ red.particular, g, atol=1e-12)
    # every foot follows the ground vertically (kv_g rigid) for any ground motion d
    d = np.random.default_rng(0).normal(size=9)
    q = red.expand(np.zeros(red.n_free), d)
    feet = foot_operator(RIGID) @ q  # (3 feet, 3)
    assert np.allclose(feet[:, 2], d.reshape(3, 3)[:, 2], atol=1e-12)


def test_no_constraint_is_the_identity(fig13):
    red = constrained_reduction(constraint_matrix(fig13), constraint_ground_input(fig13))
    assert np.array_equal(red.basis, np.eye(21)) and red.particular.shape == (21, 9)
    assert not red.particular.any()
    m = mass_matrix(fig13)
    assert np.array_equal(red.reduce(m), m)
    assert constrained_reduction(np.zeros((0, 12))).particular.shape == (12, 0)


def test_reduced_problem_gives_the_modes():
    """The reduced pencil (N^T K N, N^T M N) has the eigenvalues of eigenmodes, and its
    vectors expanded by N satisfy the constraints."""
    red = constrained_reduction(constraint_matrix(RIGID))
    mr, kr = red.reduce(mass_matrix(RIGID)), red.reduce(stiffness_matrix(RIGID))
    assert np.all(np.linalg.eigvalsh(mr) > 0)
    lam, z = scipy.linalg.eigh(kr, mr)
    f = np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi)
    np.testing.assert_allclose(f, eigenmodes(RIGID).frequencies_hz, rtol=1e-9, atol=1e-6)
    assert np.allclose(constraint_matrix(RIGID) @ red.expand(z), 0.0, atol=1e-10)
    assert red.project(np.eye(21)).shape == (red.n_free, 21)


def test_dependent_constraints_are_harmless():
    c = constraint_matrix(RIGID)
    twice = np.vstack([c, 2 * c])
    a, b = constrained_reduction(c), constrained_reduction(twice)
    assert a.n_free == b.n_free
    # the same subspace: projectors agree
    assert np.allclose(a.basis @ a.basis.T, b.basis @ b.basis.T, atol=1e-12)


def test_shapes_are_checked():
    with pytest.raises(ConfigError, match="constraints"):
        constrained_reduction(np.zeros(21))
    with pytest.raises(ConfigError, match="ground_input"):
        constrained_reduction(np.zeros((2, 21)), np.zeros((3, 9)))


def test_rigid_limit_of_stiff_springs_through_the_reduction():
    """kv_g = inf (a constraint) against 1e11 N/m (a spring): the same modes to 1e-3."""
    stiff = dataclasses.replace(RIGID, kv_g=1e11, kh_p=1e11, c_g=(1e11, 2e4, 3e4))
    a, b = (
        eigenmodes(RIGID).frequencies_hz,
        eigenmodes(stiff).frequencies_hz[: len(eigenmodes(RIGID))],
    )
    np.testing.assert_allclose(a[a > 0], b[a > 0], rtol=1e-3)
