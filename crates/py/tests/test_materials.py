"""cleft.materials against REFERENCE.md ("Materials") and the analytic Miller–Hedgepeth stress."""

import math

import numpy as np
import pytest

import cleft
from cleft import materials as m


def rel(a, b):
    return abs(a - b) / abs(b)


def test_sf420_pseudoelastic_reference_md_293K_4p5_5p0_1000s():
    # REFERENCE.md Materials: T = 293 K, σ = (4.5, 5.0, 0) MPa, t = 1000 s (rel 1e-4).
    r = m.sf420_pseudoelastic(293.0, (4.5, 5.0, 0.0), 1000.0)
    want = {
        "sigma_eff_MPa": 6.18466,
        "sigma0_MPa": 1.60511,
        "a_T": 1.06251,
        "a_sigma": 0.264836,
        "g2": 1.85867,
        "psi_s": 3553.77,
        "delta_D_per_MPa": 5.75229e-3,
        "D11_per_MPa": 0.0109916,
        "E11p_MPa": 90.979,
        "E22p_MPa": 121.679,
        "S22": 0.747696,
    }
    for k, v in want.items():
        assert rel(r[k], v) < 1e-4, (k, r[k], v)
    k = np.array(r["stiffness_MPa"])
    assert k.shape == (3, 3)
    for (i, j), v in {(0, 0): 165.39, (0, 1): 128.30, (1, 1): 221.20, (2, 2): 20.445}.items():
        assert rel(k[i, j], v) < 1e-4, (i, j, k[i, j], v)


def test_miller_hedgepeth_vectorised_is_analytic_uniaxial_stress():
    # ε1 > 0 ≥ ε2 + ν·ε1 at many angles: S = E·ε1·(cos²φ, sin²φ, sinφ·cosφ) (REFERENCE.md, rel 1e-12).
    E, nu = 250e6, 0.678
    phi = np.linspace(0.0, math.pi, 181, endpoint=False)
    e1 = np.full_like(phi, 2e-3)
    e2 = -1.5 * nu * e1
    c, s = np.cos(phi), np.sin(phi)
    strains = np.stack([e1 * c**2 + e2 * s**2, e1 * s**2 + e2 * c**2, 2 * (e1 - e2) * s * c], axis=1)
    stress, state, angle = m.miller_hedgepeth(strains, E, nu)
    want = (E * e1)[:, None] * np.stack([c**2, s**2, s * c], axis=1)
    assert stress.shape == (181, 3) and state.dtype == np.int8 and angle.shape == (181,)
    assert np.all(state == m.WRINKLED)
    assert np.max(np.abs(stress - want)) <= 1e-12 * E * 2e-3
    d = np.abs(angle - phi)
    assert np.max(np.minimum(d, math.pi - d)) < 1e-12


def test_kang_im_isotropic_equals_miller_hedgepeth_and_states():
    E, nu = 100e6, 0.3
    f = E / (1 - nu * nu)
    rng = np.random.default_rng(7)
    strains = rng.uniform(-0.02, 0.02, size=(200, 3))
    s_mh, st_mh, _ = m.isotropic(strains, E, nu)
    s_ki, st_ki, _ = m.kang_im(strains, f, f * nu, f, 0.5 * f * (1 - nu))
    assert np.array_equal(st_mh, st_ki)
    assert np.max(np.abs(s_mh - s_ki)) < 1e-9 * E * 0.05
    assert set(np.unique(st_mh)) <= {m.TAUT, m.WRINKLED, m.SLACK}
    # Slack rows carry no stress.
    assert np.all(s_mh[st_mh == m.SLACK] == 0.0)


def test_sf420_law_gives_back_the_reference_stress():
    # The pseudoelastic strain of the REFERENCE.md state (D11 = 0.0109916, S22 = 0.747696) returns
    # σ = (4.5, 5.0, 0) MPa at t = 1000 s, 293 K.
    d11, s22 = 0.0109916, 0.747696
    eps = [d11 * (4.5 - 0.58 * 5.0), d11 * (-0.58 * 4.5 + s22 * 5.0), 0.0]
    stress, state, _ = m.sf420(np.array([eps]), 293.0, 1000.0)
    assert state[0] == m.TAUT
    assert rel(stress[0, 0], 4.5e6) < 1e-4 and rel(stress[0, 1], 5.0e6) < 1e-4


def test_cable_and_bad_input():
    assert np.array_equal(m.cable([-1e-3, 0.0, 2e-3], 1e5), [0.0, 0.0, 200.0])
    with pytest.raises(cleft.InputError, match="strains"):
        m.isotropic(np.zeros((4, 2)), 1e6, 0.3)
    with pytest.raises(cleft.InputError, match="criterion"):
        m.isotropic(np.zeros((1, 3)), 1e6, 0.3, "bogus")
    with pytest.raises(ValueError, match="temperature"):
        m.sf420_pseudoelastic(-1.0, (1.0, 1.0, 0.0), 10.0)
